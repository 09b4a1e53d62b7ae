# vrw sweep and vrw report through the real binary (tests/sweep/, issue 13).
vrw_add_test(test_sweep ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_sweep.cpp LABELS cli)
add_dependencies(test_sweep vrw)
