#include "models/virim/rtl_models/dsp_program.h"

#include <algorithm>
#include <string>

#include "reference/error.h"
#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

namespace {
// Integer square root (floor), the DSP's |G|.
uint64_t isqrt(uint64_t v) {
  uint64_t r = 0, bit = uint64_t(1) << 62;
  while (bit > v) bit >>= 2;
  while (bit) {
    if (v >= r + bit) {
      v -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return r;
}
}  // namespace

void DspProgram::validate(const std::string& who, int slices) const {
  const size_t nv = size_t(1) << lut_value_bits;
  if (alpha_view.size() != nv || alpha_light.size() != nv || rgb.size() != 3 * nv || ks.size() != nv ||
      spec_pow.size() != 1024 || shift.size() != size_t(slices) || zscale.size() != size_t(slices))
    throw param_error(who + ": DSP program tables do not match the frame (" + std::to_string(nv) + " LUT entries, " +
                      std::to_string(slices) + " slices)");
  check_range(who, "accumulator bits", accum_bits, std::max({alpha_bits, color_bits, ks_bits, normal_bits}), 24);
}

void PlaneState::reset(int W, int64_t one) {
  for (auto& r : rho) r.assign(size_t(W), 0);
  for (auto& g : gx) g.assign(size_t(W), 0);
  for (auto& g : gy) g.assign(size_t(W), 0);
  A.assign(size_t(W), 0);
  C.assign(size_t(W) * 3, 0);
  T1.assign(size_t(W), one);
  next.assign(size_t(W), 0);
  done.assign(size_t(W), 0);
  hit.assign(size_t(W), 0);
  shadowed = false;
  shaded = early_terminated = 0;
}

HeidelbergProgram::HeidelbergProgram(const DspProgram& prog, int width, int slices) : p_(prog), W_(width), K_(slices) {}

bool HeidelbergProgram::slice(PlaneState& s, int k) const {
  const int W = W_;
  const int NB = p_.normal_bits, AB = p_.accum_bits, LF = p_.light_frac_bits;
  const int e = p_.density_bits - p_.grad_bits, vshift = p_.density_bits - p_.lut_value_bits;
  const int ashift = AB - p_.alpha_bits;
  const int64_t one_n = int64_t(1) << NB, one_a = int64_t(1) << AB, half_a = one_a >> 1;
  const int64_t one_l = int64_t(1) << LF, lmask = one_l - 1;
  const bool heid = p_.shading == DspShading::kHeidelberg, lit = p_.shading != DspShading::kNone;
  const std::vector<uint16_t>& prev = s.rho[size_t(k % 3)];
  const std::vector<uint16_t>& cur = s.rho[size_t((k + 1) % 3)];
  const std::vector<uint16_t>& nxt = s.rho[size_t((k + 2) % 3)];
  const std::vector<int16_t>& gxk = s.gx[size_t((k + 1) % 2)];
  const std::vector<int16_t>& gyk = s.gy[size_t((k + 1) % 2)];
  auto clamp_dot = [&](const int64_t a[3], const int64_t b[3]) {
    return std::min(one_n, std::max<int64_t>(0, (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) >> NB));
  };
  for (int u = 0; u < W; ++u) {
    const size_t uu = size_t(u);
    // 7: classification.
    const int vi = int(cur[uu] >> vshift);
    const int64_t av = p_.alpha_view[size_t(vi)], al = p_.alpha_light[size_t(vi)];
    if (av == 0 && al == 0) continue;
    if (av != 0 && !s.done[uu]) {
      int64_t c[3];
      for (int q = 0; q < 3; ++q) c[q] = int64_t(p_.rgb[size_t(vi) * 3 + size_t(q)]) << (AB - p_.color_bits);
      if (lit) {
        // 8: gradient (X, Y from the Sobel; Z along the ray).
        const int64_t dz = int64_t(nxt[uu]) - int64_t(prev[uu]);
        const int64_t g[3] = {gxk[uu], gyk[uu], (dz * p_.zscale[size_t(k)] + (int64_t(1) << (14 + e))) >> (15 + e)};
        const uint64_t mag = isqrt(uint64_t(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
        // 9: Phong with the two lights, each attenuated on its way in.
        const int64_t el[2] = {heid ? (p_.intensity[0] * (one_a - s.A[uu])) >> AB : p_.intensity[0],
                               heid ? (p_.intensity[1] * s.T1[uu]) >> AB : p_.intensity[1]};
        int64_t diff = 0, spec = 0;
        if (mag == 0) {
          diff = el[0] + el[1];
        } else {
          int64_t n[3];
          for (int a = 0; a < 3; ++a) n[a] = -(g[a] * one_n) / int64_t(mag);
          if (n[2] > 0)
            for (auto& x : n) x = -x;
          for (int l = 0; l < 2; ++l) {
            diff += (el[l] * clamp_dot(n, p_.L[l])) >> NB;
            const int64_t sp = p_.spec_pow[size_t((clamp_dot(n, p_.H[l]) * 1023 + (one_n >> 1)) >> NB)];
            spec += (el[l] * sp) >> NB;
          }
        }
        const int64_t f = p_.ka + ((p_.kd * diff) >> NB);
        const int64_t kss = int64_t(p_.ks[size_t(vi)]) << (AB - p_.ks_bits);
        for (int q = 0; q < 3; ++q) c[q] = std::min(one_a, ((c[q] * f) >> NB) + ((kss * spec) >> NB));
      }
      // 10: front-to-back compositing.
      int64_t& acc = s.A[uu];
      const int64_t w = ((one_a - acc) * (av << ashift) + half_a) >> AB;
      for (int q = 0; q < 3; ++q) s.C[uu * 3 + size_t(q)] += (w * c[q] + half_a) >> AB;
      acc += w;
      ++s.shaded;
      s.hit[uu] = 1;
      if (acc >= p_.ert) {
        s.done[uu] = 1;
        ++s.early_terminated;
      }
    }
    // 11: light 1 absorbed on its way in.
    if (al != 0) {
      s.T1[uu] -= (s.T1[uu] * (al << ashift) + half_a) >> AB;
      s.shadowed = true;
    }
  }
  if (heid && s.shadowed && k + 1 < K_) {
    const int64_t sh = p_.shift[size_t(k)];
    for (int u = 0; u < W; ++u) {
      const int64_t x = (int64_t(u) << LF) - sh, i = x >> LF, f = x & lmask;
      const int64_t a = (i >= 0 && i < W) ? s.T1[size_t(i)] : one_a;
      const int64_t b = (i + 1 >= 0 && i + 1 < W) ? s.T1[size_t(i + 1)] : one_a;
      s.next[size_t(u)] = (a * (one_l - f) + b * f + (one_l >> 1)) >> LF;
    }
    s.T1.swap(s.next);
    return true;
  }
  return false;
}

void HeidelbergProgram::pixels(const PlaneState& s, int64_t* out) const {
  for (int u = 0; u < W_; ++u) {
    for (int q = 0; q < 3; ++q) out[u * 4 + q] = s.C[size_t(u) * 3 + size_t(q)];
    out[u * 4 + 3] = s.A[size_t(u)];
  }
}

}  // namespace vrw::rtl::virim
