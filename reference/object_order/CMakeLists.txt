# Golden object-order caster (VIRIM, Heidelberg ray-tracing model): geometry
# unit (resampler, weight memory, Sobel) and the DSP's Heidelberg shading.
add_library(vrw_object_order
  object_order_params.cpp weight_memory.cpp resampler.cpp sobel.cpp heidelberg.cpp object_order.cpp)
target_link_libraries(vrw_object_order PUBLIC vrw_reference)
target_compile_options(vrw_object_order PRIVATE -O3)
