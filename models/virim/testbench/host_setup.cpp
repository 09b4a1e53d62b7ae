#include "models/virim/testbench/host_setup.h"

#include "reference/object_order/heidelberg.h"
#include "reference/object_order/resampler.h"
#include "rtl_models/common/params.h"

#include <algorithm>
#include <cmath>

namespace vrw::bench::virim {

namespace {

Window find_window(const oo::SliceGrid& g, const oo::ObjectOrderParams& p, bool transparent_outside) {
  Window w;
  w.width = g.width, w.planes = g.height, w.slices = g.slices;
  if (!transparent_outside) return w;
  const bool centres = p.cube == oo::DataCube::kCentres;
  const double drift = (g.slices + 3) * std::ldexp(0.5, -p.fixed.pos_frac_bits);
  int u_lo = g.width, u_hi = -1, v_lo = g.height, v_hi = -1, k_lo = g.slices, k_hi = -1;
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      Vec3 p0, dp;
      g.ray(u, v, p0, dp);
      int k0, k1;
      oo::ray_slice_range(g, p0, dp, (centres ? -0.5 : -1.5) - drift, (centres ? 0.5 : 1.5) + drift, k0, k1);
      k0 = std::max(k0, 0), k1 = std::min(k1, g.slices - 1);
      if (k0 > k1) continue;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
      k_lo = std::min(k_lo, k0), k_hi = std::max(k_hi, k1);
    }
  if (u_hi < 0) u_lo = u_hi = v_lo = v_hi = k_lo = k_hi = 0;  // nothing visible: one location
  w.u0 = u_lo, w.width = u_hi - u_lo + 1, w.v0 = v_lo, w.planes = v_hi - v_lo + 1, w.k0 = k_lo,
  w.slices = k_hi - k_lo + 1;
  w.boxed = true;
  return w;
}

}  // namespace

HostSetup make_host_setup(const Volume& vol, const oo::ObjectOrderParams& p, int modules, bool allow_box,
                          bool ray_clip) {
  p.validate();
  const oo::SliceGrid g(vol, p);
  const oo::FixedGeometryUnit gu(vol, p, g);  // host: ray registers, density LUT, weight tables
  const oo::FixedDsp dsp(p, g);               // host: the DSP program's tables
  HostSetup h;
  h.image_width = g.width, h.image_height = g.height, h.grid_slices = g.slices;
  h.lut_value_bits = p.fixed.lut_value_bits;
  // The outside of the data cube reads as dlut[0] (cells) or 0 (centres); is it invisible?
  const uint16_t fill = p.cube == oo::DataCube::kCentres ? 0 : gu.density_lut()[0];
  const size_t vi = size_t(fill >> (p.fixed.density_bits - p.fixed.lut_value_bits));
  const bool transparent = dsp.alpha_view[vi] == 0 && dsp.alpha_light[vi] == 0;
  h.window = find_window(g, p, allow_box && transparent);
  const Window& win = h.window;
  rtl::check_range<int>("virim", "modules", modules, 1, std::max(1, win.planes));
  h.width = win.width, h.slices = win.slices;
  h.dlut = gu.density_lut();
  for (int n = 0; n < 8; ++n) {
    const auto m = gu.weights().memory(n);
    h.weights.insert(h.weights.end(), m.begin(), m.end());
  }
  rtl::virim::VirimFrame f;
  f.width = win.width, f.slices = win.slices;
  for (int a = 0; a < 3; ++a) f.dims[a] = vol.dims[size_t(a)];
  f.pos_frac_bits = p.fixed.pos_frac_bits, f.weight_frac_bits = p.fixed.weight_frac_bits;
  f.voxel_bits = p.fixed.voxel_bits, f.weight_bits = p.fixed.weight_bits;
  f.centres = p.cube == oo::DataCube::kCentres;
  f.ray_clip = ray_clip && win.boxed;
  f.outside = fill;
  auto& d = f.dsp;
  const auto& c = dsp.cfg;
  d.density_bits = c.density_bits, d.grad_bits = c.grad_bits, d.lut_value_bits = c.lut_value_bits;
  d.alpha_bits = c.alpha_bits, d.color_bits = c.color_bits, d.ks_bits = c.ks_bits, d.normal_bits = c.normal_bits;
  d.accum_bits = c.accum_bits, d.light_frac_bits = c.light_frac_bits;
  d.shading = dsp.model == oo::ShadingModel::kHeidelberg ? rtl::virim::DspShading::kHeidelberg
              : dsp.model == oo::ShadingModel::kPhong    ? rtl::virim::DspShading::kPhong
                                                         : rtl::virim::DspShading::kNone;
  d.alpha_view = dsp.alpha_view, d.alpha_light = dsp.alpha_light, d.rgb = dsp.rgb, d.ks = dsp.ks;
  d.spec_pow = dsp.spec_pow;
  d.ka = dsp.ka, d.kd = dsp.kd, d.ert = dsp.ert;
  for (int l = 0; l < 2; ++l) {
    d.intensity[l] = dsp.intensity[l];
    for (int a = 0; a < 3; ++a) d.L[l][a] = dsp.L[l][a], d.H[l][a] = dsp.H[l][a];
  }
  d.shift.assign(dsp.shift.begin() + win.k0, dsp.shift.begin() + win.k0 + win.slices);
  d.zscale.assign(dsp.zscale.begin() + win.k0, dsp.zscale.begin() + win.k0 + win.slices);
  const auto layout = rtl::virim::make_register_layout(h.lut_value_bits, h.slices);
  for (int m = 0; m < modules; ++m) {
    ModuleSetup ms;
    ms.v0 = win.v0 + int((long long)win.planes * m / modules);
    ms.v1 = win.v0 + int((long long)win.planes * (m + 1) / modules);
    ms.frame = f;
    ms.frame.planes = ms.v1 - ms.v0;
    ms.words = layout.encode(ms.frame);
    // Per-ray entry and exit (window slices from -1): words S, generated locations G.
    const int RW = win.width + 2, RR = ms.frame.planes + 2;
    std::vector<int> s_lo(size_t(RW) * size_t(RR), 0), s_hi(size_t(RW) * size_t(RR), -1);
    if (f.ray_clip) {
      const bool centres = p.cube == oo::DataCube::kCentres;
      const double drift = (g.slices + 3) * std::ldexp(0.5, -p.fixed.pos_frac_bits);
      for (int r = 1; r + 1 < RR; ++r)
        for (int c = 1; c + 1 < RW; ++c) {
          Vec3 p0, dp;
          g.ray(win.u0 + c - 1, ms.v0 + r - 1, p0, dp);
          int k0, k1;
          oo::ray_slice_range(g, p0, dp, (centres ? -0.5 : -1.5) - drift, (centres ? 0.5 : 1.5) + drift, k0, k1);
          k0 = std::max(k0, 0), k1 = std::min(k1, g.slices - 1);
          if (k0 > k1) continue;
          s_lo[size_t(r * RW + c)] = std::max(-1, k0 - win.k0 - 1);
          s_hi[size_t(r * RW + c)] = std::min(win.slices, k1 - win.k0 + 1);
        }
    }
    for (int v = ms.v0 - 1; v <= ms.v1; ++v)
      for (int u = win.u0 - 1; u <= win.u0 + win.width; ++u) {
        // The ray's start point is its location at the window's first (border) slice k0-1:
        // P0 + k0*DP, the golden's P_k = P0 + (k+1)*DP.
        const oo::RayAddress r = gu.address(u, v);
        rtl::virim::RayRegisters rr;
        for (int a = 0; a < 3; ++a) rr.p0[a] = r.p0[a] + int64_t(win.k0) * r.dp[a], rr.dp[a] = r.dp[a];
        if (f.ray_clip) {
          const int rr_r = v - ms.v0 + 1, rr_c = u - win.u0 + 1;
          rr.word_lo = s_lo[size_t(rr_r * RW + rr_c)], rr.word_hi = s_hi[size_t(rr_r * RW + rr_c)];
          int lo = win.slices + 1, hi = -2;
          for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b) {
              const int y = rr_r + a, x = rr_c + b;
              if (y < 0 || y >= RR || x < 0 || x >= RW) continue;
              const size_t i = size_t(y * RW + x);
              if (s_lo[i] > s_hi[i]) continue;
              lo = std::min(lo, s_lo[i]), hi = std::max(hi, s_hi[i]);
            }
          rr.gen_lo = lo, rr.gen_hi = hi;
        }
        ms.rays.push_back(rr);
      }
    h.modules.push_back(std::move(ms));
  }
  return h;
}

}  // namespace vrw::bench::virim
