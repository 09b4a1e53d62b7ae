# Cube-3 model: block tests (pin level and TLM) and bench tests against the golden hybrid caster.
if(TARGET vrw_cube3)
  vrw_add_sc_test(test_cube3
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_blocks.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_bench.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cube3/test_cube3_tlm.cpp
    LIBS vrw_cube3)
  target_compile_definitions(test_cube3 PRIVATE VRW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # The command line: render through the model and check it against the golden (exit 1 on a
  # mismatch), and a volume larger than the CFB is one clear error with exit code 2.
  add_test(NAME Cube3Cli.RendersAndIsBitExact
    COMMAND vrw cube3 gen:ml:16 --azimuth 30 --elevation 20 --check -q -o ${CMAKE_BINARY_DIR}/cube3_cli_ml16.png)
  add_test(NAME Cube3Cli.OversizedVolumeIsRejected COMMAND vrw cube3 gen:ml:32 --n 16 -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png)
  set_tests_properties(Cube3Cli.OversizedVolumeIsRejected PROPERTIES
    PASS_REGULAR_EXPRESSION "vrw: Cube-3 model: volume 32x32x32 is larger than the CFB \\(n = 16\\)")
endif()
