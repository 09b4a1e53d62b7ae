# TLM-2.0 models: memories, buses, DMA engines, whole-machine timing models.
add_library(vrw_tlm_common common/memory.cpp)
target_include_directories(vrw_tlm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(vrw_tlm_common PUBLIC PkgConfig::SystemC vrw_reference)

foreach(arch cube3 vogue virim cell)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${arch}/CMakeLists.txt)
    add_subdirectory(${arch})
  endif()
endforeach()
