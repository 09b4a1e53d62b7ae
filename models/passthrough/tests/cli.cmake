# The skeleton through the real binary: registered by its own folder, checked, and a bad
# register value refused with one line naming the field.
vrw_add_cli_test(KitCli.SkeletonRegistersItselfAndChecks
  COMMAND vrw kit-passthrough --check -q -o ${CMAKE_BINARY_DIR}/kit_passthrough.png)
vrw_add_cli_test(KitCli.SkeletonBadRegisterIsOneLine
  COMMAND vrw kit-passthrough --shift 20 -q -o ${CMAKE_BINARY_DIR}/kit_passthrough_bad.png
  PASS_REGEX "^vrw: passthrough registers: scaler.shift = 20 is out of range 0..16\n$")
