#include "templates.h"

#include <cmath>

#include "error.h"

namespace vrw {

Vec3 HybridGeometry::to_traversal(Vec3 world) const {
  Vec3 out;
  for (int t = 0; t < 3; ++t) out[t] = flip[size_t(t)] ? -world[vol_axis[size_t(t)]] : world[vol_axis[size_t(t)]];
  return out;
}

std::array<int, 3> HybridGeometry::to_volume(int u, int w, int m) const {
  std::array<int, 3> idx{0, 0, 0};
  const int c[3] = {u, w, m};
  for (int t = 0; t < 3; ++t) idx[size_t(vol_axis[size_t(t)])] = flip[size_t(t)] ? n[size_t(t)] - 1 - c[t] : c[t];
  return idx;
}

Template bresenham_template(int64_t slope_fixed, int F, int slices) {
  Template tp;
  tp.steps.resize(size_t(slices));
  tp.frac.resize(size_t(slices));
  const int64_t one = int64_t(1) << F;
  int step = 0;
  int64_t err = 0;  // fraction of the continuous ray beyond the discrete one
  for (int t = 0; t < slices; ++t) {
    tp.steps[size_t(t)] = step;
    tp.frac[size_t(t)] = err;
    err += slope_fixed;
    if (err >= one) {  // slope <= 1: at most one carry per slice
      err -= one;
      ++step;
    }
  }
  return tp;
}

HybridGeometry make_hybrid_geometry(const Volume& vol, const Camera& cam, int B, int S, int F) {
  if (cam.perspective())
    throw param_error("hybrid caster: perspective projection is not implemented yet (parallel only)");
  if (B < 1 || (B & (B - 1)) != 0 || B > 64) throw param_error("ray oversampling must be a power of two in [1, 64]");
  if (S < 1 || S > 64) throw param_error("slice samples must be in [1, 64]");
  HybridGeometry g;
  g.B = B;
  g.S = S;
  g.F = F;
  const Vec3 f = cam.forward();
  const Vec3 d{f.x / vol.spacing[0], f.y / vol.spacing[1], f.z / vol.spacing[2]};
  int m = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(d[a]) > std::fabs(d[m])) m = a;
  const int u = m == 0 ? 1 : 0, w = m == 2 ? 1 : 2;
  g.vol_axis = {u, w, m};
  const int64_t vstride[3] = {1, int64_t(vol.dims[0]), int64_t(vol.dims[0]) * vol.dims[1]};
  for (int t = 0; t < 3; ++t) {
    const int ax = g.vol_axis[size_t(t)];
    g.n[size_t(t)] = vol.dims[size_t(ax)];
    g.flip[size_t(t)] = d[ax] < 0;
    g.stride[size_t(t)] = g.flip[size_t(t)] ? -vstride[ax] : vstride[ax];
    if (g.flip[size_t(t)]) g.origin += int64_t(g.n[size_t(t)] - 1) * vstride[ax];
  }
  const double dm = std::fabs(d[m]);
  g.du = std::fabs(d[u]) / dm;
  g.dw = std::fabs(d[w]) / dm;
  g.DU = std::llround(std::ldexp(g.du, F));
  g.DW = std::llround(std::ldexp(g.dw, F));
  g.slice_length = 1.0 / dm;  // world length per unit index step along m (|forward| = 1)
  g.sample_length = g.slice_length / S;
  g.K = (g.n[2] - 1) * S + 1;
  // Rays with any sample inside the data box: a/B + du*t in [0, n_u - 1] for some t.
  const int64_t span_u = (int64_t(g.n[2] - 1) * g.DU * B) >> F, span_w = (int64_t(g.n[2] - 1) * g.DW * B) >> F;
  g.a_min = -int(span_u);
  g.a_max = (g.n[0] - 1) * B;
  g.b_min = -int(span_w);
  g.b_max = (g.n[1] - 1) * B;
  // Warp: the camera ray through pixel (x, y) meets the base plane (m = 0) at
  // (u0, w0); its base-image coordinate is (u0*B - a_min, w0*B - b_min).
  auto base_of = [&](double x, double y, double out[2]) {
    const Vec3 o = cam.ray(0, 0).origin + cam.right() * (x * cam.pixel_size()) + cam.down() * (y * cam.pixel_size());
    Vec3 oi{o.x / vol.spacing[0], o.y / vol.spacing[1], o.z / vol.spacing[2]};
    double c[3];
    for (int t = 0; t < 3; ++t) {
      const int ax = g.vol_axis[size_t(t)];
      c[t] = g.flip[size_t(t)] ? (g.n[size_t(t)] - 1) - oi[ax] : oi[ax];
    }
    // Along the ray the traversal coordinates change by (du, dw, 1) per slice.
    const double lam = -c[2];
    out[0] = (c[0] + lam * g.du) * B - g.a_min;
    out[1] = (c[1] + lam * g.dw) * B - g.b_min;
  };
  double p00[2], p10[2], p01[2];
  base_of(0, 0, p00);
  base_of(1, 0, p10);
  base_of(0, 1, p01);
  for (int r = 0; r < 2; ++r) {
    g.warp[r][0] = p00[r];
    g.warp[r][1] = p10[r] - p00[r];
    g.warp[r][2] = p01[r] - p00[r];
  }
  return g;
}

}  // namespace vrw
