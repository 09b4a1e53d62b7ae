# Cube-3 at pin level: CFB, sequencer, Fast Bus, ray buffers, TRILIN, ABC,
# Shader, RPC and the machine that wires them (one block per file pair).
add_library(vrw_rtl_cube3
  cube3_cfb.cpp cube3_fast_bus.cpp cube3_template_sequencer.cpp cube3_ray_buffer.cpp cube3_trilin.cpp cube3_abc_buffer.cpp cube3_shader.cpp cube3_rpc.cpp
  cube3_registers.cpp cube3.cpp)
target_include_directories(vrw_rtl_cube3 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vrw_rtl_cube3 PUBLIC vrw_rtl_common vrw_sc_support vrw_reference)
target_compile_options(vrw_rtl_cube3 PRIVATE -O3)
