# sc_main benches per architecture. The SystemC support they share
# (common/sc_support.*) is built as vrw_sc_support by the top-level CMakeLists,
# before the models that use it.

foreach(arch cube3 vogue virim cell)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${arch}/CMakeLists.txt)
    add_subdirectory(${arch})
  endif()
endforeach()
