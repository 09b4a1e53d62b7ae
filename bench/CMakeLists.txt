# Benchmarks (Google Benchmark). Speed is measured here, never in timed tests.
add_executable(bench_image_order bench_image_order.cpp)
target_link_libraries(bench_image_order PRIVATE vrw_reference benchmark::benchmark)
target_compile_definitions(bench_image_order PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}")
set_target_properties(bench_image_order PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# How much of a second core the machine's second CPU gives (bench/thread_scaling.sh prints it).
add_executable(core_share core_share.cpp)
find_package(Threads REQUIRED)
target_link_libraries(core_share PRIVATE Threads::Threads)
set_target_properties(core_share PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
