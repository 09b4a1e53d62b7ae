# VF-Ray: meshes, readers, preprocessing, and the golden caster for tetrahedral grids.
vrw_add_test(test_vfray
  ${CMAKE_CURRENT_SOURCE_DIR}/vfray/test_vfray_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vfray/test_vfray_render.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vfray/test_vfray_spe.cpp
  LIBS vrw_vfray)
