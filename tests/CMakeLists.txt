# The golden casters' and the kit's own tests; each model's tests live in its folder
# (models/<arch>/tests/) and are added by vrw_add_model (cmake/VrwKit.cmake).
# The SystemC test kit: fixture, clocked stream driver and monitor (header-only).
add_library(vrw_test_kit INTERFACE)
target_link_libraries(vrw_test_kit INTERFACE vrw_sc_support GTest::gtest)

file(GLOB VRW_TEST_CMAKE ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${VRW_TEST_CMAKE})
  include(${f})  # one tests/<area>.cmake per area of the golden casters and the kit
endforeach()
