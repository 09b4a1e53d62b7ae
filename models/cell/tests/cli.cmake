# The command line: render a small mesh through the Cell model and check it bit for bit
# against the golden VF-Ray float path (exit 1 on a mismatch); bad parameters are one line, exit 2.
vrw_add_cli_test(CellCli.RendersAndIsBitExact
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 32x32 --azimuth 30 --elevation 20 --spes 2 --check -q
          -o ${CMAKE_BINARY_DIR}/cell_cli_tetra.png)
vrw_add_cli_test(CellCli.TooManySpesIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --spes 7 --physical-spes 6 -q -o ${CMAKE_BINARY_DIR}/cell_cli_bad.png
  PASS_REGEX "cell: SPEs 7 must be between 1 and 6")
vrw_add_cli_test(CellCli.VcdIsWritten
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 16x16 --spes 2 --vcd ${CMAKE_BINARY_DIR}/cell_cli.vcd
          -o ${CMAKE_BINARY_DIR}/cell_cli_vcd.png
  PASS_REGEX "cell_cli.vcd")
# The SPU's truncating single precision, checked against the golden's SPE-order float mode.
vrw_add_cli_test(CellCli.SpeFloatModeIsBitExact
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 32x32 --spes 2 --float-mode spe --check
          -o ${CMAKE_BINARY_DIR}/cell_cli_spe.png
  PASS_REGEX "vs golden vfray float \\(spe\\): bit-exact")
vrw_add_cli_test(CellCli.BadFloatModeIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --float-mode fast -q -o ${CMAKE_BINARY_DIR}/cell_cli_bad2.png
  PASS_REGEX "cell: --float-mode 'fast' is not ieee or spe")
# Every parameter that is an option: a value out of range is one line naming the block and the
# value on stderr and nothing else; tests/unit_params.cpp constructs each block with each bad value.
vrw_add_cli_test(CellCli.ZeroSpesIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --spes 0 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell: SPEs 0 must be between 1 and 8\n$")
vrw_add_cli_test(CellCli.NinePhysicalSpesIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --physical-spes 9 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell: physical SPEs 9 must be between 1 and 8\n$")
vrw_add_cli_test(CellCli.ZeroCoreClockIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --core-mhz 0 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell: core clock MHz 0 must be between 100 and 10000\n$")
vrw_add_cli_test(CellCli.MailboxCyclesOutOfRangeIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --mailbox-cycles 1000001 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell\\.software: PPE mailbox status cycles 1000001 must be between 0 and 1000000\n$")
vrw_add_cli_test(CellCli.PpeOpsOutOfRangeIsOneLine
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --ppe-ops-per-instruction 101 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell\\.PPE: instructions per operation 101 must be between 1 and 100\n$")
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(CellCli.WaveformOpensInGtkwave cell ARGS cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 32x32)
# A negative value is refused, not replaced by the default.
vrw_add_cli_test(CellCli.NegativeMailboxCyclesAreRefused
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --mailbox-cycles -2 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell\\.software: PPE mailbox status cycles -2 must be between 0 and 1000000\n$")
vrw_add_cli_test(CellCli.NegativePpeOpsAreRefused
  COMMAND vrw cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 8x8 --ppe-ops-per-instruction -1 -q -o ${CMAKE_BINARY_DIR}/cell_cli_param.png
  PASS_REGEX "^vrw: cell\\.PPE: instructions per operation -1 must be between 1 and 100\n$")
