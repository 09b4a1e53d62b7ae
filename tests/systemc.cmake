# The shared SystemC/TLM blocks: FIFO (pin level, VCD) and TLM memory.
vrw_add_test(test_systemc_common SYSTEMC
  ${CMAKE_CURRENT_SOURCE_DIR}/systemc/test_sync_fifo.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/systemc/test_tlm_memory.cpp
  LIBS vrw_rtl_common vrw_tlm_common vrw_bench_common)
vrw_add_test(test_watchdog SYSTEMC ${CMAKE_CURRENT_SOURCE_DIR}/systemc/test_watchdog.cpp LIBS vrw_bench_common)
