include(GoogleTest)
# vrw_add_test(name source... LIBS lib...): one GoogleTest binary; every TEST
# becomes its own ctest entry (gtest_discover_tests), so each test that
# elaborates a SystemC model runs in a process of its own.
function(vrw_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} vrw_reference GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}" VRW_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# vrw_add_sc_test(name source... LIBS lib...): a SystemC test binary. Its
# entry point is sc_main (tests/common/sc_gtest_main.cpp); one ctest process
# per TEST keeps SystemC's one-elaboration-per-process rule.
function(vrw_add_sc_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS} ${CMAKE_SOURCE_DIR}/tests/common/sc_gtest_main.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} vrw_sc_support vrw_reference GTest::gtest)
  target_compile_definitions(${name} PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}" VRW_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # SystemC's kernel keeps allocations alive to process exit; LeakSanitizer
  # reports (and sometimes crashes on) them after the test has passed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endfunction()

file(GLOB VRW_TEST_CMAKE ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${VRW_TEST_CMAKE})
  include(${f})  # one tests/<area>.cmake per area, so areas are added without editing this file
endforeach()
