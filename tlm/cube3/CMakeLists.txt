# Cube-3 TLM: the host interface (volume, registers, base plane over TLM-2.0),
# the CFB as a TLM target, and the loosely-timed whole-machine timing model.
# vrw_rtl_cube3 is defined later (rtl_models/); linking by name resolves at generate time.
add_library(vrw_tlm_cube3 cube3_host_interface.cpp cube3_cfb_target.cpp cube3_timing_model.cpp)
target_include_directories(vrw_tlm_cube3 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vrw_tlm_cube3 PUBLIC vrw_tlm_common vrw_rtl_cube3)
target_compile_options(vrw_tlm_cube3 PRIVATE -O3)
