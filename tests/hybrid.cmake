# Golden hybrid (Cube-3) caster: templates, fetch-once, RPC associativity,
# bit-accurate vs float, convergence to the image-order caster, views.
if(TARGET vrw_hybrid)
  file(GLOB VRW_HYBRID_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/hybrid/test_*.cpp)
  vrw_add_test(test_hybrid ${VRW_HYBRID_TESTS} LIBS vrw_hybrid)
endif()
