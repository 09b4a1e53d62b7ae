# The golden casters: plain C++17, no SystemC. The oracle every model is checked against.
add_library(vrw_reference
  volume.cpp volume_io.cpp generators.cpp transfer_function.cpp histogram.cpp progress.cpp camera.cpp image.cpp
  parallel.cpp render_params.cpp image_order.cpp image_order_fixed.cpp)
# Includes are paths from the repository root ("reference/image.h"), one rule for the whole tree.
target_include_directories(vrw_reference PUBLIC ${PROJECT_SOURCE_DIR} ${TEEM_INCLUDE_DIR})
target_link_libraries(vrw_reference PUBLIC nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::OIIO ${TEEM_LIBRARY} ZLIB::ZLIB)
target_compile_options(vrw_reference PRIVATE -O3 -g)

# Further golden casters, one library each, built on vrw_reference.
foreach(caster object_order hybrid vfray)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${caster}/CMakeLists.txt)
    add_subdirectory(${caster})
  endif()
endforeach()
