#include "models/cube3/testbench/host_setup.h"

#include <algorithm>
#include <cmath>

#include "reference/error.h"
#include "reference/hybrid/abc.h"
#include "reference/hybrid/shader.h"  // the golden hybrid's host-side LUTs (HybridShaderFixed)

namespace vrw::bench::cube3 {

using namespace vrw::rtl::cube3;

Cube3Widths widths_from(const HybridFixedConfig& c) {
  Cube3Widths w;
  w.voxel_bits = c.voxel_bits, w.pos_frac_bits = c.pos_frac_bits, w.weight_bits = c.weight_bits;
  w.grad_bits = c.grad_bits, w.lut_value_bits = c.lut_value_bits, w.lut_grad_bits = c.lut_grad_bits;
  w.depth_frac_bits = c.depth_frac_bits, w.tau_bits = c.tau_bits, w.color_bits = c.color_bits;
  w.ks_bits = c.ks_bits, w.normal_bits = c.normal_bits, w.accum_bits = c.accum_bits;
  return w;
}

int cfb_size_for(const Volume& vol) {
  int n = 4;
  while (n < vol.dims[0] || n < vol.dims[1] || n < vol.dims[2]) n *= 2;
  return n;
}

void check_cube3_params(const Volume& vol, const HybridParams& p, int n) {
  p.validate();
  if (p.slice_samples != 1)
    throw param_error("Cube-3 model: one sample per slice (slice samples = 1); the TRILINs are one per slice");
  if (p.ray_oversample != 1) throw param_error("Cube-3 model: one ray per base-plane pixel (ray oversampling = 1)");
  // Gouraud is accepted: at one sample per slice it is the Phong datapath (rtl_models/shader.h).
  for (int a = 0; a < 3; ++a)
    if (vol.dims[size_t(a)] > n)
      throw param_error("Cube-3 model: volume " + std::to_string(vol.dims[0]) + "x" + std::to_string(vol.dims[1]) +
                        "x" + std::to_string(vol.dims[2]) + " is larger than the CFB (n = " + std::to_string(n) +
                        "); use a larger n or crop/resample the volume");
}

Cube3Setup make_cube3_setup(const Volume& vol, const HybridParams& p, int n, FetchRegion fetch) {
  check_cube3_params(vol, p, n);
  Cube3Setup s;
  s.n = n;
  s.widths = widths_from(p.fixed);
  const HybridFixedConfig& fc = p.fixed;
  const Camera cam(vol, p.render.view);
  const HybridGeometry g = make_hybrid_geometry(vol, cam, 1, 1, fc.pos_frac_bits);
  s.geometry = g;
  const HybridShaderFixed sh(vol, p, g, cam);
  const AbcFixedConsts ac = abc_fixed_consts(g, vol, fc.voxel_bits, fc.grad_bits);
  const int F = fc.pos_frac_bits, W = fc.weight_bits;
  const int64_t mask = (int64_t(1) << F) - 1;
  Cube3Frame& f = s.frame;
  const int R = g.width() + 2;
  f.seq.vol_axis = g.vol_axis;
  f.seq.flip = g.flip;
  f.seq.tu.resize(size_t(n)), f.seq.tw.resize(size_t(n));
  f.trilin.fu.resize(size_t(n)), f.trilin.fw.resize(size_t(n));
  // The templates, by the 3D Bresenham DDA on the host (err += D; carry -> step). Perspective
  // frames have a slope per ray instead (the units compute it from DU0, DW0, KAP): zero templates.
  const int64_t DUt = g.perspective ? 0 : g.DU, DWt = g.perspective ? 0 : g.DW;
  int64_t eu = 0, ew = 0;
  int su = 0, sw = 0;
  for (int t = 0; t < n; ++t) {
    f.seq.tu[size_t(t)] = su, f.seq.tw[size_t(t)] = sw;
    f.trilin.fu[size_t(t)] = int(eu >> (F - W)), f.trilin.fw[size_t(t)] = int(ew >> (F - W));
    eu += DUt, ew += DWt;
    if (eu > mask) eu -= mask + 1, ++su;
    if (ew > mask) ew -= mask + 1, ++sw;
  }
  // Perspective registers (templates.h, abc.h, shader.h, hybrid.h): slopes of ray 0, the spread,
  // the reciprocal-spread table RS[k] for every lane, spacings, the weighted-sum scale per
  // reference length.
  f.seq.perspective = g.perspective;
  f.seq.F = F, f.seq.DW0 = g.DW0, f.seq.KAP = g.KAP;
  f.abc.DU0 = g.DU0, f.abc.DW0 = g.DW0, f.abc.KAP = g.KAP;
  f.abc.rs.assign(size_t(n), 0);
  if (g.perspective)
    for (int k = 0; k < n; ++k) {
      const int64_t spr = (int64_t(1) << F) + ((int64_t(k) * g.KAP) >> HybridGeometry::kSpreadExtraBits);
      f.abc.rs[size_t(k)] = ((int64_t(1) << (F + 14)) + spr / 2) / spr;
    }
  for (int a = 0; a < 3; ++a) f.shader.sp[size_t(a)] = sh.sp[a];
  f.seq.first_prp = g.b_min - 1;
  f.seq.last_prp = g.b_max + 2;
  f.seq.col0 = g.a_min - 1;
  f.seq.dims = g.n;
  f.seq.fetch = fetch;
  f.rb.first_prp = f.seq.first_prp, f.rb.last_prp = f.seq.last_prp;
  f.rb.width = R + 1;
  f.rb.tw = f.seq.tw;
  f.rb.volume_rows = g.n[1], f.rb.volume_cols = g.n[0], f.rb.slices = g.n[2];
  f.abc.rays = R;
  f.abc.first_plane = f.seq.first_prp;
  f.abc.DU = g.DU, f.abc.DW = g.DW;
  f.abc.samples = p.abc_samples;
  for (int a = 0; a < 3; ++a) f.abc.ax[size_t(a)] = ac.ax[a];
  ShaderFrame& sf = f.shader;
  sf.tau = sh.tau, sf.opaque = sh.opaque, sf.rgb = sh.rgb, sf.ks = sh.ks, sf.spec_pow = sh.spec_pow;
  sf.grad_index_scale = sh.grad_index_scale, sf.ka = sh.ka, sf.kd = sh.kd, sf.intensity = sh.intensity;
  sf.len = sh.len;
  for (int a = 0; a < 3; ++a) sf.L[size_t(a)] = sh.L[a], sf.V[size_t(a)] = sh.V[a], sf.H[size_t(a)] = sh.H[a];
  sf.col0 = f.seq.col0, sf.DU = g.DU, sf.DW = g.DW, sf.nu = g.n[0], sf.nw = g.n[1], sf.nm = g.n[2];
  sf.shading = p.render.shading;
  switch (p.render.projection) {
    case Projection::kComposite:
      f.rpc.scheme = RpcScheme::kComposite;
      break;
    case Projection::kMip:
      f.rpc.scheme = RpcScheme::kMip;
      break;
    case Projection::kFirstOpaque:
      f.rpc.scheme = RpcScheme::kFirstOpaque;
      break;
    case Projection::kLastOpaque:
      f.rpc.scheme = RpcScheme::kLastOpaque;
      break;
    case Projection::kWeightedSum:
      f.rpc.scheme = RpcScheme::kWeightedSum;
      break;
  }
  const int V = fc.voxel_bits, AB = fc.accum_bits;
  f.rpc.ert = std::llround(p.render.ert_threshold * double(int64_t(1) << AB));
  f.rpc.xray_scale = uint64_t(std::llround(std::ldexp(
      p.render.xray_gain * g.sample_length / cam.diagonal() * double(int64_t(1) << AB) / double((1 << V) - 1), 32)));
  const double ref = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  f.rpc.xray_scale_ref = uint64_t(std::llround(
      std::ldexp(p.render.xray_gain * ref / cam.diagonal() * double(int64_t(1) << AB) / double((1 << V) - 1), 32)));
  f.base_width = g.width(), f.base_height = g.height(), f.b_min = g.b_min;
  if (R + 1 > 2 * n + 3) throw param_error("Cube-3 model: base plane wider than the ray buffers");
  return s;
}

std::vector<int64_t> host_warp(const std::vector<int64_t>& base, int bw, int bh, const double warp[2][3], int width,
                               int height, int FW, int WW) {
  std::vector<int64_t> out(size_t(width) * size_t(height) * 4, 0);
  int64_t P[2][3];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) P[r][c] = std::llround(std::ldexp(warp[r][c], FW));
  const int64_t mask = (int64_t(1) << FW) - 1, half = int64_t(1) << (WW - 1);
  auto lerp = [&](int64_t a, int64_t b, int64_t w) { return a + (((b - a) * w + half) >> WW); };
  auto at = [&](int64_t a, int64_t b, int q) -> int64_t {
    return a < 0 || b < 0 || a >= bw || b >= bh ? 0 : base[(size_t(b) * size_t(bw) + size_t(a)) * 4 + size_t(q)];
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int64_t pa = P[0][0] + x * P[0][1] + y * P[0][2], pb = P[1][0] + x * P[1][1] + y * P[1][2];
      const int64_t a = pa >> FW, b = pb >> FW;
      if (a < -2 || b < -2 || a > bw + 1 || b > bh + 1) continue;
      const int64_t fa = (pa & mask) >> (FW - WW), fb = (pb & mask) >> (FW - WW);
      int64_t* o = &out[(size_t(y) * size_t(width) + size_t(x)) * 4];
      for (int q = 0; q < 4; ++q)
        o[q] = lerp(lerp(at(a, b, q), at(a + 1, b, q), fa), lerp(at(a, b + 1, q), at(a + 1, b + 1, q), fa), fb);
    }
  return out;
}

std::vector<int64_t> host_warp_projective(const std::vector<int64_t>& base, int bw, int bh, const double h[3][3],
                                          int width, int height, int FW, int WW) {
  // reference/hybrid/warp.h: HF = 2*FW coefficient bits, 128-bit integers, floor division.
  std::vector<int64_t> out(size_t(width) * size_t(height) * 4, 0);
  const int HF = 2 * FW;
  __int128 H[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H[r][c] = (__int128)std::llround(std::ldexp(h[r][c], HF));
  auto floor_div = [](__int128 a, __int128 d) {  // d > 0
    __int128 q = a / d;
    if (a % d != 0 && a < 0) --q;
    return q;
  };
  const int64_t mask = (int64_t(1) << FW) - 1, half = int64_t(1) << (WW - 1);
  auto lerp = [&](int64_t a, int64_t b, int64_t w) { return a + (((b - a) * w + half) >> WW); };
  auto at = [&](int64_t a, int64_t b, int q) -> int64_t {
    return a < 0 || b < 0 || a >= bw || b >= bh ? 0 : base[(size_t(b) * size_t(bw) + size_t(a)) * 4 + size_t(q)];
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      __int128 N[3];
      for (int r = 0; r < 3; ++r) N[r] = H[r][0] + x * H[r][1] + y * H[r][2];
      if (N[2] <= 0) continue;
      const __int128 one = (__int128)1 << FW, lim = (__int128)1 << 62;
      const __int128 qa = floor_div(N[0] * one, N[2]), qb = floor_div(N[1] * one, N[2]);
      if (qa < -lim || qa > lim || qb < -lim || qb > lim) continue;
      const int64_t pa = int64_t(qa), pb = int64_t(qb);
      const int64_t a = pa >> FW, b = pb >> FW;
      if (a < -2 || b < -2 || a > bw + 1 || b > bh + 1) continue;
      const int64_t fa = (pa & mask) >> (FW - WW), fb = (pb & mask) >> (FW - WW);
      int64_t* o = &out[(size_t(y) * size_t(width) + size_t(x)) * 4];
      for (int q = 0; q < 4; ++q)
        o[q] = lerp(lerp(at(a, b, q), at(a + 1, b, q), fa), lerp(at(a, b + 1, q), at(a + 1, b + 1, q), fa), fb);
    }
  return out;
}

Image pixels_to_image(const std::vector<int64_t>& px, int w, int h, Projection proj, const HybridFixedConfig& cfg) {
  Image img(w, h);
  const double one_a = double(int64_t(1) << cfg.accum_bits);
  const double s = proj == Projection::kMip ? 1.0 / double((1 << cfg.voxel_bits) - 1) : 1.0 / one_a;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    for (int q = 0; q < 3; ++q) img.rgba[i + size_t(q)] = float(double(px[i + size_t(q)]) * s);
    img.rgba[i + 3] = float(double(px[i + 3]) / one_a);
  }
  return img;
}

}  // namespace vrw::bench::cube3
