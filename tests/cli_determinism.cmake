# Determinism of every caster and model through the real binary (tests/determinism/).
vrw_add_test(test_determinism ${CMAKE_CURRENT_SOURCE_DIR}/determinism/test_determinism.cpp LABELS cli)
add_dependencies(test_determinism vrw)
