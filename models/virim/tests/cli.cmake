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
vrw_add_cli_test(virim_cli_rtl_ray_check
  COMMAND vrw virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --resample ray --check
          -o ${CMAKE_BINARY_DIR}/virim_cli_rtl_ray.png
  PASS_REGEX "virim-rtl: frame .*vs golden object-order bit-accurate: bit-exact")
vrw_add_cli_test(virim_cli_bad_model COMMAND vrw virim gen:ml:16 --model gate -o ${CMAKE_BINARY_DIR}/virim_bad.png
  PASS_REGEX "--model must be rtl or tlm, not gate")
# Every parameter that is an option: a value out of range is one line naming the block and the
# value on stderr and nothing else; tests/unit_params.cpp constructs each block with each bad value.
vrw_add_cli_test(VirimCli.ZeroModulesIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --modules 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim: modules 0 must be between 1 and 64\n$")
vrw_add_cli_test(VirimCli.TooManyDspsIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --dsps 257 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim: DSPs 257 must be between 1 and 256\n$")
vrw_add_cli_test(VirimCli.ZeroDspCyclesIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --dsp-cycles 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.dsps: cycles per element 0 must be between 1 and 10000\n$")
vrw_add_cli_test(VirimCli.LightPassCyclesOutOfRangeIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --light-pass-cycles 20000 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.dsps: light pass cycles per column 20000 must be between 0 and 10000\n$")
vrw_add_cli_test(VirimCli.PageWordsNotAPowerOfTwoIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --page-words 3 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.memory: page size \\(words\\) 3 must be a power of two between 1 and 65536\n$")
vrw_add_cli_test(VirimCli.ZeroPageHitCyclesIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --page-hit-cycles 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.memory: page hit cycles 0 must be between 1 and 64\n$")
vrw_add_cli_test(VirimCli.PageMissFasterThanHitIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --page-miss-cycles 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.memory: page miss cycles 0 must be between 1 and 256\n$")
vrw_add_cli_test(VirimCli.ZeroClockIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --clock 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim: clock MHz 0 must be between 0\\.001 and 10000\n$")
vrw_add_cli_test(VirimCli.ZeroHostLinkIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --host-link 0 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim0\\.master_cpu: host link MB/s 0 must be between 0\\.001 and 1e\\+06\n$")
vrw_add_cli_test(VirimCli.TracedBankOutOfRangeIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --trace-bank 8 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim: traced bank 8 must be between 0 and 7\n$")
vrw_add_cli_test(VirimCli.TracedDspOutOfRangeIsOneLine
  COMMAND vrw virim gen:ml:16 --size 8x8 --trace-dsp 16 -q -o ${CMAKE_BINARY_DIR}/virim_cli_param.png
  PASS_REGEX "^vrw: virim: traced DSP 16 must be between 0 and 15\n$")
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(VirimCli.WaveformOpensInGtkwave virim ARGS virim gen:ml:16 --size 16x16 --azimuth 30 --elevation 20 --step 1)
