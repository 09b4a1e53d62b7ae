#include "cube3_registers.h"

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

struct Writer {
  std::vector<uint32_t> w;
  void u(uint32_t v) { w.push_back(v); }
  void i(int64_t v) { w.push_back(uint32_t(int32_t(v))); }
  void l(int64_t v) {
    w.push_back(uint32_t(uint64_t(v)));
    w.push_back(uint32_t(uint64_t(v) >> 32));
  }
};
struct Reader {
  const std::vector<uint32_t>& w;
  size_t p = 0;
  uint32_t u() {
    if (p >= w.size()) throw param_error("Cube-3 registers: register file shorter than the frame layout");
    return w[p++];
  }
  int64_t i() { return int32_t(u()); }
  int64_t l() {
    const uint64_t lo = u(), hi = u();
    return int64_t(lo | (hi << 32));
  }
};
}  // namespace

size_t register_words(int n, const Cube3Widths& wd) {
  Cube3Frame f;
  const size_t nv = size_t(1) << wd.lut_value_bits, ng = size_t(1) << wd.lut_grad_bits;
  f.seq.tu.assign(size_t(n), 0), f.seq.tw = f.seq.tu, f.trilin.fu = f.seq.tu, f.trilin.fw = f.seq.tu;
  f.shader.tau.assign(nv * ng, 0), f.shader.opaque.assign(nv * ng, 0), f.shader.rgb.assign(nv * 3, 0);
  f.shader.ks.assign(nv, 0), f.shader.spec_pow.assign(1024, 0);
  return encode_registers(f, n, wd).size();
}

std::vector<uint32_t> encode_registers(const Cube3Frame& f, int n, const Cube3Widths& wd) {
  Writer o;
  o.u(kMagic);
  o.u(uint32_t(n));
  o.u(uint32_t(f.rpc.scheme));
  for (int a = 0; a < 3; ++a) o.u(uint32_t(f.seq.vol_axis[size_t(a)]));
  o.u((f.seq.flip[0] ? 1u : 0u) | (f.seq.flip[1] ? 2u : 0u) | (f.seq.flip[2] ? 4u : 0u));
  o.i(f.seq.first_prp), o.i(f.seq.last_prp), o.i(f.seq.col0);
  o.i(f.rb.width), o.i(f.rb.volume_rows), o.i(f.abc.rays), o.i(f.abc.first_plane);
  o.i(f.base_width), o.i(f.base_height), o.i(f.b_min);
  o.l(f.abc.DU), o.l(f.abc.DW);
  for (int a = 0; a < 3; ++a) o.l(f.abc.ax[size_t(a)]);
  o.l(f.rpc.ert), o.l(int64_t(f.rpc.xray_scale));
  const ShaderFrame& s = f.shader;
  o.l(s.grad_index_scale), o.l(s.ka), o.l(s.kd), o.l(s.intensity), o.l(s.len);
  for (int a = 0; a < 3; ++a) o.l(s.L[size_t(a)]), o.l(s.V[size_t(a)]), o.l(s.H[size_t(a)]);
  o.i(s.col0), o.l(s.DU), o.l(s.DW), o.i(s.nu), o.i(s.nw), o.i(s.nm), o.u(s.shading ? 1u : 0u);
  for (int t = 0; t < n; ++t) o.i(f.seq.tu[size_t(t)]), o.i(f.seq.tw[size_t(t)]);
  for (int t = 0; t < n; ++t) o.i(f.trilin.fu[size_t(t)]), o.i(f.trilin.fw[size_t(t)]);
  const size_t nv = size_t(1) << wd.lut_value_bits, ng = size_t(1) << wd.lut_grad_bits;
  if (s.tau.size() != nv * ng || s.opaque.size() != nv * ng || s.rgb.size() != nv * 3 || s.ks.size() != nv ||
      s.spec_pow.size() != 1024)
    throw param_error("Cube-3 registers: LUT sizes do not match the LUT index widths");
  for (size_t i = 0; i < nv * ng; ++i) o.u(s.tau[i] | (uint32_t(s.opaque[i] != 0) << 31));
  for (size_t i = 0; i < nv * 3; ++i) o.u(s.rgb[i]);
  for (size_t i = 0; i < nv; ++i) o.u(s.ks[i]);
  for (size_t i = 0; i < 1024; ++i) o.u(s.spec_pow[i]);
  return o.w;
}

Cube3Frame decode_registers(const std::vector<uint32_t>& words, int n, const Cube3Widths& wd) {
  Reader r{words};
  if (r.u() != kMagic) throw param_error("Cube-3 registers: no frame loaded (bad magic word)");
  if (int(r.u()) != n) throw param_error("Cube-3 registers: the frame was set up for another n");
  Cube3Frame f;
  const uint32_t scheme = r.u();
  if (scheme > 4) throw param_error("Cube-3 registers: unknown projection scheme");
  f.rpc.scheme = RpcScheme(scheme);
  for (int a = 0; a < 3; ++a) {
    const uint32_t ax = r.u();
    if (ax > 2) throw param_error("Cube-3 registers: bad axis");
    f.seq.vol_axis[size_t(a)] = int(ax);
  }
  const uint32_t fl = r.u();
  for (int a = 0; a < 3; ++a) f.seq.flip[size_t(a)] = (fl >> a) & 1;
  f.seq.first_prp = int(r.i()), f.seq.last_prp = int(r.i()), f.seq.col0 = int(r.i());
  f.rb.width = int(r.i()), f.rb.volume_rows = int(r.i()), f.abc.rays = int(r.i()), f.abc.first_plane = int(r.i());
  f.base_width = int(r.i()), f.base_height = int(r.i()), f.b_min = int(r.i());
  f.abc.DU = r.l(), f.abc.DW = r.l();
  for (int a = 0; a < 3; ++a) f.abc.ax[size_t(a)] = r.l();
  f.rpc.ert = r.l(), f.rpc.xray_scale = uint64_t(r.l());
  ShaderFrame& s = f.shader;
  s.grad_index_scale = r.l(), s.ka = r.l(), s.kd = r.l(), s.intensity = r.l(), s.len = r.l();
  for (int a = 0; a < 3; ++a) s.L[size_t(a)] = r.l(), s.V[size_t(a)] = r.l(), s.H[size_t(a)] = r.l();
  s.col0 = int(r.i()), s.DU = r.l(), s.DW = r.l(), s.nu = int(r.i()), s.nw = int(r.i()), s.nm = int(r.i());
  s.shading = r.u() != 0;
  f.seq.tu.resize(size_t(n)), f.seq.tw.resize(size_t(n)), f.trilin.fu.resize(size_t(n)), f.trilin.fw.resize(size_t(n));
  for (int t = 0; t < n; ++t) f.seq.tu[size_t(t)] = int(r.i()), f.seq.tw[size_t(t)] = int(r.i());
  for (int t = 0; t < n; ++t) f.trilin.fu[size_t(t)] = int(r.i()), f.trilin.fw[size_t(t)] = int(r.i());
  const size_t nv = size_t(1) << wd.lut_value_bits, ng = size_t(1) << wd.lut_grad_bits;
  s.tau.resize(nv * ng), s.opaque.resize(nv * ng), s.rgb.resize(nv * 3), s.ks.resize(nv), s.spec_pow.resize(1024);
  for (size_t i = 0; i < nv * ng; ++i) {
    const uint32_t v = r.u();
    s.tau[i] = v & 0x7fffffffu;
    s.opaque[i] = uint8_t(v >> 31);
  }
  for (size_t i = 0; i < nv * 3; ++i) s.rgb[i] = uint16_t(r.u());
  for (size_t i = 0; i < nv; ++i) s.ks[i] = uint16_t(r.u());
  for (size_t i = 0; i < 1024; ++i) s.spec_pow[i] = r.u();
  // Derived copies shared by several units.
  f.rb.first_prp = f.seq.first_prp;
  f.rb.last_prp = f.seq.last_prp;
  f.rb.tw = f.seq.tw;
  f.rb.volume_cols = s.nu;
  f.rb.slices = s.nm;
  f.seq.dims = {s.nu, s.nw, s.nm};
  f.seq.col0 = s.col0;
  if (f.base_width != f.abc.rays - 2 || f.base_height != f.seq.last_prp - f.seq.first_prp - 2 ||
      f.rb.width != f.abc.rays + 1 || f.b_min != f.abc.first_plane + 1 || f.abc.first_plane != f.seq.first_prp)
    throw param_error("Cube-3 registers: inconsistent base-plane geometry");
  return f;
}

}  // namespace vrw::rtl::cube3
