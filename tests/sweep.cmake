# vrw sweep and vrw report through the real binary (tests/sweep/, issue 13).
vrw_add_test(test_sweep ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_sweep.cpp LABELS cli)
add_dependencies(test_sweep vrw)

# The Slurm executor on a one-node cluster started by the script (label cluster: `ctest -L cluster`).
# It installs slurm-wlm, munge and parallel with apt-get when they are missing and it runs as
# root, else it is skipped (77). 14 s wall with the packages present.
add_test(NAME Cluster.SlurmSweepEqualsLocal COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep/cluster_slurm.sh $<TARGET_FILE:vrw>)
set_tests_properties(Cluster.SlurmSweepEqualsLocal PROPERTIES LABELS cluster TIMEOUT 600 SKIP_RETURN_CODE 77)

# vrw report in headless chromium (Debian's chromium): no broken image, no console message, the
# expected tables; the screenshot is kept in <build>/test-artefacts/. Skipped (77) without chromium.
add_test(NAME Sweep.ReportInChromium COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep/browser_report.py
                                      $<TARGET_FILE:vrw> ${CMAKE_BINARY_DIR}/test-artefacts)
set_tests_properties(Sweep.ReportInChromium PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
