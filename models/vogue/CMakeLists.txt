# VOGUE (Tuebingen): ASQ, the eight-bank VoluMem, REX, LUTs, cascaded COLOSSUS and COMET; checked
# against the golden image-order caster's bit-accurate path. Layout: cmake/VrwKit.cmake.
vrw_add_model(vogue GOLDEN vrw_reference)
