#include "reference/object_order/heidelberg.h"

#include <algorithm>
#include <cmath>

#include "reference/image_order_fixed.h"  // isqrt64

namespace vrw::oo {

namespace {

// Opacity per reference length corrected for a path of r reference lengths.
double corrected(double a_raw, double r) { return 1.0 - std::pow(1.0 - std::min(1.0, std::max(0.0, a_raw)), r); }

// Oblique light direction terms shared by both paths.
struct LightGeometry {
  double L[2][3], H[2][3];
  double path_ratio;  // light-1 path length per slice / dt
  double tan_angle;
  LightGeometry(const ObjectOrderParams& p) {
    const double th = p.light_angle * M_PI / 180, side = p.light_from_left ? 1.0 : -1.0;
    const double l[2][3] = {{0, 0, -1}, {-side * std::sin(th), 0, -std::cos(th)}};
    for (int i = 0; i < 2; ++i) {
      double h[3] = {l[i][0], l[i][1], l[i][2] - 1.0};  // L + V, V = (0,0,-1)
      const double n = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      for (int a = 0; a < 3; ++a) {
        L[i][a] = l[i][a];
        H[i][a] = h[a] / n;
      }
    }
    path_ratio = 1.0 / std::cos(th);
    tan_angle = side * std::tan(th);
  }
};

// Columns the oblique light moves from slice k to k+1.
double light_shift(const SliceGrid& g, double tan_angle, int k) {
  const double t_mid = g.t(k) + 0.5 * g.dt;
  const double lat = g.camera.perspective() ? g.camera.pixel_size() * t_mid / g.t_centre : g.camera.pixel_size();
  return tan_angle * g.dt / lat;
}

}  // namespace

// ---------------------------------------------------------------- float path

FloatDsp::FloatDsp(const ObjectOrderParams& p, const SliceGrid& g) : p_(p), g_(g) {
  const LightGeometry lg(p);
  const double rv = g.dt / g.ref_length, rl = rv * lg.path_ratio;
  auto fill = [](std::vector<float>& t, auto f) {
    t.resize(size_t(kTable) + 2);
    for (int i = 0; i <= kTable; ++i) t[size_t(i)] = float(f(double(i) / kTable));
    t[size_t(kTable) + 1] = t[size_t(kTable)];
  };
  fill(av_, [&](double x) { return corrected(p.tf.opacity(x), rv); });
  fill(al_, [&](double x) { return p.shading == ShadingModel::kHeidelberg ? corrected(p.tf.opacity(x), rl) : 0.0; });
  fill(r_, [&](double x) { return p.tf.color[0](x); });
  fill(gr_, [&](double x) { return p.tf.color[1](x); });
  fill(b_, [&](double x) { return p.tf.color[2](x); });
  fill(ks_, [&](double x) { return p.tf.specular(x); });
  shift_.resize(size_t(g.slices));
  zscale_.resize(size_t(g.slices));
  for (int k = 0; k < g.slices; ++k) {
    shift_[size_t(k)] = float(light_shift(g, lg.tan_angle, k));
    zscale_[size_t(k)] = p.z_gradient == ZGradient::kCentral ? float(g.lateral(k) / g.dt) : 0.0f;
  }
  for (int i = 0; i < 2; ++i)
    for (int a = 0; a < 3; ++a) L_[i][a] = float(lg.L[i][a]), H_[i][a] = float(lg.H[i][a]);
  // Largest density below which the interpolated tables give zero opacity: entry i and i+1 both 0.
  clear_below_ = -1.0f;
  for (int i = 0;
       i < kTable && av_[size_t(i)] <= 0 && al_[size_t(i)] <= 0 && av_[size_t(i) + 1] <= 0 && al_[size_t(i) + 1] <= 0;
       ++i)
    clear_below_ = float(i + 1) / kTable;
  clear_below_ = std::nextafter(clear_below_, -1.0f);
}

float FloatDsp::lookup(const std::vector<float>& t, float x) const {
  x = std::min(std::max(x, 0.0f), 1.0f) * float(kTable);
  const int i = int(x);
  const float f = x - float(i);
  return t[size_t(i)] + (t[size_t(i) + 1] - t[size_t(i)]) * f;
}

void FloatDsp::plane(const float* rho, const float* gx, const float* gy, float* out, PlaneStats& st) const {
  const int W = g_.width, K = g_.slices;
  const bool heid = p_.shading == ShadingModel::kHeidelberg, lit = p_.shading != ShadingModel::kNone;
  const float ert = float(p_.ert_threshold), ka = float(p_.ambient), kd = float(p_.diffuse);
  const float I[2] = {float(p_.light_intensity[0]), float(p_.light_intensity[1])};
  std::vector<float> A(size_t(W), 0.0f), C(size_t(W) * 3, 0.0f), T1(size_t(W), 1.0f), next(static_cast<size_t>(W));
  std::vector<uint8_t> done(size_t(W), 0), hit(size_t(W), 0);
  bool shadowed = false;  // T1 differs from 1 somewhere
  for (int k = 0; k < K; ++k) {
    const float* rk = rho + g_.at(0, k);
    for (int u = 0; u < W; ++u) {
      const float d = rk[u];
      if (d <= clear_below_) continue;  // both opacities are 0 up to here
      const float av = lookup(av_, d), al = heid ? lookup(al_, d) : 0.0f;
      if (av <= 0 && al <= 0) continue;
      if (av > 0 && !done[size_t(u)]) {
        const float base[3] = {lookup(r_, d), lookup(gr_, d), lookup(b_, d)};
        float c[3] = {base[0], base[1], base[2]};
        if (lit) {
          const size_t gi = size_t(k) * W + u;
          const float g[3] = {gx[gi], gy[gi],
                              0.5f * (rho[g_.at(u, k + 1)] - rho[g_.at(u, k - 1)]) * zscale_[size_t(k)]};
          const float mag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
          const float e[2] = {heid ? I[0] * (1.0f - A[size_t(u)]) : I[0], heid ? I[1] * T1[size_t(u)] : I[1]};
          float diff = 0, spec = 0;
          if (mag > 0) {
            float n[3] = {-g[0] / mag, -g[1] / mag, -g[2] / mag};
            if (n[2] > 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];  // two-sided: face the viewer
            for (int l = 0; l < 2; ++l) {
              const float nl = n[0] * L_[l][0] + n[1] * L_[l][1] + n[2] * L_[l][2];
              const float nh = n[0] * H_[l][0] + n[1] * H_[l][1] + n[2] * H_[l][2];
              diff += e[l] * std::max(0.0f, nl);
              spec += e[l] * std::pow(std::max(0.0f, nh), float(p_.specular_power));
            }
          } else {
            diff = e[0] + e[1];  // no gradient: fully lit, no highlight
          }
          const float f = ka + kd * diff, ks = lookup(ks_, d);
          for (int q = 0; q < 3; ++q) c[q] = std::min(1.0f, base[q] * f + ks * spec);
        }
        float& a = A[size_t(u)];
        const float w = (1.0f - a) * av;
        for (int q = 0; q < 3; ++q) C[size_t(u) * 3 + q] += w * c[q];
        a += w;
        ++st.shaded;
        hit[size_t(u)] = 1;
        if (a >= ert) {
          done[size_t(u)] = 1;
          ++st.early_terminated;
        }
      }
      if (al > 0) {
        T1[size_t(u)] *= 1.0f - al;
        shadowed = true;
      }
    }
    if (heid && shadowed && k + 1 < K) {
      const float s = shift_[size_t(k)];
      for (int u = 0; u < W; ++u) {
        const float x = float(u) - s, fi = std::floor(x), f = x - fi;
        const int i = int(fi);
        const float a = (i >= 0 && i < W) ? T1[size_t(i)] : 1.0f,
                    b = (i + 1 >= 0 && i + 1 < W) ? T1[size_t(i + 1)] : 1.0f;
        next[size_t(u)] = a + (b - a) * f;
      }
      T1.swap(next);
    }
  }
  for (int u = 0; u < W; ++u) {
    for (int q = 0; q < 3; ++q) out[u * 4 + q] = C[size_t(u) * 3 + q];
    out[u * 4 + 3] = A[size_t(u)];
    st.rays += hit[size_t(u)];
  }
}

// ---------------------------------------------------------------- bit-accurate path

namespace {
int64_t round_fixed(double v, int bits) { return std::llround(v * double(int64_t(1) << bits)); }
}  // namespace

FixedDsp::FixedDsp(const ObjectOrderParams& p, const SliceGrid& g)
    : cfg(p.fixed), model(p.shading), z_central(p.z_gradient == ZGradient::kCentral), g_(g) {
  cfg.validate();
  const LightGeometry lg(p);
  const int nv = 1 << cfg.lut_value_bits, NB = cfg.normal_bits;
  const double rv = g.dt / g.ref_length, rl = rv * lg.path_ratio;
  alpha_view.resize(size_t(nv));
  alpha_light.resize(size_t(nv));
  rgb.resize(size_t(nv) * 3);
  ks.resize(size_t(nv));
  const int64_t amax = int64_t(1) << cfg.alpha_bits;
  for (int vi = 0; vi < nv; ++vi) {
    const double x = (vi + 0.5) / nv, op = p.tf.opacity(x);
    alpha_view[size_t(vi)] = uint16_t(std::min(amax, round_fixed(corrected(op, rv), cfg.alpha_bits)));
    alpha_light[size_t(vi)] = model == ShadingModel::kHeidelberg
                                  ? uint16_t(std::min(amax, round_fixed(corrected(op, rl), cfg.alpha_bits)))
                                  : 0;
    for (int c = 0; c < 3; ++c)
      rgb[size_t(vi) * 3 + c] = uint16_t(round_fixed(p.tf.color[size_t(c)](x), cfg.color_bits));
    ks[size_t(vi)] = uint16_t(round_fixed(p.tf.specular(x), cfg.ks_bits));
  }
  spec_pow.resize(1024);
  for (int i = 0; i < 1024; ++i)
    spec_pow[size_t(i)] = uint32_t(round_fixed(std::pow(i / 1023.0, p.specular_power), NB));
  ka = round_fixed(p.ambient, NB);
  kd = round_fixed(p.diffuse, NB);
  for (int l = 0; l < 2; ++l) {
    intensity[l] = round_fixed(p.light_intensity[l], NB);
    for (int a = 0; a < 3; ++a) {
      L[l][a] = round_fixed(lg.L[l][a], NB);
      H[l][a] = round_fixed(lg.H[l][a], NB);
    }
  }
  shift.resize(size_t(g.slices));
  zscale.resize(size_t(g.slices));
  for (int k = 0; k < g.slices; ++k) {
    shift[size_t(k)] = round_fixed(light_shift(g, lg.tan_angle, k), cfg.light_frac_bits);
    zscale[size_t(k)] = z_central ? round_fixed(g.lateral(k) / g.dt, 14) : 0;
  }
  ert = round_fixed(p.ert_threshold, cfg.accum_bits);
}

void FixedDsp::plane(const uint16_t* rho, const int16_t* gx, const int16_t* gy, int64_t* out, PlaneStats& st) const {
  const int W = g_.width, K = g_.slices;
  const int NB = cfg.normal_bits, AB = cfg.accum_bits, LF = cfg.light_frac_bits;
  const int e = cfg.density_bits - cfg.grad_bits, vshift = cfg.density_bits - cfg.lut_value_bits;
  const int ashift = AB - cfg.alpha_bits;
  const int64_t one_n = int64_t(1) << NB, one_a = int64_t(1) << AB, half_a = one_a >> 1;
  const int64_t one_l = int64_t(1) << LF, lmask = one_l - 1;
  const bool heid = model == ShadingModel::kHeidelberg, lit = model != ShadingModel::kNone;
  std::vector<int64_t> A(size_t(W), 0), C(size_t(W) * 3, 0), T1(size_t(W), one_a), next(static_cast<size_t>(W));
  std::vector<uint8_t> done(size_t(W), 0), hit(size_t(W), 0);
  bool shadowed = false;
  auto clamp_dot = [&](const int64_t a[3], const int64_t b[3]) {
    return std::min(one_n, std::max<int64_t>(0, (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) >> NB));
  };
  for (int k = 0; k < K; ++k) {
    const uint16_t* rk = rho + g_.at(0, k);
    for (int u = 0; u < W; ++u) {
      // 7: classification.
      const int vi = int(rk[u] >> vshift);
      const int64_t av = alpha_view[size_t(vi)], al = alpha_light[size_t(vi)];
      if (av == 0 && al == 0) continue;
      if (av != 0 && !done[size_t(u)]) {
        const uint16_t* base = &rgb[size_t(vi) * 3];
        int64_t c[3];
        for (int q = 0; q < 3; ++q) c[q] = int64_t(base[q]) << (AB - cfg.color_bits);
        if (lit) {
          // 8: gradient.
          const size_t gi = size_t(k) * W + u;
          const int64_t dz = int64_t(rho[g_.at(u, k + 1)]) - int64_t(rho[g_.at(u, k - 1)]);
          const int64_t g[3] = {gx[gi], gy[gi], (dz * zscale[size_t(k)] + (int64_t(1) << (14 + e))) >> (15 + e)};
          const uint64_t mag = isqrt64(uint64_t(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
          // 9: shading.
          const int64_t el[2] = {heid ? (intensity[0] * (one_a - A[size_t(u)])) >> AB : intensity[0],
                                 heid ? (intensity[1] * T1[size_t(u)]) >> AB : intensity[1]};
          int64_t diff = 0, spec = 0;
          if (mag == 0) {
            diff = el[0] + el[1];
          } else {
            int64_t n[3];
            for (int a = 0; a < 3; ++a) n[a] = -(g[a] * one_n) / int64_t(mag);
            if (n[2] > 0)
              for (auto& x : n) x = -x;
            for (int l = 0; l < 2; ++l) {
              diff += (el[l] * clamp_dot(n, L[l])) >> NB;
              const int64_t sp = spec_pow[size_t((clamp_dot(n, H[l]) * 1023 + (one_n >> 1)) >> NB)];
              spec += (el[l] * sp) >> NB;
            }
          }
          const int64_t f = ka + ((kd * diff) >> NB);
          const int64_t kss = int64_t(ks[size_t(vi)]) << (AB - cfg.ks_bits);
          for (int q = 0; q < 3; ++q) c[q] = std::min(one_a, ((c[q] * f) >> NB) + ((kss * spec) >> NB));
        }
        // 10: COMET-style front-to-back compositing.
        int64_t& acc = A[size_t(u)];
        const int64_t w = ((one_a - acc) * (av << ashift) + half_a) >> AB;
        for (int q = 0; q < 3; ++q) C[size_t(u) * 3 + q] += (w * c[q] + half_a) >> AB;
        acc += w;
        ++st.shaded;
        hit[size_t(u)] = 1;
        if (acc >= ert) {
          done[size_t(u)] = 1;
          ++st.early_terminated;
        }
      }
      // 11: light 1 absorbed on its way in.
      if (al != 0) {
        T1[size_t(u)] -= (T1[size_t(u)] * (al << ashift) + half_a) >> AB;
        shadowed = true;
      }
    }
    if (heid && shadowed && k + 1 < K) {
      const int64_t s = shift[size_t(k)];
      for (int u = 0; u < W; ++u) {
        const int64_t x = (int64_t(u) << LF) - s, i = x >> LF, f = x & lmask;
        const int64_t a = (i >= 0 && i < W) ? T1[size_t(i)] : one_a,
                      b = (i + 1 >= 0 && i + 1 < W) ? T1[size_t(i + 1)] : one_a;
        next[size_t(u)] = (a * (one_l - f) + b * f + (one_l >> 1)) >> LF;
      }
      T1.swap(next);
    }
  }
  for (int u = 0; u < W; ++u) {
    for (int q = 0; q < 3; ++q) out[u * 4 + q] = C[size_t(u) * 3 + q];
    out[u * 4 + 3] = A[size_t(u)];
    st.rays += hit[size_t(u)];
  }
}

void FixedDsp::to_float(const int64_t* in, float* out, int n) const {
  const double s = 1.0 / double(int64_t(1) << cfg.accum_bits);
  for (int i = 0; i < n * 4; ++i) out[i] = float(double(in[i]) * s);
}

}  // namespace vrw::oo
