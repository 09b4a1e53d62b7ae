#include "models/cube3/rtl_models/shader.h"
#include "models/cube3/rtl_models/lane_stage.h"

#include <algorithm>
#include <cmath>

namespace vrw::rtl::cube3 {

std::ostream& operator<<(std::ostream& os, const Leaf& l) {
  return os << "{tau " << l.tau << " c " << l.c[0] << "," << l.c[1] << "," << l.c[2] << " v " << l.value
            << (l.opaque ? " opq" : "") << (l.valid ? "" : " out") << "}";
}

void sc_trace(sc_core::sc_trace_file* tf, const Leaf& l, const std::string& name) {
  sc_core::sc_trace(tf, l.tau, name + ".tau");
  sc_core::sc_trace(tf, l.c[0], name + ".r");
  sc_core::sc_trace(tf, l.c[1], name + ".g");
  sc_core::sc_trace(tf, l.c[2], name + ".b");
  sc_core::sc_trace(tf, l.value, name + ".value");
  sc_core::sc_trace(tf, l.opaque, name + ".opaque");
  sc_core::sc_trace(tf, l.valid, name + ".valid");
}

void ShaderParams::validate(const std::string& who) const {
  auto in = [&](int v, int lo, int hi, const char* what) {
    if (v < lo || v > hi)
      throw param_error(who + ": " + what + " = " + std::to_string(v) + " outside " + std::to_string(lo) + ".." +
                        std::to_string(hi));
  };
  in(n, 2, 4096, "n");
  in(voxel_bits, 1, 16, "voxel_bits");
  in(lut_value_bits, 1, voxel_bits, "lut_value_bits");
  in(lut_grad_bits, 0, 12, "lut_grad_bits");
  in(accum_bits, 8, 24, "accum_bits");
  in(color_bits, 1, accum_bits, "color_bits");
  in(ks_bits, 1, accum_bits, "ks_bits");
  in(normal_bits, 4, 16, "normal_bits");
  in(depth_frac_bits, 1, 16, "depth_frac_bits");
  in(tau_bits, 1, 31, "tau_bits");
  in(pos_frac_bits, 1, 30, "pos_frac_bits");
}

Shader::Shader(sc_core::sc_module_name name, const ShaderParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  psat_ = int64_t(p_.accum_bits + 1) << p_.depth_frac_bits;
  out_ = LaneVec<Leaf>(size_t(p_.n));
  out_leaf.initialize(out_);
  on_clock(&Shader::tick);
}

void Shader::configure(const ShaderFrame& f) {
  const size_t nv = size_t(1) << p_.lut_value_bits, ng = size_t(1) << p_.lut_grad_bits;
  if (f.tau.size() != nv * ng || f.opaque.size() != nv * ng || f.rgb.size() != nv * 3 || f.ks.size() != nv ||
      f.spec_pow.size() != 1024)
    throw param_error(std::string(name()) + ": LUT sizes do not match the LUT index widths");
  f_ = f;
}

namespace {
uint64_t isqrt128(unsigned __int128 x) {  // floor(sqrt(x)), exact (bit by bit)
  unsigned __int128 r = 0, bit = (unsigned __int128)1 << 126;
  while (bit > x) bit >>= 2;
  for (; bit != 0; bit >>= 2) {
    if (x >= r + bit) {
      x -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
  }
  return uint64_t(r);
}
uint64_t isqrt64(uint64_t x) {
  uint64_t m = uint64_t(std::sqrt(double(x)));
  while (m > 0 && m * m > x) --m;
  while ((m + 1) * (m + 1) <= x) ++m;
  return m;
}
}  // namespace

void Shader::ray_setup(int64_t DUr, int64_t DWr, int64_t& len, std::array<int64_t, 3>& V,
                       std::array<int64_t, 3>& H) const {
  const int NB = p_.normal_bits, F = p_.pos_frac_bits;
  const int64_t D[3] = {DUr * f_.sp[0], DWr * f_.sp[1], (int64_t(1) << F) * f_.sp[2]};
  unsigned __int128 d2 = 0;
  for (int64_t x : D) d2 += (unsigned __int128)((__int128)x * x);
  const int64_t mag = int64_t(isqrt128(d2));
  const int64_t den = int64_t(1) << (F + 12);  // S = 1
  len = int64_t(((__int128)mag * 65536 + den / 2) / den);
  int64_t hs[3];
  uint64_t h2 = 0;
  for (int q = 0; q < 3; ++q) {
    V[size_t(q)] = -int64_t(((__int128)D[q] * ((__int128)1 << NB)) / mag);
    hs[q] = f_.L[size_t(q)] + V[size_t(q)];
    h2 += uint64_t(hs[q] * hs[q]);
  }
  const int64_t hm = int64_t(isqrt64(h2));
  for (int q = 0; q < 3; ++q) H[size_t(q)] = hm == 0 ? 0 : hs[q] * (int64_t(1) << NB) / hm;
}

void Shader::tick() {
  if (rst.read()) {
    out_valid.write(false);
    return;
  }
  bool valid = false;
  if (in_valid.read()) {
    const auto& S = in_sample.read();
    const auto& GU = in_gu.read();
    const auto& GW = in_gw.read();
    const auto& GM = in_gm.read();
    const int b = in_plane.read(), ia = in_ray.read();
    const int NB = p_.normal_bits, AB = p_.accum_bits, F = p_.pos_frac_bits, gb = p_.lut_grad_bits;
    const int64_t one_n = int64_t(1) << NB, one_a = int64_t(1) << AB;
    const int64_t a = int64_t(f_.col0) + ia;
    const int64_t umax = int64_t(f_.nu - 1) << F, wmax = int64_t(f_.nw - 1) << F;
    const int64_t one_f = int64_t(1) << F;
    int64_t DUr = f_.DU, DWr = f_.DW, len = f_.len;
    std::array<int64_t, 3> V = f_.V, H = f_.H;
    if (f_.perspective) {
      DUr = f_.DU0 + ((a * f_.KAP) >> 16), DWr = f_.DW0 + ((int64_t(b) * f_.KAP) >> 16);
      ray_setup(DUr, DWr, len, V, H);
    }
    for (int t = 0; t < p_.n; ++t) {
      Leaf& lf = out_[size_t(t)];
      // a and b can be negative (rays left of and above the volume): multiply, do not shift.
      const int64_t U = a * one_f + int64_t(t) * DUr, Wp = int64_t(b) * one_f + int64_t(t) * DWr;
      lf.valid = t < f_.nm && U >= 0 && U <= umax && Wp >= 0 && Wp <= wmax;
      const int64_t s = S[size_t(t)];
      lf.value = uint16_t(s);
      const int64_t g[3] = {GU[size_t(t)], GW[size_t(t)], GM[size_t(t)]};
      const uint64_t sq = uint64_t(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      uint64_t mag = uint64_t(std::sqrt(double(sq)));
      while (mag > 0 && mag * mag > sq) --mag;
      while ((mag + 1) * (mag + 1) <= sq) ++mag;
      const size_t vi = size_t(s >> (p_.voxel_bits - p_.lut_value_bits));
      const uint64_t gi = std::min<uint64_t>(uint64_t((1 << gb) - 1), (mag * uint64_t(f_.grad_index_scale)) >> 24);
      const size_t li = (vi << gb) | size_t(gi);
      lf.tau = int32_t(std::min(psat_, (int64_t(f_.tau[li]) * len + (int64_t(1) << 15)) >> 16));
      lf.opaque = f_.opaque[li] != 0;
      // Light.
      int64_t diff = 0, spec = 0;
      if (!f_.shading) {
        diff = -1;  // unshaded: f = 2^NB below
      } else if (mag == 0) {
        diff = one_n;
      } else {
        int64_t nrm[3];
        for (int q = 0; q < 3; ++q) nrm[q] = -(g[q] * one_n) / int64_t(mag);
        if (nrm[0] * V[0] + nrm[1] * V[1] + nrm[2] * V[2] < 0)
          for (auto& x : nrm) x = -x;
        auto dot = [&](const std::array<int64_t, 3>& v) {  // L, or the ray's H
          return std::min(one_n, std::max<int64_t>(0, (nrm[0] * v[0] + nrm[1] * v[1] + nrm[2] * v[2]) >> NB));
        };
        diff = (f_.intensity * dot(f_.L)) >> NB;
        spec = (f_.intensity * int64_t(f_.spec_pow[size_t((dot(H) * 1023 + (one_n >> 1)) >> NB)])) >> NB;
      }
      const int64_t fl = diff < 0 ? one_n : f_.ka + ((f_.kd * diff) >> NB);
      const int64_t k = int64_t(f_.ks[vi]) << (AB - p_.ks_bits);
      for (int q = 0; q < 3; ++q) {
        const int64_t col = int64_t(f_.rgb[vi * 3 + size_t(q)]) << (AB - p_.color_bits);
        lf.c[q] = int32_t(std::min(one_a, ((col * fl) >> NB) + ((k * spec) >> NB)));
      }
      if (t == lane_) l_mag_ = uint32_t(mag);
    }
    l_leaf_ = out_[size_t(lane_)];
    out_leaf.write(out_);
    out_plane.write(b);
    out_ray.write(ia);
    out_len.write(len);
    valid = true;
  }
  out_valid.write(valid);
}

void Shader::trace(vrw::sc::VcdTrace& tf, int lane, bool wide) {
  const std::string l = trace_lane_stage(tf, *this, lane, p_.n, lane_);
  const std::string n = name();
  if (wide) trace_lanes(tf, out_, n + ".out_leaf");
  tf.trace(l_mag_, l + ".grad_mag");
  if (tf.file()) sc_trace(tf.file(), l_leaf_, l + ".leaf");  // our overload (VcdTrace qualifies sc_core::)
}

}  // namespace vrw::rtl::cube3
