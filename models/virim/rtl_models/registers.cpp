#include "models/virim/rtl_models/registers.h"

namespace vrw::rtl::virim {

AddressConfig VirimFrame::address() const {
  AddressConfig c;
  c.width = width;
  c.rows = planes + 2;
  c.slices = slices;
  c.pos_frac_bits = pos_frac_bits;
  c.weight_frac_bits = weight_frac_bits;
  c.centres = centres;
  c.clip = ray_clip;
  for (int a = 0; a < 3; ++a) c.dims[a] = dims[a];
  return c;
}

RegisterLayout<VirimFrame> make_register_layout(int lut_value_bits, int slices) {
  const size_t nv = size_t(1) << lut_value_bits;
  RegisterLayout<VirimFrame> l("virim registers");
  l.constant("magic", 0x5649524Du)  // "VIRM"
      .field(
          "width", [](auto& f) -> auto& { return f.width; }, 1, 4096)
      .field(
          "planes", [](auto& f) -> auto& { return f.planes; }, 1, 4096)
      .field(
          "slices", [](auto& f) -> auto& { return f.slices; }, slices, slices)
      .field(
          "dims.x", [](auto& f) -> auto& { return f.dims[0]; }, 1, 16384)
      .field(
          "dims.y", [](auto& f) -> auto& { return f.dims[1]; }, 1, 16384)
      .field(
          "dims.z", [](auto& f) -> auto& { return f.dims[2]; }, 1, 16384)
      .field(
          "pos_frac_bits", [](auto& f) -> auto& { return f.pos_frac_bits; }, 8, 24)
      .field(
          "weight_frac_bits", [](auto& f) -> auto& { return f.weight_frac_bits; }, 1, 8)
      .field(
          "voxel_bits", [](auto& f) -> auto& { return f.voxel_bits; }, 4, 16)
      .field(
          "weight_bits", [](auto& f) -> auto& { return f.weight_bits; }, 4, 16)
      .field(
          "centres", [](auto& f) -> auto& { return f.centres; }, 0, 1)
      .field(
          "ray_clip", [](auto& f) -> auto& { return f.ray_clip; }, 0, 1)
      .field(
          "outside", [](auto& f) -> auto& { return f.outside; }, 0, 65535)
      .field(
          "dsp.density_bits", [](auto& f) -> auto& { return f.dsp.density_bits; }, 8, 16)
      .field(
          "dsp.grad_bits", [](auto& f) -> auto& { return f.dsp.grad_bits; }, 6, 16)
      .field(
          "dsp.lut_value_bits", [](auto& f) -> auto& { return f.dsp.lut_value_bits; }, lut_value_bits, lut_value_bits)
      .field(
          "dsp.alpha_bits", [](auto& f) -> auto& { return f.dsp.alpha_bits; }, 2, 16)
      .field(
          "dsp.color_bits", [](auto& f) -> auto& { return f.dsp.color_bits; }, 2, 16)
      .field(
          "dsp.ks_bits", [](auto& f) -> auto& { return f.dsp.ks_bits; }, 2, 16)
      .field(
          "dsp.normal_bits", [](auto& f) -> auto& { return f.dsp.normal_bits; }, 4, 16)
      .field(
          "dsp.accum_bits", [](auto& f) -> auto& { return f.dsp.accum_bits; }, 2, 24)
      .field(
          "dsp.light_frac_bits", [](auto& f) -> auto& { return f.dsp.light_frac_bits; }, 1, 16)
      .field(
          "dsp.shading", [](auto& f) -> auto& { return f.dsp.shading; }, 0, 2)
      .field(
          "dsp.ka", [](auto& f) -> auto& { return f.dsp.ka; })
      .field(
          "dsp.kd", [](auto& f) -> auto& { return f.dsp.kd; })
      .field(
          "dsp.ert", [](auto& f) -> auto& { return f.dsp.ert; })
      .array(
          "dsp.intensity", 2, [](auto& f) -> auto& { return f.dsp.intensity; })
      .array(
          "dsp.L0", 3, [](auto& f) -> auto& { return f.dsp.L[0]; })
      .array(
          "dsp.L1", 3, [](auto& f) -> auto& { return f.dsp.L[1]; })
      .array(
          "dsp.H0", 3, [](auto& f) -> auto& { return f.dsp.H[0]; })
      .array(
          "dsp.H1", 3, [](auto& f) -> auto& { return f.dsp.H[1]; })
      .array(
          "dsp.alpha_view", nv, [](auto& f) -> auto& { return f.dsp.alpha_view; })
      .array(
          "dsp.alpha_light", nv, [](auto& f) -> auto& { return f.dsp.alpha_light; })
      .array(
          "dsp.rgb", 3 * nv, [](auto& f) -> auto& { return f.dsp.rgb; })
      .array(
          "dsp.ks", nv, [](auto& f) -> auto& { return f.dsp.ks; })
      .array(
          "dsp.spec_pow", 1024, [](auto& f) -> auto& { return f.dsp.spec_pow; })
      .array(
          "dsp.shift", size_t(slices), [](auto& f) -> auto& { return f.dsp.shift; })
      .array(
          "dsp.zscale", size_t(slices), [](auto& f) -> auto& { return f.dsp.zscale; });
  return l;
}

}  // namespace vrw::rtl::virim
