# The model kit's bench pieces: SystemC support (reports, one elaboration, VCD), the simulation
# runner, the host driver base, the table-driven register file, the golden comparison, the run
# result (ModelRun) and the child-process helper for speed tables.
add_library(vrw_sc_support common/sc_support.cpp common/vcd_window.cpp)
target_link_libraries(vrw_sc_support PUBLIC PkgConfig::SystemC vrw_reference)
add_library(vrw_bench_common common/simulation.cpp common/host_driver.cpp common/golden_check.cpp
  common/model_run.cpp common/child_process.cpp common/vcd_check.cpp common/watchdog.cpp)
target_link_libraries(vrw_bench_common PUBLIC vrw_sc_support vrw_tlm_common vrw_reference)
