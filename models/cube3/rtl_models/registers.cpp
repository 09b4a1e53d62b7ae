#include "models/cube3/rtl_models/registers.h"

namespace vrw::rtl::cube3 {

void Cube3Widths::validate(const std::string& who) const {
  ShaderParams sp;
  sp.voxel_bits = voxel_bits, sp.lut_value_bits = lut_value_bits, sp.lut_grad_bits = lut_grad_bits;
  sp.color_bits = color_bits, sp.ks_bits = ks_bits, sp.normal_bits = normal_bits, sp.accum_bits = accum_bits;
  sp.depth_frac_bits = depth_frac_bits, sp.tau_bits = tau_bits, sp.pos_frac_bits = pos_frac_bits;
  sp.validate(who);
  if (weight_bits < 1 || weight_bits > pos_frac_bits) throw param_error(who + ": weight_bits must be 1..pos_frac_bits");
  if (grad_bits < 2 || grad_bits > voxel_bits + 2) throw param_error(who + ": grad_bits must be 2..voxel_bits+2");
}

namespace {
constexpr uint32_t kMagic = 0xC0BE3003u;
constexpr size_t kSpecPowEntries = 1024;
}  // namespace

RegisterLayout<Cube3Frame> register_layout(int n, const Cube3Widths& wd) {
  const size_t N = size_t(n), nv = size_t(1) << wd.lut_value_bits, ng = size_t(1) << wd.lut_grad_bits;
  RegisterLayout<Cube3Frame> l("Cube-3 registers");
  l.constant("magic", kMagic);
  l.constant("n", uint32_t(n));
  l.field(
      "rpc.scheme", [](auto& f) -> auto& { return f.rpc.scheme; }, 0, 4);
  l.array(
      "seq.vol_axis", 3, [](auto& f) -> auto& { return f.seq.vol_axis; }, 0, 2);
  l.custom(
      "seq.flip", 1,
      [](const Cube3Frame& f, uint32_t* w) {
        w[0] = (f.seq.flip[0] ? 1u : 0u) | (f.seq.flip[1] ? 2u : 0u) | (f.seq.flip[2] ? 4u : 0u);
      },
      [](const uint32_t* w, Cube3Frame& f) {
        for (int a = 0; a < 3; ++a) f.seq.flip[size_t(a)] = (w[0] >> a) & 1;
      });
  l.field(
      "seq.first_prp", [](auto& f) -> auto& { return f.seq.first_prp; });
  l.field(
      "seq.last_prp", [](auto& f) -> auto& { return f.seq.last_prp; });
  l.field(
      "seq.col0", [](auto& f) -> auto& { return f.seq.col0; });
  l.field(
      "seq.fetch", [](auto& f) -> auto& { return f.seq.fetch; }, 0, 1);
  // Perspective: the flag, the slopes of ray 0 and the spread (templates.h), the host's
  // reciprocal-spread table, spacings and weighted-sum scale.
  l.field(
      "persp", [](auto& f) -> auto& { return f.seq.perspective; });
  l.field(
      "persp.DU0", [](auto& f) -> auto& { return f.abc.DU0; });
  l.field(
      "persp.DW0", [](auto& f) -> auto& { return f.abc.DW0; });
  l.field(
      "persp.KAP", [](auto& f) -> auto& { return f.abc.KAP; }, 0, INT64_MAX);
  l.array(
      "persp.rs", N, [](auto& f) -> auto& { return f.abc.rs; });
  l.array(
      "persp.sp", 3, [](auto& f) -> auto& { return f.shader.sp; });
  l.field(
      "persp.xray_scale_ref", [](auto& f) -> auto& { return f.rpc.xray_scale_ref; });
  l.field(
      "rb.width", [](auto& f) -> auto& { return f.rb.width; });
  l.field(
      "rb.volume_rows", [](auto& f) -> auto& { return f.rb.volume_rows; });
  l.field(
      "abc.rays", [](auto& f) -> auto& { return f.abc.rays; });
  l.field(
      "abc.first_plane", [](auto& f) -> auto& { return f.abc.first_plane; });
  l.field(
      "base_width", [](auto& f) -> auto& { return f.base_width; });
  l.field(
      "base_height", [](auto& f) -> auto& { return f.base_height; });
  l.field(
      "b_min", [](auto& f) -> auto& { return f.b_min; });
  l.field(
      "abc.DU", [](auto& f) -> auto& { return f.abc.DU; });
  l.field(
      "abc.samples", [](auto& f) -> auto& { return f.abc.samples; }, 6, 12);
  l.field(
      "abc.DW", [](auto& f) -> auto& { return f.abc.DW; });
  l.array(
      "abc.ax", 3, [](auto& f) -> auto& { return f.abc.ax; });
  l.field(
      "rpc.ert", [](auto& f) -> auto& { return f.rpc.ert; });
  l.field(
      "rpc.xray_scale", [](auto& f) -> auto& { return f.rpc.xray_scale; });
  l.field(
      "shader.grad_index_scale", [](auto& f) -> auto& { return f.shader.grad_index_scale; });
  l.field(
      "shader.ka", [](auto& f) -> auto& { return f.shader.ka; });
  l.field(
      "shader.kd", [](auto& f) -> auto& { return f.shader.kd; });
  l.field(
      "shader.intensity", [](auto& f) -> auto& { return f.shader.intensity; });
  l.field(
      "shader.len", [](auto& f) -> auto& { return f.shader.len; });
  l.array(
      "shader.L", 3, [](auto& f) -> auto& { return f.shader.L; });
  l.array(
      "shader.V", 3, [](auto& f) -> auto& { return f.shader.V; });
  l.array(
      "shader.H", 3, [](auto& f) -> auto& { return f.shader.H; });
  l.field(
      "shader.col0", [](auto& f) -> auto& { return f.shader.col0; });
  l.field(
      "shader.DU", [](auto& f) -> auto& { return f.shader.DU; });
  l.field(
      "shader.DW", [](auto& f) -> auto& { return f.shader.DW; });
  l.field(
      "shader.nu", [](auto& f) -> auto& { return f.shader.nu; }, 0, n);
  l.field(
      "shader.nw", [](auto& f) -> auto& { return f.shader.nw; }, 0, n);
  l.field(
      "shader.nm", [](auto& f) -> auto& { return f.shader.nm; }, 0, n);
  l.field(
      "shader.shading", [](auto& f) -> auto& { return f.shader.shading; });
  l.array(
      "seq.tu", N, [](auto& f) -> auto& { return f.seq.tu; });
  l.array(
      "seq.tw", N, [](auto& f) -> auto& { return f.seq.tw; });
  l.array(
      "trilin.fu", N, [](auto& f) -> auto& { return f.trilin.fu; });
  l.array(
      "trilin.fw", N, [](auto& f) -> auto& { return f.trilin.fw; });
  // tau (31 bits) and the opaque flag share a word per LUT entry.
  l.custom(
      "shader.tau_opaque", nv * ng,
      [nv, ng](const Cube3Frame& f, uint32_t* w) {
        const ShaderFrame& s = f.shader;
        if (s.tau.size() != nv * ng || s.opaque.size() != nv * ng)
          throw param_error("Cube-3 registers: LUT sizes do not match the LUT index widths");
        for (size_t i = 0; i < nv * ng; ++i) w[i] = s.tau[i] | (uint32_t(s.opaque[i] != 0) << 31);
      },
      [nv, ng](const uint32_t* w, Cube3Frame& f) {
        ShaderFrame& s = f.shader;
        s.tau.resize(nv * ng), s.opaque.resize(nv * ng);
        for (size_t i = 0; i < nv * ng; ++i) s.tau[i] = w[i] & 0x7fffffffu, s.opaque[i] = uint8_t(w[i] >> 31);
      });
  l.array(
      "shader.rgb", nv * 3, [](auto& f) -> auto& { return f.shader.rgb; });
  l.array(
      "shader.ks", nv, [](auto& f) -> auto& { return f.shader.ks; });
  l.array(
      "shader.spec_pow", kSpecPowEntries, [](auto& f) -> auto& { return f.shader.spec_pow; });
  return l;
}

size_t register_words(int n, const Cube3Widths& wd) { return register_layout(n, wd).words(); }

std::vector<uint32_t> encode_registers(const Cube3Frame& f, int n, const Cube3Widths& wd) {
  return register_layout(n, wd).encode(f);
}

Cube3Frame decode_registers(const std::vector<uint32_t>& words, int n, const Cube3Widths& wd) {
  Cube3Frame f;
  register_layout(n, wd).decode(words, f);
  ShaderFrame& s = f.shader;
  // Derived copies shared by several units.
  f.rb.first_prp = f.seq.first_prp;
  f.rb.last_prp = f.seq.last_prp;
  f.rb.tw = f.seq.tw;
  f.rb.volume_cols = s.nu;
  f.rb.slices = s.nm;
  f.seq.dims = {s.nu, s.nw, s.nm};
  f.seq.col0 = s.col0;
  // Perspective copies.
  const bool persp = f.seq.perspective;
  f.seq.F = wd.pos_frac_bits, f.seq.DW0 = f.abc.DW0, f.seq.KAP = f.abc.KAP;
  f.rb.perspective = f.trilin.perspective = f.abc.perspective = s.perspective = f.rpc.perspective = persp;
  f.rb.col0 = f.abc.col0 = s.col0, f.rb.F = wd.pos_frac_bits, f.rb.W = wd.weight_bits;
  f.rb.DU0 = s.DU0 = f.abc.DU0, f.rb.DW0 = s.DW0 = f.abc.DW0, f.rb.KAP = s.KAP = f.abc.KAP;
  if (!persp) f.abc.rs.clear();
  if (f.base_width != f.abc.rays - 2 || f.base_height != f.seq.last_prp - f.seq.first_prp - 2 ||
      f.rb.width != f.abc.rays + 1 || f.b_min != f.abc.first_plane + 1 || f.abc.first_plane != f.seq.first_prp)
    throw param_error("Cube-3 registers: inconsistent base-plane geometry");
  return f;
}

}  // namespace vrw::rtl::cube3
