#include "reference/image_order.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include "reference/block_range.h"
#include "reference/error.h"
#include "reference/parallel.h"

namespace vrw {

RaySegment setup_ray(const Volume& vol, const Ray& ray, double step_world) {
  RaySegment seg;
  // Index-space origin and direction; t stays the world distance.
  Vec3 o{ray.origin.x / vol.spacing[0], ray.origin.y / vol.spacing[1], ray.origin.z / vol.spacing[2]};
  Vec3 d{ray.direction.x / vol.spacing[0], ray.direction.y / vol.spacing[1], ray.direction.z / vol.spacing[2]};
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double hi = vol.dims[a] - 1;
    if (d[a] == 0) {
      if (o[a] < 0 || o[a] > hi) return seg;
      continue;
    }
    double t1 = (0 - o[a]) / d[a], t2 = (hi - o[a]) / d[a];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  t_near = std::max(t_near, 0.0);
  if (!(t_near <= t_far)) return seg;
  const double k0 = std::ceil(t_near / step_world), k1 = std::floor(t_far / step_world);
  if (k1 < k0) return seg;
  seg.count = int(k1 - k0) + 1;
  seg.t0 = k0 * step_world;
  seg.dt = step_world;
  seg.p0 = o + d * seg.t0;
  seg.dp = d * step_world;
  return seg;
}

FrameSetup::FrameSetup(const Volume& vol, const RenderParams& p) : camera(vol, p.view) {
  ref_length = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  step_world = p.step * ref_length;
  const double D = camera.diagonal();
  for (const auto& l : p.lights)
    light_world.push_back(
        camera.centre() +
        (camera.right() * l.position.x + camera.down() * l.position.y + camera.forward() * l.position.z) * D);
  // Depth cue runs over the volume's bounding sphere along the view axis.
  const double t_centre = length(camera.centre() - camera.eye());
  cue_t_front = t_centre - D / 2;
  cue_t_back = t_centre + D / 2;
  depth_cue = p.depth_cue;
}

namespace {

// Float classification tables: kTable+1 entries over [0,1], read with linear
// interpolation. Exact for control points on multiples of 1/kTable; otherwise
// the error is at most the TF's slope change within one entry.
constexpr int kTable = 4096;
constexpr int kGradTable = 1024;

struct FloatTables {
  std::vector<float> opacity, r, g, b, ks, grad_opacity;
  std::vector<float> opacity_corrected;  // 1-(1-a)^(step/ref) per entry, when the gradient factor is constant
  OpacityRanges ranges;                  // which opacity values are exactly 0, for space leaping
  explicit FloatTables(const TransferFunction& tf) {
    auto fill = [](std::vector<float>& t, int n, const PiecewiseLinear& f) {
      t.resize(size_t(n) + 2);
      for (int i = 0; i <= n; ++i) t[size_t(i)] = float(f(double(i) / n));
      t[size_t(n) + 1] = t[size_t(n)];  // guard for interpolation at exactly 1.0
    };
    fill(opacity, kTable, tf.opacity);
    fill(r, kTable, tf.color[0]);
    fill(g, kTable, tf.color[1]);
    fill(b, kTable, tf.color[2]);
    fill(ks, kTable, tf.specular);
    fill(grad_opacity, kGradTable, tf.gradient_opacity);
    opacity_corrected.resize(opacity.size());
    ranges = OpacityRanges(opacity, kTable);
  }
  // The value-indexed tables side by side, so one sample's classification reads one or two
  // cache lines instead of six (filled by correct_for_step).
  struct Entry {
    float a, r, g, b, ks, a_corrected;
  };
  std::vector<Entry> cls;
  void correct_for_step(float e) {
    for (size_t i = 0; i < opacity.size(); ++i)
      opacity_corrected[i] = e == 1.0f ? opacity[i] : 1.0f - std::pow(1.0f - std::min(opacity[i], 1.0f), e);
    cls.resize(opacity.size());
    for (size_t i = 0; i < opacity.size(); ++i) cls[i] = {opacity[i], r[i], g[i], b[i], ks[i], opacity_corrected[i]};
  }
  // Where x falls in an n-entry table: entry i, fraction f. Every table read
  // below is t[i] + (t[i+1] - t[i]) * f, so reading several tables at one
  // index gives the same floats as looking each up on its own.
  struct Index {
    size_t i;
    float f;
  };
  static Index index(int n, float x) {
    x = std::min(std::max(x, 0.0f), 1.0f) * float(n);
    const int i = int(x);
    return {size_t(i), x - float(i)};
  }
  static float lookup(const std::vector<float>& t, int n, float x) {
    const Index q = index(n, x);
    return t[q.i] + (t[q.i + 1] - t[q.i]) * q.f;
  }
  // Entry field m (a pointer to member) interpolated at q.
  float at(float Entry::*m, Index q) const { return cls[q.i].*m + (cls[q.i + 1].*m - cls[q.i].*m) * q.f; }
  bool transparent(float lo, float hi) const { return ranges.transparent(lo, hi); }
};

// Coarse min/max over blocks of cells, for exact empty-space leaping: a
// sample whose cell lies in a block whose value range has zero TF opacity
// would composite with alpha exactly 0, so it is skipped. Three levels: 4^3
// cells, 16^3 and 64^3 (empty when all their children are), so large empty
// regions cost a few jumps per ray.
struct BlockRange {
  static constexpr int kLevels = 3;
  static constexpr int kShift = kBlockShift;
  static constexpr int kShifts[kLevels] = {kBlockShift, kBlockShift + 2, kBlockShift + 4};
  int bx = 0, by = 0, bz = 0;
  int n[kLevels][3] = {};               // blocks per axis at each level
  std::vector<uint8_t> empty[kLevels];  // 1: every cell of the block is transparent
  // Emptiness for this frame's transfer function, at every level.
  BlockRange(const Volume& vol, const FloatTables& t, const std::vector<uint16_t>& blo,
             const std::vector<uint16_t>& bhi) {
    bx = block_count(vol.dims[0]);
    by = block_count(vol.dims[1]);
    bz = block_count(vol.dims[2]);
    n[0][0] = bx, n[0][1] = by, n[0][2] = bz;
    empty[0].resize(blo.size());
    for (size_t b = 0; b < blo.size(); ++b) empty[0][b] = t.transparent(blo[b] / 65535.0f, bhi[b] / 65535.0f);
    for (int l = 1; l < kLevels; ++l) {
      for (int a = 0; a < 3; ++a) n[l][a] = (n[l - 1][a] + 3) / 4;
      empty[l].assign(size_t(n[l][0]) * n[l][1] * n[l][2], 1);
      for (int c = 0; c < n[l - 1][2]; ++c)
        for (int b = 0; b < n[l - 1][1]; ++b)
          for (int a = 0; a < n[l - 1][0]; ++a)
            if (!empty[l - 1][(size_t(c) * n[l - 1][1] + b) * n[l - 1][0] + a])
              empty[l][(size_t(c / 4) * n[l][1] + b / 4) * n[l][0] + a / 4] = 0;
    }
  }
  bool in_blocks(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && (i >> kShift) < bx && (j >> kShift) < by && (k >> kShift) < bz;
  }
  // The level (2: 64^3, 1: 16^3, 0: 4^3) of the largest empty block holding
  // cell (i,j,k), or -1. Cells outside the volume (partially outside samples)
  // are never skipped.
  int empty_level(int i, int j, int k) const {
    if (!in_blocks(i, j, k)) return -1;
    for (int l = kLevels - 1; l >= 0; --l) {
      const int s = kShifts[l];
      if (empty[l][(size_t(k >> s) * n[l][1] + (j >> s)) * n[l][0] + (i >> s)]) return l;
    }
    return -1;
  }
};

// Voxel access for the float path. T = uint16_t reads the datapath values;
// T = uint8_t reads a narrowed copy of a uint8-sourced volume (every value a
// multiple of 257), half the memory traffic for the same normalised values.
template <typename T>
struct VoxelsT {
  const T* d;
  int nx, ny, nz;
  size_t sy, sz;
  float scale;  // raw -> normalised value
  VoxelsT(const Volume& v, const T* data)
      : d(data),
        nx(v.dims[0]),
        ny(v.dims[1]),
        nz(v.dims[2]),
        sy(size_t(v.dims[0])),
        sz(size_t(v.dims[0]) * v.dims[1]),
        scale(1.0f / float(T(~T(0)))) {}
  float at(int i, int j, int k) const {
    if (unsigned(i) >= unsigned(nx) || unsigned(j) >= unsigned(ny) || unsigned(k) >= unsigned(nz)) return 0.0f;
    return d[size_t(k) * sz + size_t(j) * sy + size_t(i)];
  }
  // True when [i-m, i+1+m] x ... lies inside the volume.
  bool inside(int i, int j, int k, int m) const {
    return i >= m && j >= m && k >= m && i + 1 + m < nx && j + 1 + m < ny && k + 1 + m < nz;
  }
};

inline float lerp(float a, float b, float w) { return a + (b - a) * w; }

struct Cell {
  int i, j, k;
  float fx, fy, fz;
};
// floor() for x > -1 by truncation: sample positions lie within the volume up
// to rounding, and std::floor is a library call on baseline x86-64.
inline int floor_above_minus1(float x) { return int(x + 1.0f) - 1; }
// ceil() of a value above -1 (std::ceil is a library call there too).
inline int ceil_nonneg(double x) {
  const int i = int(x);
  return i + (double(i) < x);
}
inline Cell locate(float x, float y, float z) {
  if (x <= -1.0f || y <= -1.0f || z <= -1.0f) {  // only via the public test helpers
    const float ix = std::floor(x), iy = std::floor(y), iz = std::floor(z);
    return {int(ix), int(iy), int(iz), x - ix, y - iy, z - iz};
  }
  const int i = floor_above_minus1(x), j = floor_above_minus1(y), k = floor_above_minus1(z);
  return {i, j, k, x - float(i), y - float(j), z - float(k)};
}

inline float trilerp(const float v[8], float fx, float fy, float fz) {
  const float a = lerp(v[0], v[1], fx), b = lerp(v[2], v[3], fx), c = lerp(v[4], v[5], fx), d = lerp(v[6], v[7], fx);
  return lerp(lerp(a, b, fy), lerp(c, d, fy), fz);
}

// The cell's 8 voxels V0..V7, x fastest (V0=(i,j,k), V1=(i+1,j,k), V2=(i,j+1,k) ...).
template <typename Vx>
inline void fetch8(const Vx& vx, const Cell& c, float v[8], bool inside) {
  if (inside) {
    const auto* p = vx.d + size_t(c.k) * vx.sz + size_t(c.j) * vx.sy + size_t(c.i);
    v[0] = p[0];
    v[1] = p[1];
    v[2] = p[vx.sy];
    v[3] = p[vx.sy + 1];
    v[4] = p[vx.sz];
    v[5] = p[vx.sz + 1];
    v[6] = p[vx.sz + vx.sy];
    v[7] = p[vx.sz + vx.sy + 1];
    return;
  }
  for (int n = 0; n < 8; ++n) v[n] = vx.at(c.i + (n & 1), c.j + ((n >> 1) & 1), c.k + (n >> 2));
}

// Gradient in raw voxel units per voxel (index space).
template <typename Vx>
Vec3 gradient_raw(const Vx& vx, GradientMode mode, const Cell& c, const float v[8]) {
  if (mode == GradientMode::kFast) {
    // Derivative of the tri-linear interpolant: differences of opposite face values.
    const float gx = lerp(lerp(v[1] - v[0], v[3] - v[2], c.fy), lerp(v[5] - v[4], v[7] - v[6], c.fy), c.fz);
    const float gy = lerp(lerp(v[2] - v[0], v[3] - v[1], c.fx), lerp(v[6] - v[4], v[7] - v[5], c.fx), c.fz);
    const float gz = lerp(lerp(v[4] - v[0], v[5] - v[1], c.fx), lerp(v[6] - v[2], v[7] - v[3], c.fx), c.fy);
    return {gx, gy, gz};
  }
  float gx[8], gy[8], gz[8];
  if (mode == GradientMode::kCentral4 && vx.inside(c.i, c.j, c.k, 1)) {
    // Interior fast path: direct indexing, no bounds checks.
    const auto* b = vx.d + size_t(c.k) * vx.sz + size_t(c.j) * vx.sy + size_t(c.i);
    const ptrdiff_t sy = ptrdiff_t(vx.sy), sz = ptrdiff_t(vx.sz);
    for (int n = 0; n < 8; ++n) {
      const auto* q = b + (n & 1) + ((n >> 1) & 1) * sy + (n >> 2) * sz;
      gx[n] = 0.5f * (float(q[1]) - float(q[-1]));
      gy[n] = 0.5f * (float(q[sy]) - float(q[-sy]));
      gz[n] = 0.5f * (float(q[sz]) - float(q[-sz]));
    }
    return {trilerp(gx, c.fx, c.fy, c.fz), trilerp(gy, c.fx, c.fy, c.fz), trilerp(gz, c.fx, c.fy, c.fz)};
  }
  for (int n = 0; n < 8; ++n) {
    const int i = c.i + (n & 1), j = c.j + ((n >> 1) & 1), k = c.k + (n >> 2);
    if (mode == GradientMode::kCentral4) {
      gx[n] = 0.5f * (vx.at(i + 1, j, k) - vx.at(i - 1, j, k));
      gy[n] = 0.5f * (vx.at(i, j + 1, k) - vx.at(i, j - 1, k));
      gz[n] = 0.5f * (vx.at(i, j, k + 1) - vx.at(i, j, k - 1));
    } else {
      // Eq. 2: W = [0 .5 0; .5 1 .5; 0 .5 0] on each side, sum 3 per side,
      // so the difference is 6x the derivative.
      auto side = [&](int a, int axis) {
        auto V = [&](int u, int w) {
          return axis == 0   ? vx.at(i + a, j + u, k + w)
                 : axis == 1 ? vx.at(i + u, j + a, k + w)
                             : vx.at(i + u, j + w, k + a);
        };
        return V(0, 0) + 0.5f * (V(-1, 0) + V(1, 0) + V(0, -1) + V(0, 1));
      };
      gx[n] = (side(1, 0) - side(-1, 0)) * (1.0f / 6.0f);
      gy[n] = (side(1, 1) - side(-1, 1)) * (1.0f / 6.0f);
      gz[n] = (side(1, 2) - side(-1, 2)) * (1.0f / 6.0f);
    }
  }
  return {trilerp(gx, c.fx, c.fy, c.fz), trilerp(gy, c.fx, c.fy, c.fz), trilerp(gz, c.fx, c.fy, c.fz)};
}

constexpr float kInv65535 = 1.0f / 65535.0f;
using Voxels = VoxelsT<uint16_t>;

template <typename T>
struct FloatRenderer {
  const Volume& vol;
  const RenderParams& p;
  FrameSetup frame;
  FloatTables tables;
  BlockRange blocks;
  VoxelsT<T> vx;
  float grad_scale[3];  // index-space gradient -> normalised value per reference length, per axis
  // Shading in float: single precision is far finer than any display and
  // than the bit-accurate path, and double precision cost 3 square roots and
  // 9 divisions a sample.
  struct LightF {
    float pos[3], intensity;
  };
  std::vector<LightF> lights_f;
  float ambient_f, diffuse_f, gmax_f;
  float alpha_exp;                // step / reference length, for opacity correction
  bool grad_opacity_const;        // gradient factor is 1: opacity depends on the value only, use the corrected table
  std::vector<float> spec_table;  // x^n over [0,1], kSpec+2 entries, read with interpolation
  static constexpr int kSpec = 4096;
  bool leap;
  // The gradient cache (VolumeAccel::grad4) when this frame reads it, and the
  // offsets of a cell's 8 corners in it.
  const int16_t* gcache = nullptr;
  ptrdiff_t gcorner[8] = {};

  FloatRenderer(const Volume& v, const RenderParams& prm, const T* data, const VolumeAccel& accel)
      : vol(v), p(prm), frame(v, prm), tables(prm.tf), blocks(v, tables, accel.block_lo, accel.block_hi), vx(v, data) {
    const double r = frame.ref_length;
    for (int a = 0; a < 3; ++a) grad_scale[a] = float(r / v.spacing[a] * double(vx.scale));
    for (size_t l = 0; l < frame.light_world.size(); ++l)
      lights_f.push_back({{float(frame.light_world[l].x), float(frame.light_world[l].y), float(frame.light_world[l].z)},
                          float(p.lights[l].intensity)});
    ambient_f = float(p.ambient);
    diffuse_f = float(p.diffuse);
    gmax_f = float(p.tf.gradient_max);
    alpha_exp = float(frame.step_world / r);
    tables.correct_for_step(alpha_exp);
    grad_opacity_const = p.tf.gradient_opacity.points().size() == 1 && p.tf.gradient_opacity.points()[0].second == 1.0;
    spec_table.resize(kSpec + 2);
    for (int i = 0; i <= kSpec; ++i) spec_table[size_t(i)] = float(std::pow(double(i) / kSpec, p.specular_power));
    spec_table[kSpec + 1] = spec_table[kSpec];
    leap = p.space_leaping && (p.projection == Projection::kComposite || p.projection == Projection::kFirstOpaque ||
                               p.projection == Projection::kLastOpaque);
    if (std::is_same<T, uint8_t>::value && p.gradient_cache && !accel.grad4.empty() &&
        p.gradient == GradientMode::kCentral4) {
      gcache = accel.grad4.data();
      for (int n = 0; n < 8; ++n)
        gcorner[n] =
            4 * (ptrdiff_t(n & 1) + ptrdiff_t((n >> 1) & 1) * ptrdiff_t(vx.sy) + ptrdiff_t(n >> 2) * ptrdiff_t(vx.sz));
    }
  }

  // Shaded colour of a classified sample (before compositing): g the gradient
  // (normalised value per reference length), pw the world position, v the unit
  // vector towards the viewer.
  void shade(const float g[3], float gmag, const float pw[3], const float v[3], float t, const float base[3], float ks,
             float out[3]) const {
    float diff = 0, spec = 0;
    if (gmag > 0) {
      const float inv = 1.0f / gmag;
      float n[3] = {-g[0] * inv, -g[1] * inv, -g[2] * inv};
      if (n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];  // two-sided
      for (const LightF& lt : lights_f) {
        float L[3] = {lt.pos[0] - pw[0], lt.pos[1] - pw[1], lt.pos[2] - pw[2]};
        const float ll = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
        if (ll > 0) {
          const float il = 1.0f / std::sqrt(ll);
          L[0] *= il, L[1] *= il, L[2] *= il;
        }
        float H[3] = {L[0] + v[0], L[1] + v[1], L[2] + v[2]};
        const float hh = H[0] * H[0] + H[1] * H[1] + H[2] * H[2];
        if (hh > 0) {
          const float ih = 1.0f / std::sqrt(hh);
          H[0] *= ih, H[1] *= ih, H[2] *= ih;
        }
        diff += lt.intensity * std::max(0.0f, n[0] * L[0] + n[1] * L[1] + n[2] * L[2]);
        spec += lt.intensity * FloatTables::lookup(spec_table, kSpec, n[0] * H[0] + n[1] * H[1] + n[2] * H[2]);
      }
    } else {
      diff = 1.0f;  // no gradient: treat as fully lit, no highlight
    }
    const float f = ambient_f + diffuse_f * diff;
    // Clamped to [0,1] as a hardware shader output is (and as the bit-accurate path does).
    for (int c = 0; c < 3; ++c) out[c] = std::min(1.0f, base[c] * f + ks * spec);
    apply_cue(t, out);
  }
  void apply_cue(float t, float c[3]) const {
    if (p.depth_cue <= 0) return;
    float d = float((t - frame.cue_t_front) / (frame.cue_t_back - frame.cue_t_front));
    d = std::min(std::max(d, 0.0f), 1.0f);
    const float cue = 1.0f - float(p.depth_cue) * d;
    for (int k = 0; k < 3; ++k) c[k] *= cue;
  }

  void ray(int u, int v, float* out, RenderStats& st) const {
    const Ray ray = frame.camera.ray(u, v);
    const RaySegment seg = setup_ray(vol, ray, frame.step_world);
    // World position of sample k is w0 + wd * k; to_eye the unit vector to the
    // viewer (parallel projection), eye the eye point (perspective).
    const bool perspective = frame.camera.perspective();
    float w0[3], wd[3], to_eye[3], eye[3];
    for (int a = 0; a < 3; ++a) {
      w0[a] = float(seg.p0[a] * vol.spacing[a]);
      wd[a] = float(seg.dp[a] * vol.spacing[a]);
      to_eye[a] = float(-ray.direction[a]);
      eye[a] = float(ray.origin[a]);
    }
    out[0] = out[1] = out[2] = out[3] = 0;
    if (seg.count == 0) return;
    ++st.rays;
    const bool composite = p.projection == Projection::kComposite;
    const bool need_gradient = p.needs_gradient();
    float C[3] = {0, 0, 0}, A = 0, vmax = 0;
    double xsum = 0;
    bool found = false;
    const float ert = float(p.ert_threshold);
    // Positions in float (p0 + k*dp, not accumulated): cheap and exact enough
    // (k*dp < 2^12 voxels keeps 2^-11 voxel resolution or better).
    const float p0x = float(seg.p0.x), p0y = float(seg.p0.y), p0z = float(seg.p0.z);
    const float dpx = float(seg.dp.x), dpy = float(seg.dp.y), dpz = float(seg.dp.z);
    long long n_samples = 0, n_skipped = 0;
    const double inv_dp[3] = {seg.dp.x != 0 ? 1 / seg.dp.x : 0, seg.dp.y != 0 ? 1 / seg.dp.y : 0,
                              seg.dp.z != 0 ? 1 / seg.dp.z : 0};
    // Samples before run_end lie in a 4^3 block already found non-empty, so
    // they skip the emptiness check. Rounding may put one of them just past
    // the block's face into an empty block; it is then sampled instead of
    // skipped and its opacity is exactly 0 (the argument below), so the image
    // is the same either way.
    int run_end = 0;
    // The first sample at or after the ray leaves the level-sh block of cell c.
    auto block_exit = [&](const Cell& c, int sh, int k) {
      double k_exit = 1e30;
      for (int a = 0; a < 3; ++a) {
        const int cell = a == 0 ? c.i : (a == 1 ? c.j : c.k);
        const double lo = (cell >> sh) << sh, hi = lo + (1 << sh);
        if (seg.dp[a] > 0)
          k_exit = std::min(k_exit, (hi - seg.p0[a]) * inv_dp[a]);
        else if (seg.dp[a] < 0)
          k_exit = std::min(k_exit, (lo - seg.p0[a]) * inv_dp[a]);
      }
      return std::max(k + 1, ceil_nonneg(std::min(k_exit, double(seg.count))));
    };
    for (int k = 0; k < seg.count; ++k) {
      const float fk = float(k);
      const Cell c = locate(p0x + dpx * fk, p0y + dpy * fk, p0z + dpz * fk);
      if (leap && k >= run_end) {
        const int level = blocks.empty_level(c.i, c.j, c.k);
        if (level >= 0) {
          // Jump to the first sample at or after the ray leaves this block. A
          // skipped sample that rounding put just past the block face lies within
          // ~1e-4 voxel of it, so its value is within the block's [min, max] up to
          // far less than the one-table-entry margin of transparent(): its
          // opacity is still exactly 0, so the leap never changes the image.
          const int next = block_exit(c, BlockRange::kShifts[level], k);
          n_skipped += next - k;
          k = next - 1;
          continue;
        }
        if (blocks.in_blocks(c.i, c.j, c.k)) run_end = block_exit(c, BlockRange::kShift, k);
      }
      ++n_samples;
      float vox[8];
      const bool in0 = vx.inside(c.i, c.j, c.k, 0);
      const int16_t* gq = nullptr;
      if (gcache && need_gradient && in0) {
        gq = gcache + 4 * (ptrdiff_t(c.k) * ptrdiff_t(vx.sz) + ptrdiff_t(c.j) * ptrdiff_t(vx.sy) + c.i);
        for (int n = 0; n < 8; ++n) vox[n] = float(gq[gcorner[n] + 3]);
      } else {
        fetch8(vx, c, vox, in0);
      }
      const float s = trilerp(vox, c.fx, c.fy, c.fz) * vx.scale;
      if (p.projection == Projection::kMip) {
        vmax = std::max(vmax, s);
        found = true;
        continue;
      }
      if (p.projection == Projection::kWeightedSum) {
        xsum += s;
        continue;
      }
      const FloatTables::Index q = FloatTables::index(kTable, s);
      const float a_value = tables.at(&FloatTables::Entry::a, q);
      if (a_value <= 0) continue;
      float g[3] = {0, 0, 0};
      float gmag = 0;
      if (need_gradient) {
        Vec3 gr;
        if (gq) {
          // gradient_raw's central differences, read from the cache: the same
          // integers, halved and interpolated in the same order.
          float gx[8], gy[8], gz[8];
          for (int n = 0; n < 8; ++n) {
            const int16_t* e = gq + gcorner[n];
            gx[n] = 0.5f * float(e[0]);
            gy[n] = 0.5f * float(e[1]);
            gz[n] = 0.5f * float(e[2]);
          }
          gr = {trilerp(gx, c.fx, c.fy, c.fz), trilerp(gy, c.fx, c.fy, c.fz), trilerp(gz, c.fx, c.fy, c.fz)};
        } else {
          gr = gradient_raw(vx, p.gradient, c, vox);
        }
        for (int a = 0; a < 3; ++a) g[a] = float(gr[a]) * grad_scale[a];
        gmag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      }
      // A constant factor of 1 reads 1 exactly, so it is not looked up.
      const float a_raw =
          grad_opacity_const ? a_value : a_value * FloatTables::lookup(tables.grad_opacity, kGradTable, gmag / gmax_f);
      if (a_raw <= 0) continue;
      const bool opaque = a_raw >= float(p.opaque_threshold);
      if (!composite && !opaque) continue;
      const float t = float(seg.t0 + seg.dt * k);
      const float base[3] = {tables.at(&FloatTables::Entry::r, q), tables.at(&FloatTables::Entry::g, q),
                             tables.at(&FloatTables::Entry::b, q)};
      float col[3] = {base[0], base[1], base[2]};
      if (p.shading) {
        const float pw[3] = {w0[0] + wd[0] * fk, w0[1] + wd[1] * fk, w0[2] + wd[2] * fk};
        float v[3] = {to_eye[0], to_eye[1], to_eye[2]};
        if (perspective) {
          v[0] = eye[0] - pw[0], v[1] = eye[1] - pw[1], v[2] = eye[2] - pw[2];
          const float vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
          if (vv > 0) {
            const float iv = 1.0f / std::sqrt(vv);
            v[0] *= iv, v[1] *= iv, v[2] *= iv;
          }
        }
        shade(g, gmag, pw, v, t, base, tables.at(&FloatTables::Entry::ks, q), col);
      } else {
        apply_cue(t, col);
      }
      if (!composite) {  // first / last opaque
        for (int q = 0; q < 3; ++q) C[q] = col[q];
        A = 1;
        found = true;
        if (p.projection == Projection::kFirstOpaque) break;
        continue;
      }
      // Opacity corrected for the step length, then front-to-back "over".
      const float a = grad_opacity_const
                          ? tables.at(&FloatTables::Entry::a_corrected, q)
                          : (alpha_exp == 1.0f ? a_raw : 1.0f - std::pow(1.0f - std::min(a_raw, 1.0f), alpha_exp));
      const float w = (1.0f - A) * a;
      for (int q = 0; q < 3; ++q) C[q] += w * col[q];
      A += w;
      if (A >= ert) {
        ++st.early_terminated;
        break;
      }
    }
    st.samples += n_samples;
    st.skipped += n_skipped;
    if (p.projection == Projection::kMip) {
      if (found) out[0] = out[1] = out[2] = vmax, out[3] = 1;
      return;
    }
    if (p.projection == Projection::kWeightedSum) {
      const float x = float(std::min(1.0, p.xray_gain * xsum * seg.dt / frame.camera.diagonal()));
      out[0] = out[1] = out[2] = x;
      out[3] = 1;
      return;
    }
    for (int q = 0; q < 3; ++q) out[q] = C[q];
    out[3] = A;
  }
};

}  // namespace

double sample_float(const Volume& vol, Vec3 p) {
  const Voxels vx(vol, vol.data.data());
  const Cell c = locate(float(p.x), float(p.y), float(p.z));
  float v[8];
  fetch8(vx, c, v, false);
  return trilerp(v, c.fx, c.fy, c.fz) * kInv65535;
}

Vec3 gradient_float(const Volume& vol, GradientMode mode, Vec3 p) {
  const Voxels vx(vol, vol.data.data());
  const Cell c = locate(float(p.x), float(p.y), float(p.z));
  float v[8];
  fetch8(vx, c, v, false);
  return gradient_raw(vx, mode, c, v) * (1.0 / 65535.0);
}

namespace {

template <typename T>
Image render_with(const Volume& vol, const RenderParams& p, RenderStats* stats, const T* data, const VolumeAccel& accel,
                  std::chrono::steady_clock::time_point start) {
  const FloatRenderer<T> r(vol, p, data, accel);
  Image img(p.view.width, p.view.height);
  const int threads = resolve_threads(p.threads);
  std::vector<RenderStats> per(static_cast<size_t>(threads));
  parallel_tiles(
      img.width, img.height, 16, threads,
      [&](int t, int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) r.ray(x, y, img.px(x, y), per[size_t(t)]);
      },
      p.progress);
  if (stats) {
    *stats = RenderStats{};
    for (const auto& s : per) stats->add(s);
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

// A uint8 copy when every datapath value is a multiple of 257 (uint8 sources).
bool narrow_to_u8(const Volume& vol, int threads, std::vector<uint8_t>& out) {
  if (vol.source_type != VoxelType::kUInt8) return false;
  out.resize(vol.data.size());
  std::atomic<bool> ok{true};
  const int n = int((vol.data.size() + 65535) / 65536);
  parallel_tiles(n, 1, 1, threads, [&](int, int c0, int, int c1, int) {
    const size_t b = size_t(c0) * 65536, e = std::min(vol.data.size(), size_t(c1) * 65536);
    const uint16_t* src = vol.data.data();
    uint8_t* dst = out.data();
    // u * 257 has u in both bytes: v >> 8 is v / 257 whenever v is a multiple
    // of 257, and the check is one compare (a loop the compiler vectorises).
    uint16_t bad = 0;
    for (size_t i = b; i < e; ++i) {
      const uint16_t v = src[i];
      const uint8_t u = uint8_t(v >> 8);
      dst[i] = u;
      bad |= uint16_t(v ^ uint16_t(u * 257u));
    }
    if (bad) ok = false;
  });
  return ok;
}

}  // namespace

void VolumeAccel::build(const Volume& vol, int threads) {
  volume = &vol;
  voxels = vol.data.size();
  data_ptr = vol.data.data();
  block_min_max(vol, threads, block_lo, block_hi);
  if (!narrow_to_u8(vol, threads, u8)) u8.clear();
  grad4.clear();
}

void VolumeAccel::Int16Buffer::allocate(size_t count) {
  p.reset(new int16_t[count]);  // uninitialised: every entry is written by the build
  n = count;
}

void VolumeAccel::build_gradient_cache(const Volume& vol, int threads) {
  if (u8.empty() || vol.voxel_count() * 4 * sizeof(int16_t) > kGradCacheMaxBytes) return;
  const int nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2];
  const size_t sy = size_t(nx), sz = size_t(nx) * ny;
  grad4.allocate(vol.voxel_count() * 4);
  const uint8_t* d = u8.data();
  int16_t* out = grad4.data();
  const std::vector<uint8_t> zero(size_t(nx), 0);  // the row beyond a face of the volume
  parallel_tiles(nz, 1, 1, threads, [&](int, int k0, int, int k1, int) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < ny; ++j) {
        const uint8_t* r = d + size_t(k) * sz + size_t(j) * sy;
        const uint8_t* ym = j > 0 ? r - sy : zero.data();
        const uint8_t* yp = j + 1 < ny ? r + sy : zero.data();
        const uint8_t* zm = k > 0 ? r - sz : zero.data();
        const uint8_t* zp = k + 1 < nz ? r + sz : zero.data();
        int16_t* e = out + (size_t(k) * sz + size_t(j) * sy) * 4;
        for (int i = 0; i < nx; ++i) {
          const int xm = i > 0 ? r[i - 1] : 0, xp = i + 1 < nx ? r[i + 1] : 0;
          e[4 * i + 0] = int16_t(xp - xm);
          e[4 * i + 1] = int16_t(int(yp[i]) - int(ym[i]));
          e[4 * i + 2] = int16_t(int(zp[i]) - int(zm[i]));
          e[4 * i + 3] = int16_t(r[i]);
        }
      }
  });
}

bool VolumeAccel::matches(const Volume& vol) const {
  return volume == &vol && voxels == vol.data.size() && data_ptr == vol.data.data();
}

Image render_image_order_float(const Volume& vol, const RenderParams& p, RenderStats* stats, VolumeAccel* cache) {
  p.validate();
  const auto start = std::chrono::steady_clock::now();
  VolumeAccel local;
  VolumeAccel& accel = cache ? *cache : local;
  if (!accel.matches(vol)) accel.build(vol, resolve_threads(p.threads));
  // The gradient cache only for a caller that keeps the accelerator across
  // frames: building it (fresh memory, 8 bytes a voxel) costs about what it
  // saves in one frame.
  if (cache && p.gradient_cache && p.needs_gradient() && p.gradient == GradientMode::kCentral4 && accel.grad4.empty())
    accel.build_gradient_cache(vol, resolve_threads(p.threads));
  if (!accel.u8.empty()) return render_with(vol, p, stats, accel.u8.data(), accel, start);
  return render_with(vol, p, stats, vol.data.data(), accel, start);
}

}  // namespace vrw
