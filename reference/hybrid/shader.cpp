#include "reference/hybrid/shader.h"

#include <algorithm>
#include <cmath>

#include "reference/image_order_fixed.h"  // isqrt64

namespace vrw {

void hybrid_light_dirs(const Camera& cam, const RenderParams& p, Vec3& L, Vec3& V) {
  const Vec3 lp = p.lights.empty() ? Vec3{-1, -1, -2} : p.lights[0].position;
  L = normalize(cam.right() * lp.x + cam.down() * lp.y + cam.forward() * lp.z);
  V = -cam.forward();
}

HybridShaderFixed::HybridShaderFixed(const Volume& vol, const HybridParams& hp, const HybridGeometry& geo,
                                     const Camera& cam)
    : cfg(hp.fixed) {
  const RenderParams& p = hp.render;
  const int V_ = cfg.voxel_bits, vb = cfg.lut_value_bits, gb = cfg.lut_grad_bits, NB = cfg.normal_bits;
  const int nv = 1 << vb, ng = 1 << gb, Q = cfg.depth_frac_bits;
  const double tau_max = double((int64_t(1) << cfg.tau_bits) - 1);
  tau.resize(size_t(nv) * ng);
  opaque.resize(tau.size());
  // Entries hold the TF at the centre of each index bin (as the image-order LUTs).
  for (int vi = 0; vi < nv; ++vi) {
    const double x = (vi + 0.5) / nv;
    const double op = p.tf.opacity(x);
    for (int gi = 0; gi < ng; ++gi) {
      const double a_raw = std::min(1.0, op * p.tf.gradient_opacity((gi + 0.5) / ng));
      const double depth =
          a_raw >= 1.0 ? tau_max : std::min(tau_max, std::round(-std::log2(1.0 - a_raw) * double(1 << Q)));
      tau[size_t(vi) * ng + gi] = uint32_t(depth);
      opaque[size_t(vi) * ng + gi] = a_raw >= p.opaque_threshold && a_raw > 0;
    }
  }
  fill_color_luts(p.tf, vb, cfg.color_bits, cfg.ks_bits, rgb, ks);
  spec_pow = specular_power_table(p.specular_power, NB);
  grad_index_scale = gradient_index_scale(p.tf.gradient_max, V_, cfg.grad_bits, gb);
  ka = round_fixed(p.ambient, NB);
  kd = round_fixed(p.diffuse, NB);
  intensity = round_fixed(p.lights.empty() ? 1.0 : p.lights[0].intensity, NB);
  Vec3 Lw, Vw;
  hybrid_light_dirs(cam, p, Lw, Vw);
  const Vec3 Lt = geo.to_traversal(Lw), Vt = geo.to_traversal(Vw), Ht = normalize(Lt + Vt);
  for (int a = 0; a < 3; ++a) {
    L[a] = round_fixed(Lt[a], NB);
    V[a] = round_fixed(Vt[a], NB);
    H[a] = round_fixed(Ht[a], NB);
  }
  const double ref = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  len = round_fixed(geo.sample_length / ref, 16);
  psat = int64_t(cfg.accum_bits + 1) << Q;
  F = geo.F;
  S = geo.S;
  for (int t = 0; t < 3; ++t) sp[t] = round_fixed(vol.spacing[size_t(geo.vol_axis[size_t(t)])] / ref, 12);
  if (geo.perspective) {
    Ray r;
    ray_setup(0, 0, r);
    len = r.len;
  }
}

uint64_t hybrid_isqrt128(unsigned __int128 x) {
  unsigned __int128 r = 0, bit = (unsigned __int128)1 << 126;
  while (bit > x) bit >>= 2;
  while (bit != 0) {
    if (x >= r + bit) {
      x -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return uint64_t(r);
}

void HybridShaderFixed::ray_setup(int64_t DUr, int64_t DWr, Ray& r) const {
  const int NB = cfg.normal_bits;
  const int64_t D[3] = {DUr * sp[0], DWr * sp[1], (int64_t(1) << F) * sp[2]};
  unsigned __int128 d2 = 0;
  for (int64_t x : D) d2 += (unsigned __int128)((__int128)x * x);
  const int64_t mag = int64_t(hybrid_isqrt128(d2));
  const int64_t den = int64_t(S) << (F + 12);
  r.len = int64_t(((__int128)mag * 65536 + den / 2) / den);
  int64_t hs[3];
  uint64_t h2 = 0;
  for (int a = 0; a < 3; ++a) {
    r.V[a] = -int64_t(((__int128)D[a] * ((__int128)1 << NB)) / mag);  // D may be negative: multiply, not shift
    hs[a] = L[a] + r.V[a];
    h2 += uint64_t(hs[a] * hs[a]);
  }
  const int64_t hm = int64_t(isqrt64(h2));
  for (int a = 0; a < 3; ++a) r.H[a] = hm == 0 ? 0 : hs[a] * (int64_t(1) << NB) / hm;
}

int64_t HybridShaderFixed::sample_tau(size_t li, int64_t ray_len) const {
  return std::min(psat, (int64_t(tau[li]) * ray_len + (int64_t(1) << 15)) >> 16);
}

size_t HybridShaderFixed::lut_index(int64_t sample, uint64_t mag) const {
  const int gb = cfg.lut_grad_bits;
  const uint64_t gi = std::min<uint64_t>(uint64_t((1 << gb) - 1), (mag * uint64_t(grad_index_scale)) >> 24);
  return (size_t(sample >> (cfg.voxel_bits - cfg.lut_value_bits)) << gb) | size_t(gi);
}

int64_t HybridShaderFixed::sample_tau(size_t li) const {
  return std::min(psat, (int64_t(tau[li]) * len + (int64_t(1) << 15)) >> 16);
}

void HybridShaderFixed::light(const int64_t g[3], uint64_t mag, int64_t& f, int64_t& spec) const {
  light(g, mag, V, H, f, spec);
}

void HybridShaderFixed::light(const int64_t g[3], uint64_t mag, const int64_t V[3], const int64_t H[3], int64_t& f,
                              int64_t& spec) const {
  const int NB = cfg.normal_bits;
  const int64_t one_n = int64_t(1) << NB;
  int64_t diff = 0;
  spec = 0;
  if (mag == 0) {
    diff = one_n;
  } else {
    int64_t n[3];
    for (int a = 0; a < 3; ++a) n[a] = -(g[a] * one_n) / int64_t(mag);
    if (n[0] * V[0] + n[1] * V[1] + n[2] * V[2] < 0)
      for (auto& x : n) x = -x;
    auto dot = [&](const int64_t v[3]) {
      return std::min(one_n, std::max<int64_t>(0, (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) >> NB));
    };
    diff = (intensity * dot(L)) >> NB;
    spec = (intensity * int64_t(spec_pow[size_t((dot(H) * 1023 + (one_n >> 1)) >> NB)])) >> NB;
  }
  f = ka + ((kd * diff) >> NB);
}

void HybridShaderFixed::colour(int64_t sample, int64_t f, int64_t spec, int64_t c[3]) const {
  const int NB = cfg.normal_bits, AB = cfg.accum_bits;
  const size_t vi = size_t(sample >> (cfg.voxel_bits - cfg.lut_value_bits));
  const int64_t one_a = int64_t(1) << AB;
  const int64_t k = int64_t(ks[vi]) << (AB - cfg.ks_bits);
  for (int q = 0; q < 3; ++q) {
    const int64_t col = int64_t(rgb[vi * 3 + size_t(q)]) << (AB - cfg.color_bits);
    c[q] = std::min(one_a, ((col * f) >> NB) + ((k * spec) >> NB));
  }
}

HybridShaderFloat::HybridShaderFloat(const Volume& vol, const HybridParams& hp, const HybridGeometry& geo,
                                     const Camera& cam) {
  const RenderParams& p = hp.render;
  auto fill = [](std::vector<float>& t, int n, const PiecewiseLinear& f) {
    t.resize(size_t(n) + 2);
    for (int i = 0; i <= n; ++i) t[size_t(i)] = float(f(double(i) / n));
    t[size_t(n) + 1] = t[size_t(n)];
  };
  fill(opacity, kTable, p.tf.opacity);
  fill(r, kTable, p.tf.color[0]);
  fill(g, kTable, p.tf.color[1]);
  fill(b, kTable, p.tf.color[2]);
  fill(ks, kTable, p.tf.specular);
  fill(grad_opacity, kTable, p.tf.gradient_opacity);
  // lookup(s) mixes entries i = int(s*kTable) and i+1: both are 0 below entry j-1, j the first non-zero one.
  int j = 0;
  while (j <= kTable + 1 && opacity[size_t(j)] <= 0) ++j;
  zero_below = j >= 1 ? float(j - 1) / kTable : 0.0f;
  grad_opacity_unit = std::all_of(grad_opacity.begin(), grad_opacity.end(), [](float x) { return x == 1.0f; });
  uses_gradient = p.shading || !grad_opacity_unit;
  const double ref = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  alpha_exp = geo.sample_length / ref;
  gradient_max = p.tf.gradient_max;
  opaque_threshold = p.opaque_threshold;
  ka = p.ambient;
  kd = p.diffuse;
  spec_power = p.specular_power;
  // An integral exponent (the default 24) by squaring: a few multiplies in
  // place of a pow() per shaded sample, equal to it to ~1e-15 relative.
  spec_int = spec_power >= 0 && spec_power <= 1024 && spec_power == std::floor(spec_power) ? int(spec_power) : -1;
  intensity = p.lights.empty() ? 1.0 : p.lights[0].intensity;
  Vec3 Lw, Vw;
  hybrid_light_dirs(cam, p, Lw, Vw);
  const Vec3 Lt = geo.to_traversal(Lw), Vt = geo.to_traversal(Vw), Ht = normalize(Lt + Vt);
  for (int a = 0; a < 3; ++a) L[a] = Lt[a], V[a] = Vt[a], H[a] = Ht[a];
  S = geo.S;
  entries_.resize(opacity.size());
  for (size_t i = 0; i < entries_.size(); ++i) {
    entries_[i].lo = Entry::F4{opacity[i], float(step_alpha(opacity[i])), r[i], g[i]};
    entries_[i].hi = Entry::F4{b[i], ks[i], 1.0f, 0.0f};
  }
  // g(a) = 1 - (1 - a)^e has |g''| = e|e - 1|(1 - a)^(e - 2), largest at the
  // pair's larger a for e < 2 (unbounded at a = 1) and at its smaller a above.
  const double e = alpha_exp;
  if (e != 1.0)
    for (size_t i = 0; i + 1 < entries_.size(); ++i) {
      const double a0 = std::min(1.0, double(opacity[i])), a1 = std::min(1.0, double(opacity[i + 1]));
      const double lo = std::min(a0, a1), hi = std::max(a0, a1), da = hi - lo;
      if (da == 0) continue;  // g is constant along the pair: interpolation is exact
      const double worst = e < 2 ? hi : lo;
      const double g2 = worst >= 1.0 ? HUGE_VAL : e * std::fabs(e - 1) * std::pow(1.0 - worst, e - 2);
      entries_[i].hi[2] = da * da / 8 * g2 <= kAlphaTol ? 1.0f : 0.0f;  // tabled
    }
  for (int t = 0; t < 3; ++t) sp[t] = vol.spacing[size_t(geo.vol_axis[size_t(t)])] / ref;
}

void HybridShaderFloat::ray_setup(double du, double dw, Ray& r) const {
  const double D[3] = {du * sp[0], dw * sp[1], sp[2]};
  const double mag = std::sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
  r.alpha_exp = mag / S;
  double hs[3];
  for (int a = 0; a < 3; ++a) {
    r.V[a] = -D[a] / mag;
    hs[a] = L[a] + r.V[a];
  }
  const double hm = std::sqrt(hs[0] * hs[0] + hs[1] * hs[1] + hs[2] * hs[2]);
  for (int a = 0; a < 3; ++a) r.H[a] = hm > 0 ? hs[a] / hm : 0;
}

double HybridShaderFloat::ipow(double x, int n) {
  double r = 1;
  for (; n; n >>= 1, x *= x)
    if (n & 1) r *= x;
  return r;
}

double HybridShaderFloat::step_alpha(double a_raw, double e) {
  return e == 1.0 ? a_raw : 1.0 - std::pow(1.0 - std::min(a_raw, 1.0), e);
}

float HybridShaderFloat::lookup(const std::vector<float>& t, int n, float x) {
  x = std::min(std::max(x, 0.0f), 1.0f) * float(n);
  const int i = int(x);
  const float f = x - float(i);
  return t[size_t(i)] + (t[size_t(i) + 1] - t[size_t(i)]) * f;
}

double HybridShaderFloat::raw_alpha(float s, double gmag) const {
  const float a = lookup(opacity, kTable, s);
  if (a <= 0) return 0;
  return a * lookup(grad_opacity, kTable, float(gmag / gradient_max));
}

double HybridShaderFloat::step_alpha(double a_raw) const {
  return alpha_exp == 1.0 ? a_raw : 1.0 - std::pow(1.0 - std::min(a_raw, 1.0), alpha_exp);
}

void HybridShaderFloat::light(const double gr[3], double gmag, double& f, double& spec) const {
  light(gr, gmag, V, H, f, spec);
}

void HybridShaderFloat::light(const double gr[3], double gmag, const double V[3], const double H[3], double& f,
                              double& spec) const {
  double diff = 0;
  spec = 0;
  if (gmag > 0) {
    double n[3] = {-gr[0] / gmag, -gr[1] / gmag, -gr[2] / gmag};
    if (n[0] * V[0] + n[1] * V[1] + n[2] * V[2] < 0)
      for (auto& x : n) x = -x;
    diff = intensity * std::max(0.0, n[0] * L[0] + n[1] * L[1] + n[2] * L[2]);
    const double nh = std::max(0.0, n[0] * H[0] + n[1] * H[1] + n[2] * H[2]);
    spec = intensity * (spec_int >= 0 ? ipow(nh, spec_int) : std::pow(nh, spec_power));
  } else {
    diff = 1.0;
  }
  f = ka + kd * diff;
}

void HybridShaderFloat::colour(const Sample& c, double f, double spec, float out[3]) const {
  const double k = c.ks;
  for (int q = 0; q < 3; ++q) out[q] = float(std::min(1.0, c.rgb[q] * f + k * spec));
}

void HybridShaderFloat::colour(float s, double f, double spec, float c[3]) const {
  const double k = lookup(ks, kTable, s);
  const float base[3] = {lookup(r, kTable, s), lookup(g, kTable, s), lookup(b, kTable, s)};
  for (int q = 0; q < 3; ++q) c[q] = float(std::min(1.0, base[q] * f + k * spec));
}

}  // namespace vrw
