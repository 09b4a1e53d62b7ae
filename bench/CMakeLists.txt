# Benchmarks (Google Benchmark). Speed is measured here, never in timed tests.
add_executable(bench_image_order bench_image_order.cpp)
target_link_libraries(bench_image_order PRIVATE vrw_reference benchmark::benchmark)
target_compile_definitions(bench_image_order PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}")
set_target_properties(bench_image_order PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
