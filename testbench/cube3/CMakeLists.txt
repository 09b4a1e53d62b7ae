# Cube-3 benches: host setup, the TLM host initiator, RTL/TLM runs, golden
# comparison and Table 3. Needs the golden hybrid caster (vrw_hybrid).
if(TARGET vrw_hybrid)
  add_library(vrw_cube3 cube3_host_setup.cpp cube3_host.cpp cube3_bench.cpp)
  target_include_directories(vrw_cube3 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(vrw_cube3 PUBLIC vrw_rtl_cube3 vrw_tlm_cube3 vrw_hybrid vrw_sc_support)
  target_compile_options(vrw_cube3 PRIVATE -O2)
else()
  message(STATUS "Cube-3 bench: vrw_hybrid (the golden hybrid caster) not present; vrw_cube3 not built")
endif()
