# Foundation: volumes, transfer functions, images, the golden image-order caster, the CLI.
vrw_add_test(test_foundation
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_volume_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_image_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_images_tf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_histogram.cpp)
vrw_add_test(test_cli ${CMAKE_CURRENT_SOURCE_DIR}/foundation/test_cli.cpp LABELS cli)
add_dependencies(test_cli vrw)
