# VIRIM (Mannheim): geometry unit (address generation, eight-neighbour Fast Page Mode DRAM,
# density LUT, weight memory, interpolator, Sobel), 240 MB/s bus, DSP FIFOs, 16 DSPs and the
# local master CPU; checked against the golden object-order caster (bit-accurate path).
vrw_add_model(virim GOLDEN vrw_object_order)
