# The model kit's build functions. A model is one folder and one call:
#
#   models/<arch>/CMakeLists.txt:   vrw_add_model(<arch> GOLDEN vrw_hybrid)
#
# Everything else follows from where files are in the model's folder:
#   rtl_models/*.cpp   -> vrw_rtl_<arch>  pin-level blocks and the machine that wires them
#   tlm/*.cpp          -> vrw_tlm_<arch>  TLM-2.0 targets, host interface, loosely-timed model
#   testbench/*.cpp    -> vrw_<arch>      host setup, host (TLM initiator), benches, golden check
#   cmd.cpp            -> compiled into vrw; registers its subcommands itself (app/registry.h)
#   tests/<label>_*.cpp -> one SystemC test binary per file, label from the file name:
#                         unit_, bench_, table_ (paper-table), cli_; "_slow" in the name: label slow
#   tests/cli.cmake    -> included: tests of the real vrw binary (vrw_add_cli_test, label cli)
#   waveforms/*.gtkw   -> copied to <build>/waveforms/
# Includes are paths from the repository root, one rule everywhere:
#   #include "models/<arch>/rtl_models/cfb.h", "rtl_models/common/lanes.h", "reference/image.h".
# Nothing outside the model's folder lists the model: the top level adds every models/*/.
include(GoogleTest)

# Per-label ctest timeouts (seconds): a hung test fails in minutes, not a quarter of an hour.
set(VRW_TIMEOUT_unit 120)
set(VRW_TIMEOUT_cli 120)
set(VRW_TIMEOUT_bench 300)
set(VRW_TIMEOUT_paper-table 300)
set(VRW_TIMEOUT_slow 600)

function(_vrw_label_of file out_label out_timeout)
  get_filename_component(stem ${file} NAME_WE)
  string(REGEX MATCH "^[a-z]+" first "${stem}")
  if(first STREQUAL "table")
    set(label paper-table)
  elseif(first MATCHES "^(unit|bench|cli)$")
    set(label ${first})
  else()
    message(FATAL_ERROR "${file}: a test file's name starts with unit_, bench_, table_ or cli_ (its ctest label)")
  endif()
  set(timeout ${VRW_TIMEOUT_${label}})
  # One label per test (gtest_discover_tests splits a list value): a slow file is labelled slow
  # instead, so `ctest -L paper-table` stays quick and `-L slow` / `-LE slow` pick the rest.
  if(stem MATCHES "_slow")
    set(label slow)
    set(timeout ${VRW_TIMEOUT_slow})
  endif()
  set(${out_label} "${label}" PARENT_SCOPE)
  set(${out_timeout} ${timeout} PARENT_SCOPE)
endfunction()

# vrw_add_test(name source... LIBS lib... [LABELS l...] [SYSTEMC]): one GoogleTest binary;
# gtest_discover_tests makes every TEST its own ctest entry and process, so each test that
# elaborates a SystemC model runs in a process of its own. SYSTEMC: the entry point is sc_main
# (tests/common/sc_gtest_main.cpp), and SystemC warnings fail the test.
function(vrw_add_test name)
  cmake_parse_arguments(T "SYSTEMC" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  set(srcs ${T_UNPARSED_ARGUMENTS})
  if(T_SYSTEMC)
    # The SystemC test entry point, compiled once for every test binary (it was compiled into
    # each of them).
    if(NOT TARGET vrw_sc_gtest_main)
      add_library(vrw_sc_gtest_main OBJECT ${PROJECT_SOURCE_DIR}/tests/common/sc_gtest_main.cpp)
      target_link_libraries(vrw_sc_gtest_main PRIVATE vrw_sc_support GTest::gtest)
    endif()
    list(APPEND srcs $<TARGET_OBJECTS:vrw_sc_gtest_main>)
  endif()
  add_executable(${name} ${srcs})
  # The code under test is in the libraries (-O2/-O3); a test's own sources are checks and
  # set-up, and GoogleTest's macros make them slow to optimise: -O1 builds them ~20 % faster.
  target_compile_options(${name} PRIVATE -O1)
  if(T_SYSTEMC)
    target_link_libraries(${name} PRIVATE ${T_LIBS} vrw_test_kit vrw_sc_support vrw_reference GTest::gtest)
  else()
    target_link_libraries(${name} PRIVATE ${T_LIBS} vrw_reference GTest::gtest GTest::gtest_main)
  endif()
  target_compile_definitions(${name} PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}" VRW_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                             VRW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  list(GET T_LABELS 0 first)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT ${VRW_TIMEOUT_${first}})
  endif()
  set_property(GLOBAL APPEND PROPERTY VRW_TEST_TARGETS_${first} ${name})  # -> target <label>-tests
  # SystemC's kernel keeps allocations alive to process exit; LeakSanitizer would report them
  # after the test has passed. Test files go under the build tree (GoogleTest's TempDir()
  # follows TEST_TMPDIR), not into /tmp where every run left a few hundred.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}"
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" ENVIRONMENT_MODIFICATION "TEST_TMPDIR=set:${CMAKE_BINARY_DIR}/test-tmp/")
endfunction()

# vrw_add_cli_test(name COMMAND vrw ... [PASS_REGEX re] [WILL_FAIL]): the real binary, label cli.
function(vrw_add_cli_test name)
  cmake_parse_arguments(C "WILL_FAIL" "PASS_REGEX" "COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${C_COMMAND})
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT ${VRW_TIMEOUT_cli})
  if(C_PASS_REGEX)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${C_PASS_REGEX}")
  endif()
  if(C_WILL_FAIL)
    set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endfunction()

# vrw_add_gtkwave_test(<name> <save> ARGS <vrw arguments>): renders a small frame with --vcd and
# opens it with build/waveforms/<save>.gtkw in the real GTKWave, headless (scripts/gtkwave-check.sh);
# fails when a signal the save file names is not shown. Skipped (77) without gtkwave and xvfb-run.
function(vrw_add_gtkwave_test name save)
  cmake_parse_arguments(G "" "" "ARGS" ${ARGN})
  list(JOIN G_ARGS " " args)
  set(out ${CMAKE_BINARY_DIR}/gtkwave_${save})
  add_test(NAME ${name} COMMAND sh -c "\"$<TARGET_FILE:vrw>\" ${args} --vcd ${out}.vcd -q -o ${out}.png && \
\"${PROJECT_SOURCE_DIR}/scripts/gtkwave-check.sh\" ${out}.vcd ${CMAKE_BINARY_DIR}/waveforms/${save}.gtkw")
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT ${VRW_TIMEOUT_cli} SKIP_RETURN_CODE 77)
endfunction()

# vrw_add_model(<arch> [GOLDEN target...] [LIBS target...]): see the top of this file.
# GOLDEN names the golden caster(s) the bench checks against; without them the model is skipped.
function(vrw_add_model arch)
  cmake_parse_arguments(M "" "" "GOLDEN;LIBS" ${ARGN})
  foreach(g ${M_GOLDEN})
    if(NOT TARGET ${g})
      message(STATUS "vrw model ${arch}: golden ${g} not built; model skipped")
      return()
    endif()
  endforeach()
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB rtl CONFIGURE_DEPENDS ${dir}/rtl_models/*.cpp)
  file(GLOB tlm CONFIGURE_DEPENDS ${dir}/tlm/*.cpp)
  file(GLOB bench CONFIGURE_DEPENDS ${dir}/testbench/*.cpp)
  file(GLOB tests CONFIGURE_DEPENDS ${dir}/tests/*.cpp)
  file(GLOB gtkw CONFIGURE_DEPENDS ${dir}/waveforms/*.gtkw)
  set(kit vrw_rtl_common vrw_tlm_common vrw_bench_common vrw_sc_support vrw_reference)
  set(libs "")
  if(rtl)
    add_library(vrw_rtl_${arch} ${rtl})
    target_link_libraries(vrw_rtl_${arch} PUBLIC ${kit} ${M_LIBS})
    target_compile_options(vrw_rtl_${arch} PRIVATE -O3)
    list(APPEND libs vrw_rtl_${arch})
  endif()
  if(tlm)
    add_library(vrw_tlm_${arch} ${tlm})
    target_link_libraries(vrw_tlm_${arch} PUBLIC ${libs} ${kit} ${M_LIBS})
    target_compile_options(vrw_tlm_${arch} PRIVATE -O3)
    list(APPEND libs vrw_tlm_${arch})
  endif()
  if(NOT bench)
    message(FATAL_ERROR "vrw model ${arch}: no testbench/*.cpp (the bench library vrw_${arch})")
  endif()
  add_library(vrw_${arch} ${bench})
  target_link_libraries(vrw_${arch} PUBLIC ${libs} ${M_GOLDEN} ${kit} ${M_LIBS})
  target_compile_options(vrw_${arch} PRIVATE -O2)
  if(EXISTS ${dir}/cmd.cpp)
    target_sources(vrw PRIVATE ${dir}/cmd.cpp)
    target_link_libraries(vrw PRIVATE vrw_${arch})
  endif()
  if(VRW_TESTS)
    foreach(t ${tests})
      get_filename_component(stem ${t} NAME_WE)
      _vrw_label_of(${t} label timeout)
      vrw_add_test(test_${arch}_${stem} ${t} SYSTEMC LIBS vrw_${arch} LABELS ${label} TIMEOUT ${timeout})
      add_dependencies(test_${arch}_${stem} vrw)
    endforeach()
  endif()
  if(VRW_TESTS AND EXISTS ${dir}/tests/cli.cmake)
    include(${dir}/tests/cli.cmake)  # the model's tests through the real vrw binary (vrw_add_cli_test)
  endif()
  foreach(g ${gtkw})
    get_filename_component(gn ${g} NAME)
    configure_file(${g} ${CMAKE_BINARY_DIR}/waveforms/${gn} COPYONLY)
  endforeach()
  set_property(GLOBAL APPEND PROPERTY VRW_MODELS ${arch})
endfunction()
