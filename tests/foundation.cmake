# Foundation: volumes, transfer functions, images, the golden image-order caster, the CLI.
vrw_add_test(test_foundation
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_volume_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_image_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_images_tf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_histogram.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_parallel.cpp)
vrw_add_test(test_cli ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_cli.cpp LABELS cli)
add_dependencies(test_cli vrw)

# vrw's camera against VTK's own vtkCamera::Azimuth/Elevation, image for image with no flip
# (tests/foundation/vtk_views.py). Skipped (77) without python3-vtk9 or xvfb-run.
find_program(VRW_XVFB_RUN xvfb-run)
if(VRW_XVFB_RUN)
  add_test(NAME cli_vtk_views COMMAND ${VRW_XVFB_RUN} -a /usr/bin/python3
           ${CMAKE_CURRENT_SOURCE_DIR}/foundation/vtk_views.py $<TARGET_FILE:vrw> ${CMAKE_BINARY_DIR}/vtk_views)
  set_tests_properties(cli_vtk_views PROPERTIES LABELS cli TIMEOUT ${VRW_TIMEOUT_cli} SKIP_RETURN_CODE 77)
endif()
