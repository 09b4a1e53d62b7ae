# vrw sweep and vrw report through the real binary (tests/sweep/, issue 13).
vrw_add_test(test_sweep ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_sweep.cpp LABELS cli)
add_dependencies(test_sweep vrw)

# The Slurm executor on a one-node cluster started by the script (label cluster: `ctest -L cluster`).
# It installs slurm-wlm, munge and parallel with apt-get when they are missing and it runs as
# root, else it is skipped (77). 14 s wall with the packages present.
add_test(NAME Cluster.SlurmSweepEqualsLocal COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep/cluster_slurm.sh $<TARGET_FILE:vrw>)
set_tests_properties(Cluster.SlurmSweepEqualsLocal PROPERTIES LABELS cluster TIMEOUT 600 SKIP_RETURN_CODE 77)
