# The model kit's TLM-2.0 pieces: untimed storage, the memory target, contention points
# (resources and banks that add delay), and the address map.
add_library(vrw_tlm_common common/memory.cpp common/resource.cpp common/host_target.cpp)
target_link_libraries(vrw_tlm_common PUBLIC PkgConfig::SystemC vrw_reference)
