# VF-Ray (Visible Faces Raycasting) for irregular tetrahedral grids: meshes,
# readers, preprocessing and the golden caster the Cell BE model is checked against.
add_library(vrw_vfray mesh.cpp mesh_io.cpp vfray.cpp)
target_link_libraries(vrw_vfray PUBLIC vrw_reference)
target_compile_options(vrw_vfray PRIVATE -O3 -g)
