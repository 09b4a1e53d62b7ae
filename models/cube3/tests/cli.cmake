# The command line: render through the model and check it against the golden (exit 1 on a
# mismatch), and a volume larger than the CFB is one clear error with exit code 2.
vrw_add_cli_test(Cube3Cli.RendersAndIsBitExact
  COMMAND vrw cube3 gen:ml:16 --azimuth 30 --elevation 20 --check -q -o ${CMAKE_BINARY_DIR}/cube3_cli_ml16.png)
vrw_add_cli_test(Cube3Cli.OversizedVolumeIsRejected
  COMMAND vrw cube3 gen:ml:32 --n 16 -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png
  PASS_REGEX "vrw: Cube-3 model: volume 32x32x32 is larger than the CFB \\(n = 16\\)")
# --table3 honours --bus-width (it used to ignore it), and a width of 0 is one clear line.
vrw_add_cli_test(Cube3Cli.Table3HonoursBusWidth COMMAND vrw cube3 --table3 --bus-width 16
  PASS_REGEX "bus width: 16 voxels per cycle for every row")
vrw_add_cli_test(Cube3Cli.ZeroBusWidthIsRejected COMMAND vrw cube3 gen:ml:16 --bus-width 0 -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png
  PASS_REGEX "^vrw: --bus-width: Value 0 not in range 1 to 512 \\(see vrw --help\\)\n$")
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(Cube3Cli.WaveformOpensInGtkwave cube3 ARGS cube3 gen:ml:16 --azimuth 30 --elevation 20)
# The help lists only what the model takes: not the image-order caster's gradient modes, step,
# four lights, depth cueing or threads (the model refuses them), but the Cube-3 ones.
vrw_add_cli_test(Cube3Cli.HelpListsOnlyTheModelsOptions COMMAND vrw cube3 --help
  PASS_REGEX "--ert FLOAT.*--fetch TEXT=cfb")
set_tests_properties(Cube3Cli.HelpListsOnlyTheModelsOptions PROPERTIES
  FAIL_REGULAR_EXPRESSION "--gradient TEXT|--step |--depth-cue|--threads|--bit-accurate|up to 4")
# A fetch region other than cfb or data is one line naming it, exit code 2.
vrw_add_cli_test(Cube3Cli.UnknownFetchRegionIsRejected COMMAND vrw cube3 gen:ml:16 --fetch beams -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png
  PASS_REGEX "^vrw: cube3: fetch region must be cfb or data, not 'beams'\n$")
# An ABC estimator other than 6, 10 or 12 samples is one line, exit code 2.
vrw_add_cli_test(Cube3Cli.UnknownAbcEstimatorIsRejected COMMAND vrw cube3 gen:ml:16 --abc-samples 8 -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png
  PASS_REGEX "^vrw: hybrid ABC gradient: 8 samples; use 6, 10 or 12\n$")
# 4D: a series of volumes through one machine, every frame checked; the summary says what bounds the rate.
vrw_add_cli_test(Cube3Cli.FourDSeriesIsBitExact
  COMMAND vrw cube3 --frames gen:sphere:16:4,gen:sphere:16:6,gen:ml:16 --check -o ${CMAKE_BINARY_DIR}/cube3_cli_4d.png
  PASS_REGEX "4D, 3 volumes: host link [0-9.]+ ms per volume, frame [0-9.]+ ms.*bit-exact")
# The TLM model's Fast Bus is lt or at; anything else is one line, exit code 2.
vrw_add_cli_test(Cube3Cli.UnknownFastBusModelIsRejected COMMAND vrw cube3 gen:ml:16 --model tlm --fast-bus ft -q -o ${CMAKE_BINARY_DIR}/cube3_cli_bad.png
  PASS_REGEX "^vrw: --fast-bus must be lt or at, not 'ft'\n$")
