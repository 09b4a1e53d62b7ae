# The model kit's pin-level pieces (header-only): lane vectors, handshake bundles, the
# two-entry output queue, the clocked-block base, parameter checks, the example FIFO.
add_library(vrw_rtl_common INTERFACE)
target_link_libraries(vrw_rtl_common INTERFACE vrw_sc_support)
