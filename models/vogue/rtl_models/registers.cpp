#include "models/vogue/rtl_models/registers.h"

namespace vrw::rtl::vogue {

RegisterLayout<VogueFrame> frame_layout(const FixedPointConfig& cfg, int max_pixels) {
  const size_t nv = size_t(1) << cfg.lut_value_bits, ng = size_t(1) << cfg.lut_grad_bits;
  const int64_t one_n = int64_t(1) << cfg.normal_bits;
  RegisterLayout<VogueFrame> l("vogue registers");
  l.constant("magic", 0x766F6775u);  // "vogu"
  l.field(
      "gradient_mode", [](auto& f) -> auto& { return f.gradient; }, 0, 2);
  l.field(
      "projection", [](auto& f) -> auto& { return f.projection; }, 0, 4);
  l.field(
      "shading", [](auto& f) -> auto& { return f.shading; }, 0, 1);
  l.field(
      "fb.width", [](auto& f) -> auto& { return f.width; }, 1, max_pixels);
  l.field(
      "fb.height", [](auto& f) -> auto& { return f.height; }, 1, max_pixels);
  l.field(
      "asq.num_rays", [](auto& f) -> auto& { return f.num_rays; }, 0, max_pixels);
  l.field(
      "luts.grad_index_scale", [](auto& f) -> auto& { return f.grad_index_scale; }, 0, int64_t(1) << 48);
  l.array(
      "rex.axis_scale", 3, [](auto& f) -> auto& { return f.axis_scale; }, 0, int64_t(1) << 30);
  l.array(
      "colossus.world_scale", 3, [](auto& f) -> auto& { return f.world_scale; }, 0, int64_t(1) << 14);
  l.field(
      "colossus.ka", [](auto& f) -> auto& { return f.ka; }, 0, one_n);
  l.field(
      "colossus.kd", [](auto& f) -> auto& { return f.kd; }, 0, one_n);
  l.field(
      "colossus.num_lights", [](auto& f) -> auto& { return f.num_lights; }, 0, 4);
  l.array(
      "colossus.light_pos", 12, [](auto& f) -> auto& { return f.light_pos; });
  l.array(
      "colossus.light_intensity", 4, [](auto& f) -> auto& { return f.light_intensity; }, 0, 4 * one_n);
  l.field(
      "colossus.perspective", [](auto& f) -> auto& { return f.perspective; }, 0, 1);
  l.array(
      "colossus.view_vec", 3, [](auto& f) -> auto& { return f.view_vec; }, -one_n, one_n);
  l.array(
      "colossus.eye_pos", 3, [](auto& f) -> auto& { return f.eye_pos; });
  l.field(
      "colossus.depth_cue", [](auto& f) -> auto& { return f.depth_cue; }, 0, 1);
  l.field(
      "comet.ert", [](auto& f) -> auto& { return f.ert; }, 0, int64_t(1) << cfg.accum_bits);
  l.field(
      "comet.xray_scale", [](auto& f) -> auto& { return f.xray_scale; });
  l.array(
      "luts.alpha", nv * ng, [](auto& f) -> auto& { return f.alpha; }, 0, int64_t(1) << cfg.alpha_bits);
  l.array(
      "luts.opaque", nv * ng, [](auto& f) -> auto& { return f.opaque; }, 0, 1);
  l.array(
      "luts.rgb", nv * 3, [](auto& f) -> auto& { return f.rgb; }, 0, int64_t(1) << cfg.color_bits);
  l.array(
      "luts.ks", nv, [](auto& f) -> auto& { return f.ks; }, 0, int64_t(1) << cfg.ks_bits);
  l.array(
      "colossus.spec_pow", 1024, [](auto& f) -> auto& { return f.spec_pow; }, 0, one_n);
  return l;
}

RegisterLayout<RayEntry> ray_layout(int max_pixels, int max_count) {
  RegisterLayout<RayEntry> l("vogue ray table entry");
  l.field(
      "pixel", [](auto& r) -> auto& { return r.pixel; }, 0, max_pixels - 1);
  l.field(
      "count", [](auto& r) -> auto& { return r.count; }, 1, max_count);
  l.array(
      "p0", 3, [](auto& r) -> auto& { return r.p0; });
  l.array(
      "dp", 3, [](auto& r) -> auto& { return r.dp; });
  l.field(
      "cue0", [](auto& r) -> auto& { return r.cue0; });
  l.field(
      "dcue", [](auto& r) -> auto& { return r.dcue; });
  return l;
}

}  // namespace vrw::rtl::vogue
