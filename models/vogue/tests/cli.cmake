# The command line: render through the model and check it against the golden (exit 1 on a
# mismatch); a volume larger than VoluMem and a bad mapping are one clear line with exit code 2.
vrw_add_cli_test(VogueCli.RendersAndIsBitExact
  COMMAND vrw vogue gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --gradient fast --check -q
          -o ${CMAKE_BINARY_DIR}/vogue_cli_ml16.png)
vrw_add_cli_test(VogueCli.VolumeLargerThanVoluMemIsRejected
  COMMAND vrw vogue gen:ml:32 --capacity 4096 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_bad.png
  PASS_REGEX "vogue.VoluMem: volume 32x32x32 needs 65536 bytes, more than the capacity 4096 bytes")
vrw_add_cli_test(VogueCli.UnknownMappingIsRejected
  COMMAND vrw vogue gen:ml:16 --mapping skewed -q -o ${CMAKE_BINARY_DIR}/vogue_cli_bad2.png
  PASS_REGEX "vogue.VoluMem: mapping 'skewed' must be parity or naive")
# Several units: 8 on the bus and 64 on the ring network render the golden's image bit for bit;
# units not 1, 8 or 64, the bus with 64 units and zero link bandwidth are one line, exit 2.
vrw_add_cli_test(VogueCli.EightUnitsOnTheBusAreBitExact
  COMMAND vrw vogue gen:ml:32 --size 24x24 --azimuth 30 --elevation 20 --gradient central4 --units 8 --check -q
          -o ${CMAKE_BINARY_DIR}/vogue_cli_u8.png)
vrw_add_cli_test(VogueCli.SixtyFourUnitsOnTheRingAreBitExact
  COMMAND vrw vogue gen:ml:32 --size 24x24 --azimuth 30 --elevation 20 --gradient fast --units 64
          --interconnect ring --link-mbps 20 --link-latency 100 --check -q -o ${CMAKE_BINARY_DIR}/vogue_cli_u64.png)
vrw_add_cli_test(VogueCli.UnitsNotOneEightOrSixtyFourAreRejected
  COMMAND vrw vogue gen:ml:16 --units 16 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_bad3.png
  PASS_REGEX "vogue: units 16 must be 1, 8 \\(2x2x2\\) or 64 \\(4x4x4\\)")
vrw_add_cli_test(VogueCli.BusWithSixtyFourUnitsIsRejected
  COMMAND vrw vogue gen:ml:16 --units 64 --interconnect bus -q -o ${CMAKE_BINARY_DIR}/vogue_cli_bad4.png
  PASS_REGEX "vogue: the multi-master bus serves up to 8 units, not 64")
vrw_add_cli_test(VogueCli.ZeroLinkBandwidthIsRejected
  COMMAND vrw vogue gen:ml:16 --units 8 --link-mbps 0 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_bad5.png
  PASS_REGEX "vogue: link bandwidth 0.000000 MB/s must be > 0")
# Every unit parameter that is an option: a value out of range is one line naming the block and
# the value on stderr and nothing else; tests/unit_params.cpp constructs each block with each bad value.
vrw_add_cli_test(VogueCli.BankCycleOutOfRangeIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --bank-cycle 0 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue\\.VoluMem: bank cycle 0 must be between 1 and 64\n$")
vrw_add_cli_test(VogueCli.ZeroCapacityIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --capacity 0 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue\\.VoluMem: capacity 0 bytes must be positive\n$")
vrw_add_cli_test(VogueCli.FiveColossusUnitsIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --colossus-units 5 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: COLOSSUS units 5 must be between 1 and 4\n$")
vrw_add_cli_test(VogueCli.RexWindowsOutOfRangeIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --rex-windows 65 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: REX window FIFO depth 65 must be between 1 and 64\n$")
vrw_add_cli_test(VogueCli.StencilCornersOutOfRangeIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --stencil-corners 9 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: stencil corners per clock 9 must be between 1 and 8\n$")
vrw_add_cli_test(VogueCli.ZeroClockIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --clock-mhz 0 --link-mbps 100 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: clock MHz 0 must be between 0\\.001 and 100000\n$")
vrw_add_cli_test(VogueCli.TracedBankOutOfRangeIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --trace-bank 8 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: traced bank 8 must be between 0 and 7\n$")
vrw_add_cli_test(VogueCli.NegativeLinkLatencyIsOneLine
  COMMAND vrw vogue gen:ml:16 --size 8x8 --units 8 --link-latency -1 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: link latency -1\\.000000 ns must be >= 0\n$")
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(VogueCli.WaveformOpensInGtkwave vogue ARGS vogue gen:ml:16 --size 16x16 --azimuth 30 --elevation 20)
# The clock is named, not the link bandwidth derived from it; Table 2's options are checked too.
vrw_add_cli_test(VogueCli.ZeroClockIsNamedBeforeTheLinkDerivedFromIt
  COMMAND vrw vogue gen:ml:16 --size 8x8 --clock-mhz 0 -q -o ${CMAKE_BINARY_DIR}/vogue_cli_param.png
  PASS_REGEX "^vrw: vogue: clock MHz 0 must be between 0\\.001 and 100000\n$")
vrw_add_cli_test(VogueCli.Table2UnitsNotARowAreRefused
  COMMAND vrw vogue --table2 --table2-units 1,16
  PASS_REGEX "^vrw: vogue: --table2-units 16 must be 1, 8 or 64 \\(Table 2's rows\\)\n$")
vrw_add_cli_test(VogueCli.Table2ClockNotPositiveIsRefused
  COMMAND vrw vogue --table2 --table2-clock -5
  PASS_REGEX "^vrw: --table2-clock: Value -5 not in range")
