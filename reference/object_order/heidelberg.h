// VIRIM's ray-casting unit: the DSP program for the Heidelberg ray-tracing
// model, run on one scanline plane (fixed v: columns u, slices k) with nothing
// from any other plane. That independence is what lets VIRIM hand scanlines to
// separate DSPs; object_order.h's tests show it.
//
// Model, in the resampled (view) frame: u = right, v = down, w = forward, the
// viewer at -w. Light 0 shines along the rays (0 degrees); light 1 at
// light_angle (45) degrees to them inside the scanline plane, so its path runs
// across the plane's columns and never leaves it. Front to back over k, per
// column u:
//   light 0 reaching a sample = I0 * T (T: the ray's own transmittance, since
//   light 0 travels the same path the viewer looks along);
//   light 1 reaching a sample = I1 * T1[u], T1 a per-column buffer that each
//   sample attenuates by its opacity over the oblique path length dt/cos(angle)
//   and that moves tan(angle)*dt/lateral columns per slice (linear interpolation
//   between columns; light entering from beyond the image footprint is unattenuated);
//   Phong: c = rgb*(ka + kd*sum e_l*max(0,N.L_l)) + ks*sum e_l*max(0,N.H_l)^n,
//   clamped to 1, with N = -G/|G| facing the viewer and G = (Gx, Gy, Gz*lateral/dt):
//   Gx, Gy from the geometry unit's Sobel, Gz = (rho(k+1) - rho(k-1))/2 along the ray;
//   compositing: C += (1-A)*a*c, A += (1-A)*a, so the reflected light is attenuated
//   a second time on its way to the viewer; stop shading a ray at A >= ert (its
//   samples still absorb light 1 for the columns beside it).
// kPhong drops the absorption of both lights (e_l = I_l); kNone composites the TF
// colour (emission-absorption, as the image-order caster without shading).
//
// Bit-accurate DSP (widths from ObjectOrderFixedConfig: DB density, GB gradient,
// LV lut_value, NB normal, AB accum, LF light_frac):
//  7 LUT     vi = rho >> (DB - LV); av = alpha_view[vi], al = alpha_light[vi] (alpha_bits,
//            step-corrected for dt and dt/cos(angle), TF at bin centres), rgb[vi], ks[vi].
//  8 grad    gz = ((rho(k+1) - rho(k-1)) * ZS_k + 2^(14+e)) >> (15+e), e = DB-GB, ZS_k = lateral_k/dt
//            in 14 fractional bits (0 with ZGradient::kNone); |G| = isqrt(gx^2+gy^2+gz^2).
//  9 shade   N = -G*2^NB / |G| (truncating), negated when N.w > 0; per light l:
//            d_l = clamp((N.L_l) >> NB, 0, 2^NB), s_l = pow[(clamp((N.H_l) >> NB)*1023 + 2^(NB-1)) >> NB],
//            e_l = (I_l * T_l) >> AB (T_0 = 2^AB - A, T_1 = T1[u]; kPhong: e_l = I_l);
//            diff = sum (e_l*d_l) >> NB, spec = sum (e_l*s_l) >> NB (|G| = 0: diff = sum e_l, spec = 0);
//            F = KA + (KD*diff >> NB); c = min(2^AB, (rgb<<(AB-CB))*F >> NB + (ks<<(AB-KB))*spec >> NB).
// 10 COMET   a = av << (AB - alpha_bits); w = ((2^AB - A)*a + 2^(AB-1)) >> AB;
//            C += (w*c + 2^(AB-1)) >> AB; A += w; the ray is done when A >= ERT.
// 11 light1  T1[u] -= (T1[u] * (al << (AB-alpha_bits)) + 2^(AB-1)) >> AB; after the slice,
//            x = (u << LF) - S_k, i = x >> LF, f = x mod 2^LF:
//            T1[u] = (T1(i)*(2^LF - f) + T1(i+1)*f + 2^(LF-1)) >> LF, T1(j) = 2^AB outside [0,W).
//            S_k = round(±tan(angle)*dt/lateral(t_k + dt/2) * 2^LF) (+ for light from the left).
#pragma once
#include <cstdint>
#include <vector>

#include "reference/object_order/object_order_params.h"
#include "reference/object_order/resampler.h"

namespace vrw::oo {

struct PlaneStats {
  long long shaded = 0;  // samples shaded and composited
  long long rays = 0;    // rays with at least one composited sample
  long long early_terminated = 0;
};

class FloatDsp {
 public:
  FloatDsp(const ObjectOrderParams& p, const SliceGrid& g);
  // rho: the plane's densities (SliceGrid layout); gx, gy: Sobel at [k*W+u];
  // out: W pixels of premultiplied RGBA.
  void plane(const float* rho, const float* gx, const float* gy, float* out, PlaneStats& st) const;

 private:
  static constexpr int kTable = 4096;
  float lookup(const std::vector<float>& t, float x) const;
  const ObjectOrderParams& p_;
  const SliceGrid& g_;
  std::vector<float> av_, al_, r_, gr_, b_, ks_;  // kTable+2 entries over [0,1]
  std::vector<float> shift_, zscale_;             // per slice
  float L_[2][3], H_[2][3];
  float clear_below_ = -1;  // densities <= this are transparent for both paths of light
};

class FixedDsp {
 public:
  FixedDsp(const ObjectOrderParams& p, const SliceGrid& g);
  // rgba out: W pixels with accum_bits fraction.
  void plane(const uint16_t* rho, const int16_t* gx, const int16_t* gy, int64_t* out, PlaneStats& st) const;
  void to_float(const int64_t* in, float* out, int n) const;  // n pixels

  // Registers and LUTs, loaded by the host (exposed for the VIRIM model).
  ObjectOrderFixedConfig cfg;
  ShadingModel model;
  bool z_central;
  std::vector<uint16_t> alpha_view, alpha_light, rgb, ks;
  std::vector<uint32_t> spec_pow;  // 1024 entries, normal_bits fraction
  int64_t ka = 0, kd = 0, intensity[2] = {0, 0};
  int64_t L[2][3] = {}, H[2][3] = {};
  std::vector<int64_t> shift, zscale;  // per slice: S_k (light_frac_bits), ZS_k (14-bit fraction)
  int64_t ert = 0;

 private:
  const SliceGrid& g_;
};

}  // namespace vrw::oo
