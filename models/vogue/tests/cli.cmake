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
