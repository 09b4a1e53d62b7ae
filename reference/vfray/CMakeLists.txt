# VF-Ray (Visible Faces Raycasting) for irregular tetrahedral grids: meshes,
# readers, preprocessing and the golden caster the Cell BE model is checked against.
add_library(vrw_vfray mesh.cpp mesh_io.cpp vfray.cpp)
target_include_directories(vrw_vfray PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vrw_vfray PUBLIC vrw_reference)
target_compile_options(vrw_vfray PRIVATE -O3 -g)
