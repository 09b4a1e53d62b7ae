# VIRIM through the real vrw binary: a frame bit-exact against the golden, and bad parameters
# rejected with one line (exit code 2).
vrw_add_cli_test(virim_cli_ml16_check
  COMMAND vrw virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --step 1 --check -q
          -o ${CMAKE_BINARY_DIR}/virim_cli_ml16.png)
vrw_add_cli_test(virim_cli_ml16_summary
  COMMAND vrw virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --step 1 --check
          -o ${CMAKE_BINARY_DIR}/virim_cli_ml16b.png
  PASS_REGEX "vs golden object-order bit-accurate: bit-exact")
vrw_add_cli_test(virim_cli_zero_dsps COMMAND vrw virim gen:ml:16 --dsps 0 -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "DSPs 0 must be between")
vrw_add_cli_test(virim_cli_zero_fifo COMMAND vrw virim gen:ml:16 --fifo-depth 0 -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "FIFO depth 0 must be between")
vrw_add_cli_test(virim_cli_volume_too_big COMMAND vrw virim gen:ml:32 --dram-words 1000 -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "does not fit the DRAM")
vrw_add_cli_test(virim_cli_bad_exit_code COMMAND vrw virim gen:ml:16 --fifo-depth 0 -q -o ${CMAKE_BINARY_DIR}/virim_bad.png
  WILL_FAIL)
vrw_add_cli_test(virim_cli_tlm_check
  COMMAND vrw virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --model tlm --resample ray --check
          -o ${CMAKE_BINARY_DIR}/virim_cli_tlm.png
  PASS_REGEX "virim-tlm: frame .*vs golden object-order bit-accurate: bit-exact")
vrw_add_cli_test(virim_cli_rtl_refuses_ray_clip COMMAND vrw virim gen:ml:16 --resample ray -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "modelled by the TLM model only")
vrw_add_cli_test(virim_cli_bad_model COMMAND vrw virim gen:ml:16 --model gate -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "--model must be rtl or tlm, not gate")
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(VirimCli.WaveformOpensInGtkwave virim ARGS virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --step 1)
