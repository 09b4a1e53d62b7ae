#include "reference/object_order/resampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vrw::oo {

SliceGrid::SliceGrid(const Volume& vol, const ObjectOrderParams& p) : camera(vol, p.view) {
  width = p.view.width;
  height = p.view.height;
  spacing = vol.spacing;
  dims = vol.dims;
  ref_length = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  dt = p.step * ref_length;
  const double D = camera.diagonal();
  slices = int(std::ceil(D / dt - 1e-9)) + 1;
  // Ortho rays start on the image plane one diagonal in front of the centre
  // (camera.cpp); perspective rays start at the eye.
  t_centre = camera.perspective() ? p.view.distance * D : D;
}

double SliceGrid::lateral(int k) const {
  // camera.pixel_size() is the pixel footprint at the centre's depth in both projections.
  return camera.perspective() ? camera.pixel_size() * t(k) / t_centre : camera.pixel_size();
}

void SliceGrid::ray(int u, int v, Vec3& p_start, Vec3& dp) const {
  const Ray r = camera.ray(u, v);
  const Vec3 o{r.origin.x / spacing[0], r.origin.y / spacing[1], r.origin.z / spacing[2]};
  const Vec3 d{r.direction.x / spacing[0], r.direction.y / spacing[1], r.direction.z / spacing[2]};
  p_start = o + d * t(-1);
  dp = d * dt;
}

void ray_slice_range(const SliceGrid& g, const Vec3& p_start, const Vec3& dp, double lo_off, double hi_off, int& k0,
                     int& k1) {
  // Locations are p_start + (k+1)*dp; solve lo <= x <= hi per axis for s = k+1.
  double s_lo = -std::numeric_limits<double>::infinity(), s_hi = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = lo_off, hi = g.dims[size_t(a)] - 1 + hi_off;
    if (std::fabs(dp[a]) < 1e-12) {
      if (p_start[a] < lo || p_start[a] > hi) {
        k0 = 1;
        k1 = 0;
        return;
      }
      continue;
    }
    double s1 = (lo - p_start[a]) / dp[a], s2 = (hi - p_start[a]) / dp[a];
    if (s1 > s2) std::swap(s1, s2);
    s_lo = std::max(s_lo, s1);
    s_hi = std::min(s_hi, s2);
  }
  if (!(s_lo <= s_hi)) {
    k0 = 1;
    k1 = 0;
    return;
  }
  // One slice of slack each side covers the rounding of the fixed-point addresses.
  k0 = int(std::max(-1.0, std::floor(s_lo) - 2.0));
  k1 = int(std::min(double(g.slices), std::ceil(s_hi) + 1.0));
}

// ---------------------------------------------------------------- float path

FloatGeometryUnit::FloatGeometryUnit(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& grid)
    : vol_(vol), g_(grid), filter_(p.filter), cube_(p.cube), dlut_(65536) {
  const bool identity = p.density_is_identity();
  for (int x = 0; x < 65536; ++x) dlut_[size_t(x)] = identity ? float(x / 65535.0) : float(p.density(x / 65535.0));
  outside_ = dlut_[0];
}

float FloatGeometryUnit::sample(const Vec3& P) const {
  const int nx = vol_.dims[0], ny = vol_.dims[1], nz = vol_.dims[2];
  if (cube_ == DataCube::kCentres) {
    if (P.x < 0 || P.y < 0 || P.z < 0 || P.x > nx - 1 || P.y > ny - 1 || P.z > nz - 1) return 0.0f;
  }
  const double fx = std::floor(P.x), fy = std::floor(P.y), fz = std::floor(P.z);
  const int i = int(fx), j = int(fy), k = int(fz);
  if (i < -1 || j < -1 || k < -1 || i >= nx || j >= ny || k >= nz) return outside_;
  const uint16_t* d = vol_.data.data();
  const size_t sy = size_t(nx), sz = size_t(nx) * ny;
  float v[8];
  if (i >= 0 && j >= 0 && k >= 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
    const uint16_t* q = d + size_t(k) * sz + size_t(j) * sy + size_t(i);
    const size_t off[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
    for (int n = 0; n < 8; ++n) v[n] = dlut_[q[off[n]]];
  } else {
    for (int n = 0; n < 8; ++n) v[n] = dlut_[vol_.at_or_zero(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2))];
  }
  if (filter_ == ResampleFilter::kTrilinear) {
    // The same weights as filter_weights(), as lerps along x, y, z (fast path).
    const float wx = float(P.x - fx), wy = float(P.y - fy), wz = float(P.z - fz);
    auto lerp = [](float a, float b, float w) { return a + (b - a) * w; };
    const float a = lerp(v[0], v[1], wx), b = lerp(v[2], v[3], wx), c = lerp(v[4], v[5], wx), e = lerp(v[6], v[7], wx);
    return lerp(lerp(a, b, wy), lerp(c, e, wy), wz);
  }
  double w[8];
  filter_weights(filter_, P.x - fx, P.y - fy, P.z - fz, w);
  double s = 0;
  for (int n = 0; n < 8; ++n) s += w[n] * v[n];
  return float(s);
}

long long FloatGeometryUnit::row(int v, float* row) const {
  long long touched = 0;
  const bool centres = cube_ == DataCube::kCentres;
  const float fill = centres ? 0.0f : outside_;
  for (int u = -1; u <= g_.width; ++u) {
    Vec3 p0, dp;
    g_.ray(u, v, p0, dp);
    int k0, k1;
    ray_slice_range(g_, p0, dp, centres ? -0.5 : -1.5, centres ? 0.5 : 1.5, k0, k1);
    for (int k = -1; k <= g_.slices; ++k) {
      float& out = row[g_.at(u, k)];
      if (k < k0 || k > k1) {
        out = fill;
        continue;
      }
      const Vec3 P = p0 + dp * double(k + 1);
      out = sample(P);
      const int i = int(std::floor(P.x)), j = int(std::floor(P.y)), kk = int(std::floor(P.z));
      touched += i >= -1 && j >= -1 && kk >= -1 && i < vol_.dims[0] && j < vol_.dims[1] && kk < vol_.dims[2];
    }
  }
  return touched;
}

// ---------------------------------------------------------------- bit-accurate path

FixedGeometryUnit::FixedGeometryUnit(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& grid)
    : vol_(vol), g_(grid), cfg_(p.fixed), cube_(p.cube), wm_(p.filter, p.fixed.weight_frac_bits, p.fixed.weight_bits) {
  cfg_.validate();
  const int nv = 1 << cfg_.voxel_bits;
  const double dmax = double((1 << cfg_.density_bits) - 1), vmax = double(nv - 1);
  const bool identity = p.density_is_identity();
  dlut_.resize(size_t(nv));
  for (int x = 0; x < nv; ++x) {
    const double d = identity ? x / vmax : p.density(x / vmax);
    dlut_[size_t(x)] = uint16_t(std::min(dmax, std::max(0.0, std::round(d * dmax))));
  }
}

RayAddress FixedGeometryUnit::address(int u, int v) const {
  Vec3 p0, dp;
  g_.ray(u, v, p0, dp);
  RayAddress r;
  const double s = double(int64_t(1) << cfg_.pos_frac_bits);
  for (int a = 0; a < 3; ++a) {
    r.p0[a] = std::llround(p0[a] * s);
    r.dp[a] = std::llround(dp[a] * s);
  }
  return r;
}

uint16_t FixedGeometryUnit::location(const int64_t P[3], bool& touched) const {
  const int F = cfg_.pos_frac_bits, b = cfg_.weight_frac_bits;
  const int nx = vol_.dims[0], ny = vol_.dims[1], nz = vol_.dims[2];
  touched = false;
  if (cube_ == DataCube::kCentres) {
    const int64_t hx = int64_t(nx - 1) << F, hy = int64_t(ny - 1) << F, hz = int64_t(nz - 1) << F;
    if (P[0] < 0 || P[1] < 0 || P[2] < 0 || P[0] > hx || P[1] > hy || P[2] > hz) return 0;
  }
  // 1-2: round to the weight resolution, split into cell address and weight address.
  const int64_t half = int64_t(1) << (F - b - 1), fmask = (int64_t(1) << F) - 1;
  int base[3];
  uint32_t addr = 0;
  for (int a = 0; a < 3; ++a) {
    const int64_t R = P[a] + half;
    base[a] = int(R >> F);
    addr = (addr << b) | uint32_t((R & fmask) >> (F - b));
  }
  const int i = base[0], j = base[1], k = base[2];
  if (i < -1 || j < -1 || k < -1 || i >= nx || j >= ny || k >= nz) return dlut_[0];  // = sum(w) * dlut[0] >> (wb-1)
  touched = true;
  // 3-4: the eight neighbours, zero outside, through the density LUT.
  const int vshift = 16 - cfg_.voxel_bits;
  int64_t D[8];
  if (i >= 0 && j >= 0 && k >= 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
    const size_t sy = size_t(nx), sz = size_t(nx) * ny;
    const uint16_t* q = vol_.data.data() + size_t(k) * sz + size_t(j) * sy + size_t(i);
    const size_t off[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
    for (int n = 0; n < 8; ++n) D[n] = dlut_[size_t(q[off[n]] >> vshift)];
  } else {
    for (int n = 0; n < 8; ++n)
      D[n] = dlut_[size_t(vol_.at_or_zero(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2)) >> vshift)];
  }
  // 5-6: weight memory and interpolator.
  uint16_t w[8];
  wm_.read(addr, w);
  int64_t s = 0;
  for (int n = 0; n < 8; ++n) s += int64_t(w[n]) * D[n];
  const int wf = cfg_.weight_bits - 1;
  s = (s + (int64_t(1) << (wf - 1))) >> wf;
  return uint16_t(std::min<int64_t>(s, (int64_t(1) << cfg_.density_bits) - 1));
}

long long FixedGeometryUnit::row(int v, uint16_t* row) const {
  long long touched = 0;
  const bool centres = cube_ == DataCube::kCentres;
  const uint16_t fill = centres ? 0 : dlut_[0];
  for (int u = -1; u <= g_.width; ++u) {
    Vec3 p0f, dpf;
    g_.ray(u, v, p0f, dpf);
    // Widen the box by the worst drift of the rounded addresses from the float
    // ray ((K+2) half-LSB steps plus the start), so the skip never changes a result.
    const double drift = (g_.slices + 3) * std::ldexp(0.5, -cfg_.pos_frac_bits);
    int k0, k1;
    ray_slice_range(g_, p0f, dpf, (centres ? -0.5 : -1.5) - drift, (centres ? 0.5 : 1.5) + drift, k0, k1);
    const RayAddress r = address(u, v);
    for (int k = -1; k <= g_.slices; ++k) {
      uint16_t& out = row[g_.at(u, k)];
      if (k < k0 || k > k1) {
        out = fill;
        continue;
      }
      const int64_t P[3] = {r.p0[0] + int64_t(k + 1) * r.dp[0], r.p0[1] + int64_t(k + 1) * r.dp[1],
                            r.p0[2] + int64_t(k + 1) * r.dp[2]};
      bool t;
      out = location(P, t);
      touched += t;
    }
  }
  return touched;
}

}  // namespace vrw::oo
