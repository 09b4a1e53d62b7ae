# The golden casters: plain C++17, no SystemC. The oracle every model is checked against.
add_library(vrw_reference
  volume.cpp volume_io.cpp generators.cpp transfer_function.cpp histogram.cpp progress.cpp camera.cpp image.cpp
  parallel.cpp huge_pages.cpp render_params.cpp block_range.cpp image_order.cpp image_order_fixed.cpp)
# Includes are paths from the repository root ("reference/image.h"), one rule for the whole tree.
target_include_directories(vrw_reference PUBLIC ${PROJECT_SOURCE_DIR} ${TEEM_INCLUDE_DIR})
target_link_libraries(vrw_reference PUBLIC nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE PNG::PNG ${TEEM_LIBRARY} ZLIB::ZLIB)
# OpenImageIO (EXR, other formats, image comparison) is a module loaded on first use, so a run
# that only writes PNGs does not load its ~260 libraries at start-up (image_oiio.h).
add_library(vrw_oiio MODULE image_oiio.cpp)
target_include_directories(vrw_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vrw_oiio PRIVATE PkgConfig::OIIO)
target_compile_options(vrw_oiio PRIVATE -O2)
target_compile_definitions(vrw_reference PRIVATE VRW_OIIO_MODULE_PATH="$<TARGET_FILE:vrw_oiio>")
add_dependencies(vrw_reference vrw_oiio)
target_compile_options(vrw_reference PRIVATE -O3 -g)

# Further golden casters, one library each, built on vrw_reference.
foreach(caster object_order hybrid vfray)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${caster}/CMakeLists.txt)
    add_subdirectory(${caster})
  endif()
endforeach()
