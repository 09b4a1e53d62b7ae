#include "reference/hybrid/templates.h"

#include <algorithm>
#include <cmath>

#include "reference/error.h"

namespace vrw {

Vec3 HybridGeometry::to_traversal(Vec3 world) const {
  Vec3 out;
  for (int t = 0; t < 3; ++t) out[t] = flip[size_t(t)] ? -world[vol_axis[size_t(t)]] : world[vol_axis[size_t(t)]];
  return out;
}

void hybrid_data_box(const HybridGeometry& g, int a, int b, double du, double dw, int& k0_out, int& k1_out) {
  const int S = g.S, K = g.K;
  const double umax = g.n[0] - 1, wmax = g.n[1] - 1;
  const double ua = double(a) / g.B, wb = double(b) / g.B;
  auto inside = [&](int k) {
    const double u = ua + (S == 1 ? du * k : du * k / S), w = wb + (S == 1 ? dw * k : dw * k / S);
    return u >= 0 && u <= umax && w >= 0 && w <= wmax;
  };
  double klo = 0, khi = K;  // the real-valued run
  auto clip = [&](double x0, double dx, double xmax) {
    if (dx == 0) {
      if (x0 < 0 || x0 > xmax) klo = 1e30;
      return;
    }
    const double e0 = -x0 / dx * S, e1 = (xmax - x0) / dx * S;
    klo = std::max(klo, std::min(e0, e1)), khi = std::min(khi, std::max(e0, e1));
  };
  clip(ua, du, umax);
  clip(wb, dw, wmax);
  int k0 = klo <= 0 ? 0 : klo >= K ? K : int(klo);
  if (k0 < K && inside(k0)) {
    while (k0 > 0 && inside(k0 - 1)) --k0;
  } else {
    while (k0 < K && k0 <= khi + 2 && !inside(k0)) ++k0;
  }
  k0_out = k1_out = k0 < K && inside(k0) ? k0 : K;
  if (k0_out < K) {
    int k1 = khi >= K ? K : std::max(k0_out + 1, int(khi) + 1);
    while (k1 > k0_out + 1 && !inside(k1 - 1)) --k1;
    while (k1 < K && inside(k1)) ++k1;
    k1_out = k1;
  }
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

namespace {

// World point -> traversal index coordinates; world direction -> traversal index direction.
Vec3 traversal_point(const Volume& vol, const HybridGeometry& g, Vec3 p) {
  Vec3 c;
  for (int t = 0; t < 3; ++t) {
    const int ax = g.vol_axis[size_t(t)];
    const double i = p[ax] / vol.spacing[size_t(ax)];
    c[t] = g.flip[size_t(t)] ? (g.n[size_t(t)] - 1) - i : i;
  }
  return c;
}
Vec3 traversal_dir(const Volume& vol, const HybridGeometry& g, Vec3 d) {
  Vec3 c;
  for (int t = 0; t < 3; ++t) {
    const int ax = g.vol_axis[size_t(t)];
    const double i = d[ax] / vol.spacing[size_t(ax)];
    c[t] = g.flip[size_t(t)] ? -i : i;
  }
  return c;
}

// Perspective: eye, per-ray slopes, the base-plane extent and the projective warp.
void setup_perspective(const Volume& vol, const Camera& cam, HybridGeometry& g) {
  const int F = g.F, B = g.B, S = g.S;
  g.perspective = true;
  g.eye = traversal_point(vol, g, cam.eye());
  if (!(g.eye[2] <= -1.0))
    throw param_error(
        "hybrid caster: the perspective eye must be at least one slice in front of the base plane "
        "(raise --distance)");
  g.kappa = 1.0 / -g.eye[2];
  g.du0 = -g.eye[0] * g.kappa;
  g.dw0 = -g.eye[1] * g.kappa;
  g.KAP = std::llround(std::ldexp(g.kappa, F + HybridGeometry::kSpreadExtraBits));
  g.DU0 = std::llround(std::ldexp(g.du0, F));
  g.DW0 = std::llround(std::ldexp(g.dw0, F));
  // Base-plane extent: the rays with a sample inside the data box, by the
  // exact integer mask (a ray's samples move linearly, so it has one inside
  // iff the segment between its first and last sample meets [0, max]).
  // Candidates: the float bound of the union over slices, widened by 2B.
  const int T = g.n[2] - 1;
  const int64_t unit = (int64_t(1) << F) / B * S;
  auto extent = [&](int nn, double d0, bool u_axis, int& lo_out, int& hi_out) {
    const double s_back = 1 + g.kappa * T;
    const double lo = std::min(0.0, (0 - d0 * T) / s_back), hi = std::max(double(nn - 1), (nn - 1 - d0 * T) / s_back);
    const int a0 = int(std::floor(lo * B)) - 2 * B, a1 = int(std::ceil(hi * B)) + 2 * B;
    const int64_t pmax = int64_t(nn - 1) * S << F;
    lo_out = a1, hi_out = a0;
    for (int a = a0; a <= a1; ++a) {
      const int64_t D = u_axis ? g.ray_DU(a) : g.ray_DW(a);
      const int64_t p0 = a * unit, p1 = p0 + int64_t(g.K - 1) * D;
      if (std::max(p0, p1) >= 0 && std::min(p0, p1) <= pmax) lo_out = std::min(lo_out, a), hi_out = std::max(hi_out, a);
    }
    if (lo_out > hi_out) lo_out = hi_out = 0;
  };
  extent(g.n[0], g.du0, true, g.a_min, g.a_max);
  extent(g.n[1], g.dw0, false, g.b_min, g.b_max);
  // Projective warp: the camera ray through pixel (x, y) has direction
  // D0 + x*DX + y*DY (traversal index frame, unnormalised, linear in x, y);
  // it meets m = 0 at u0 = eu - em*dir_u/dir_m, so
  //   pa = (B*(eu*dir_m - em*dir_u) - a_min*dir_m) / dir_m   (pb likewise with w, b_min).
  auto dir_of = [&](int x, int y) {
    const Vec3 d = cam.ray(x, y).direction;
    return traversal_dir(vol, g, d / dot(d, cam.forward()));
  };
  const Vec3 D0 = dir_of(0, 0), DX = dir_of(1, 0) - D0, DY = dir_of(0, 1) - D0;
  const Vec3 e = g.eye;
  auto row = [&](int axis, int offset, double out[3]) {
    const Vec3 ds[3] = {D0, DX, DY};
    for (int c = 0; c < 3; ++c) {
      const Vec3& d = ds[c];
      out[c] = B * (e[axis] * d[2] - e[2] * d[axis]) - offset * d[2];
    }
  };
  double h[3][3];
  row(0, g.a_min, h[0]);
  row(1, g.b_min, h[1]);
  h[2][0] = D0[2], h[2][1] = DX[2], h[2][2] = DY[2];
  const double cx = (cam.width() - 1) / 2.0, cy = (cam.height() - 1) / 2.0;
  const double norm = h[2][0] + h[2][1] * cx + h[2][2] * cy;
  for (auto& r : h)
    for (double& v : r) v /= norm;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.warp_h[r][c] = h[r][c];
  // The denominator is linear in (x, y): positive at the four corners means
  // every final pixel's ray moves toward +m and meets the base plane.
  for (int y : {0, cam.height() - 1})
    for (int x : {0, cam.width() - 1})
      if (!(h[2][0] + h[2][1] * x + h[2][2] * y > 1e-3))
        throw param_error(
            "hybrid caster: perspective field of view too wide for one base plane (raise --distance or "
            "--zoom)");
}

}  // namespace

HybridGeometry make_hybrid_geometry(const Volume& vol, const Camera& cam, int B, int S, int F) {
  if (B < 1 || (B & (B - 1)) != 0 || B > 64) throw param_error("ray oversampling must be a power of two in [1, 64]");
  if (S < 1 || S > 64) throw param_error("slice samples must be in [1, 64]");
  HybridGeometry g;
  g.B = B;
  g.S = S;
  g.F = F;
  while ((1 << g.log2B) < B) ++g.log2B;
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
  if (cam.perspective()) {
    setup_perspective(vol, cam, g);
    return g;
  }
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
