# Cube-3 (SUNY Stony Brook): CFB, Fast Bus, TRILINs, ABC buffers, shaders, RPC; checked against
# the golden hybrid caster. Layout and conventions: cmake/VrwKit.cmake, docs/model-pattern.md.
vrw_add_model(cube3 GOLDEN vrw_hybrid)
