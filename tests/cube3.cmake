# Cube-3 model: block tests (pin level and TLM) and bench tests against the golden hybrid caster.
if(TARGET vrw_cube3)
  vrw_add_sc_test(test_cube3
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_blocks.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_bench.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_tlm.cpp
    LIBS vrw_cube3)
  target_compile_definitions(test_cube3 PRIVATE VRW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
