// VIRIM's frame registers: the geometry unit's frame constants and the DSP program's tables,
// one RegisterLayout the host encodes and the machine decodes at start. The layout's array
// lengths depend on two shape registers written first (LUT index bits and slices K).
#pragma once
#include <cstdint>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/dsp_program.h"
#include "rtl_models/common/register_file.h"

namespace vrw::rtl::virim {

struct VirimFrame {
  int width = 1, planes = 1, slices = 1;  // W, this module's planes, K
  int dims[3] = {1, 1, 1};
  int pos_frac_bits = 16, weight_frac_bits = 6, voxel_bits = 16, weight_bits = 16;
  bool centres = false;
  // Per-ray clipping (the host's choice, a parameter): the geometry unit generates each ray only
  // between its entry and exit slices (ray memory) and sends only the words the DSP needs; the
  // DSP skips the rest as outside (density `outside`). Off: the whole window.
  bool ray_clip = false;
  int outside = 0;
  DspProgram dsp;
  AddressConfig address() const;
};

RegisterLayout<VirimFrame> make_register_layout(int lut_value_bits, int slices);

}  // namespace vrw::rtl::virim
