# Cycle-accurate, pin-level SystemC modules (clocked processes, sc_signal ports, traceable).
add_library(vrw_rtl_common INTERFACE)
target_include_directories(vrw_rtl_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(vrw_rtl_common INTERFACE vrw_sc_support)

foreach(arch cube3 vogue virim cell)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${arch}/CMakeLists.txt)
    add_subdirectory(${arch})
  endif()
endforeach()
