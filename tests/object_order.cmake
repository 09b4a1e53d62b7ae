# Golden object-order caster (VIRIM): unit tests of its blocks and cross-checks.
if(TARGET vrw_object_order)
  file(GLOB VRW_OO_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/object_order/test_*.cpp)
  vrw_add_test(test_object_order ${VRW_OO_TESTS} LIBS vrw_object_order)
endif()
