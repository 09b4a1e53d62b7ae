# The golden hybrid (Cube-3) caster: one block per header/source pair.
add_library(vrw_hybrid
  hybrid_params.cpp templates.cpp prp.cpp trilin.cpp abc.cpp shader.cpp rpc.cpp warp.cpp leap.cpp classified.cpp hybrid.cpp)
target_link_libraries(vrw_hybrid PUBLIC vrw_reference)
target_compile_options(vrw_hybrid PRIVATE -O3 -g)  # -g: line-level profiles, no run-time cost
