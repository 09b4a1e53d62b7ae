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
# The save file opens in the real GTKWave and shows every signal it names.
vrw_add_gtkwave_test(CellCli.WaveformOpensInGtkwave cell ARGS cell ${VRW_DATA_DIR}/tetra/tetraMesh.vtk --size 32x32)
