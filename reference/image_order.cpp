#include "reference/image_order.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#define VRW_IO_SIMD 1
#else
#define VRW_IO_SIMD 0
#endif

#include "reference/block_range.h"
#include "reference/error.h"
#include "reference/huge_pages.h"
#include "reference/parallel.h"

namespace vrw {

namespace {
// Ray setup divides a lot (two quotients per axis and two more for the first and last
// sample): quotients are made two at a time where there is SSE2 (the same correctly rounded
// results), and a division by a spacing of 1 is not made. With the orthographic direction
// divided once a frame (setup()), a ray's 23 divisions became 7-10: engine 1024^2 unshaded
// 1.00-1.01x at one thread, 1.01-1.09x at two (the gain at two threads varied with the VM's state).
inline void div2(double a, double b, double c, double& qa, double& qb) {
#if VRW_IO_SIMD
  const __m128d q = _mm_div_pd(_mm_setr_pd(a, b), _mm_set1_pd(c));
  qa = _mm_cvtsd_f64(q);
  qb = _mm_cvtsd_f64(_mm_unpackhi_pd(q, q));
#else
  qa = a / c;
  qb = b / c;
#endif
}
inline double div_spacing(double x, double s) { return s == 1.0 ? x : x / s; }  // x / 1 is x, bit for bit
Vec3 to_index(const Volume& vol, const Vec3& w) {
  return {div_spacing(w.x, vol.spacing[0]), div_spacing(w.y, vol.spacing[1]), div_spacing(w.z, vol.spacing[2])};
}
}  // namespace

RaySegment setup_ray(const Volume& vol, const Ray& ray, double step_world) {
  // Index-space origin and direction; t stays the world distance.
  return setup_ray_index(vol, to_index(vol, ray.origin), to_index(vol, ray.direction), step_world);
}

RaySegment setup_ray_index(const Volume& vol, const Vec3& o, const Vec3& d, double step_world) {
  RaySegment seg;
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double hi = vol.dims[a] - 1;
    if (d[a] == 0) {
      if (o[a] < 0 || o[a] > hi) return seg;
      continue;
    }
    double t1, t2;
    div2(0 - o[a], hi - o[a], d[a], t1, t2);
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  t_near = std::max(t_near, 0.0);
  if (!(t_near <= t_far)) return seg;
  double q0, q1;
  div2(t_near, t_far, step_world, q0, q1);
  const double k0 = std::ceil(q0), k1 = std::floor(q1);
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
// would composite with alpha exactly 0, so it is skipped. Five levels: 4^3
// cells, 8^3, 16^3, 32^3 and 64^3 (each empty when its eight children are), so
// large empty regions cost a few jumps per ray. (Levels a factor 4 apart, 4^3,
// 16^3 and 64^3, fitted the empty space near content less closely: 3-4 % more
// instructions and 1-5 % more time a frame on bonsai and engine.) Either way the
// samples leapt over are those whose 4^3 block is empty (the counters agree).
struct BlockRange {
  static constexpr int kLevels = 5;
  static constexpr int kShift = kBlockShift;
  static constexpr int kShifts[kLevels] = {kBlockShift, kBlockShift + 1, kBlockShift + 2, kBlockShift + 3,
                                           kBlockShift + 4};
  int bx = 0, by = 0, bz = 0;
  const std::vector<int8_t>& level;  // per 4^3 block: the largest empty level holding it, or -1
  // Emptiness for this frame's transfer function, at every level, kept in `table`
  // (VolumeAccel::leap): the last frame's table is read as it is when it was made for the
  // same transparent values, and made again otherwise.
  BlockRange(const Volume& vol, const FloatTables& t, const std::vector<uint16_t>& blo,
             const std::vector<uint16_t>& bhi, VolumeAccel::LeapTable& table)
      : bx(block_count(vol.dims[0])), by(block_count(vol.dims[1])), bz(block_count(vol.dims[2])), level(table.level) {
    if (table.level.size() == blo.size() && table.ranges == t.ranges) return;
    int n[kLevels][3] = {{bx, by, bz}};   // blocks per axis at each level
    std::vector<uint8_t> empty[kLevels];  // 1: every cell of the block is transparent
    empty[0].resize(blo.size());
    for (size_t b = 0; b < blo.size(); ++b) empty[0][b] = t.transparent(blo[b] / 65535.0f, bhi[b] / 65535.0f);
    for (int l = 1; l < kLevels; ++l) {
      for (int a = 0; a < 3; ++a) n[l][a] = (n[l - 1][a] + 1) / 2;
      empty[l].assign(size_t(n[l][0]) * n[l][1] * n[l][2], 1);
      for (int c = 0; c < n[l - 1][2]; ++c)
        for (int b = 0; b < n[l - 1][1]; ++b)
          for (int a = 0; a < n[l - 1][0]; ++a)
            if (!empty[l - 1][(size_t(c) * n[l - 1][1] + b) * n[l - 1][0] + a])
              empty[l][(size_t(c / 2) * n[l][1] + b / 2) * n[l][0] + a / 2] = 0;
    }
    table.level.resize(empty[0].size());
    for (int c = 0; c < bz; ++c)
      for (int b = 0; b < by; ++b)
        for (int a = 0; a < bx; ++a) {
          int8_t lv = -1;
          for (int l = kLevels - 1; l >= 0 && lv < 0; --l) {
            const int s = l;  // level l's block holds 2^l blocks of 4^3 per axis
            if (empty[l][(size_t(c >> s) * n[l][1] + (b >> s)) * n[l][0] + (a >> s)]) lv = int8_t(l);
          }
          table.level[(size_t(c) * by + b) * bx + a] = lv;
        }
    table.ranges = t.ranges;
  }
  bool in_blocks(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && (i >> kShift) < bx && (j >> kShift) < by && (k >> kShift) < bz;
  }
  // The level (0: 4^3 ... 4: 64^3) of the largest empty block holding
  // cell (i,j,k), or -1. Cells outside the volume (partially outside samples)
  // are never skipped.
  int empty_level(int i, int j, int k) const { return in_blocks(i, j, k) ? level_inside(i, j, k) : -1; }
  // empty_level() for a cell in the blocks: one read.
  int level_inside(int i, int j, int k) const {
    return level[(size_t(k >> kShift) * by + (j >> kShift)) * bx + (i >> kShift)];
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

// Interpolation for one sample (V = float) or four lanes (V = f4, below): the
// same operations either way.
template <typename V>
inline V lerp(V a, V b, V w) {
  return a + (b - a) * w;
}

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

template <typename V>
inline V trilerp(const V v[8], V fx, V fy, V fz) {
  const V a = lerp(v[0], v[1], fx), b = lerp(v[2], v[3], fx), c = lerp(v[4], v[5], fx), d = lerp(v[6], v[7], fx);
  return lerp(lerp(a, b, fy), lerp(c, d, fy), fz);
}

#if VRW_IO_SIMD
// Four lanes of the float path (SSE2, the x86-64 baseline): each operation is
// the scalar one in every lane, with the same IEEE rounding.
using f4 = __m128;
using i4 = __m128i;
inline f4 splat(float x) { return _mm_set1_ps(x); }
inline f4 select4(f4 mask, f4 a, f4 b) { return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b)); }
#endif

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
  bool corrected;                 // composite_over's opacity needs no correction (decided once a frame)
  float ert_f;                    // p.ert_threshold in the float compositing compares with
  bool grad_opacity_const;        // gradient factor is 1: opacity depends on the value only, use the corrected table
  std::vector<float> spec_table;  // x^n over [0,1], kSpec+2 entries, read with interpolation
  static constexpr int kSpec = 4096;
  bool leap;
  // The gradient cache (VolumeAccel::grad3) when this frame reads it, and the
  // offsets of a cell's 8 corners in it.
  const float* gcache = nullptr;
  ptrdiff_t gcorner[8] = {};
  ptrdiff_t vcorner[8] = {};  // offsets of a cell's 8 corners in the voxels
  bool simd = false;          // composite rays take run4() inside the volume
#if VRW_IO_SIMD
  i4 block_stride02, block_stride13;  // lanes 0, 2 and 1 of a 4^3 block's (1, bx, bx*by) index strides
#endif
  bool need_gradient = false;  // p.needs_gradient()
  // The frame configurations walk() is compiled for on their own, so that
  // run4's per-frame choices fold away: kValueOnly (no gradient, a constant
  // gradient factor of 1: the unshaded default), kCachedGradient (the
  // gradient cache read; shading and the rest as the frame says), kAnyKind.
  enum Kind { kAnyKind, kValueOnly, kCachedGradient };
  Kind kind = kAnyKind;
  // Pixels whose rays can reach the volume: [u_lo, u_hi) x [v_lo, v_hi); the
  // others stay 0 without a ray (ray() would find an empty segment).
  int u_lo = 0, u_hi = 0, v_lo = 0, v_hi = 0;

  FloatRenderer(const Volume& v, const RenderParams& prm, const T* data, const VolumeAccel& accel)
      : vol(v),
        p(prm),
        frame(v, prm),
        tables(prm.tf),
        blocks(v, tables, accel.block_lo, accel.block_hi, accel.leap),
        vx(v, data) {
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
    corrected = grad_opacity_const || alpha_exp == 1.0f;
    ert_f = float(p.ert_threshold);
    spec_table.resize(kSpec + 2);
    for (int i = 0; i <= kSpec; ++i) spec_table[size_t(i)] = float(std::pow(double(i) / kSpec, p.specular_power));
    spec_table[kSpec + 1] = spec_table[kSpec];
    leap = p.space_leaping && (p.projection == Projection::kComposite || p.projection == Projection::kFirstOpaque ||
                               p.projection == Projection::kLastOpaque);
    for (int n = 0; n < 8; ++n)
      vcorner[n] = ptrdiff_t(n & 1) + ptrdiff_t((n >> 1) & 1) * ptrdiff_t(vx.sy) + ptrdiff_t(n >> 2) * ptrdiff_t(vx.sz);
    simd = VRW_IO_SIMD && p.four_lanes && p.projection == Projection::kComposite;
#if VRW_IO_SIMD
    block_stride02 = _mm_setr_epi32(1, 0, blocks.bx * blocks.by, 0);
    block_stride13 = _mm_setr_epi32(blocks.bx, 0, 0, 0);
#endif
    need_gradient = p.needs_gradient();
    hit_rect();
    ortho = !frame.camera.perspective();
    if (ortho) {
      const Ray ray = frame.camera.ray(0, 0);
      ortho_d = to_index(vol, ray.direction);
      ortho_dir.seg.dp = ortho_d * frame.step_world;  // as setup_ray_index sets seg.dp
      set_direction(ray, ortho_dir);
    }
    if (std::is_same<T, uint8_t>::value && p.gradient_cache && !accel.grad3.empty() &&
        p.gradient == GradientMode::kCentral4) {
      gcache = accel.grad3.data();
      for (int n = 0; n < 8; ++n)
        gcorner[n] =
            3 * (ptrdiff_t(n & 1) + ptrdiff_t((n >> 1) & 1) * ptrdiff_t(vx.sy) + ptrdiff_t(n >> 2) * ptrdiff_t(vx.sz));
    }
    kind = !need_gradient && grad_opacity_const ? kValueOnly : (gcache && need_gradient ? kCachedGradient : kAnyKind);
  }

  // Orthographic: the bounding rectangle of the volume box's corners on the
  // image plane, two pixels wider on every side than rounding could need;
  // perspective: every pixel.
  void hit_rect() {
    const Camera& cam = frame.camera;
    u_hi = cam.width(), v_hi = cam.height();
    if (cam.perspective()) return;
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int n = 0; n < 8; ++n) {
      Vec3 c;
      for (int a = 0; a < 3; ++a) c[a] = (n >> a & 1) ? (vol.dims[a] - 1) * vol.spacing[a] : 0.0;
      const double uv[2] = {dot(c - cam.eye(), cam.right()) / cam.pixel_size() + cam.width() / 2.0 - 0.5,
                            dot(c - cam.eye(), cam.down()) / cam.pixel_size() + cam.height() / 2.0 - 0.5};
      for (int i = 0; i < 2; ++i) lo[i] = std::min(lo[i], uv[i]), hi[i] = std::max(hi[i], uv[i]);
    }
    auto clamp = [](double x, int n) { return int(std::min(std::max(x, 0.0), double(n))); };
    u_lo = clamp(std::floor(lo[0]) - 2, cam.width()), u_hi = clamp(std::ceil(hi[0]) + 3, cam.width());
    v_lo = clamp(std::floor(lo[1]) - 2, cam.height()), v_hi = clamp(std::ceil(hi[1]) + 3, cam.height());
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
    const float cue = cue_factor(t);
    for (int k = 0; k < 3; ++k) c[k] *= cue;
  }
  float cue_factor(float t) const {
    float d = float((t - frame.cue_t_front) / (frame.cue_t_back - frame.cue_t_front));
    d = std::min(std::max(d, 0.0f), 1.0f);
    return 1.0f - float(p.depth_cue) * d;
  }

  // One ray's constants: the segment, float positions of its samples, and
  // the vectors shading needs.
  struct RayCtx {
    RaySegment seg;
    bool perspective;
    // World position of sample k is w0 + wd * k; to_eye the unit vector to the
    // viewer (parallel projection), eye the eye point (perspective).
    float w0[3], wd[3], to_eye[3], eye[3];
    // Positions in float (p0 + k*dp, not accumulated): cheap and exact enough
    // (k*dp < 2^12 voxels keeps 2^-11 voxel resolution or better).
    float p0[3], dp[3];
    double inv_dp[3];
    int dir[3];  // sign of dp per axis
#if VRW_IO_SIMD
    // For leap_inside: p0 and dp as (x, y, z, 0); per axis pair (x, y), (z, 0)
    // the segment's p0, inv_dp and 0 (1e30 on an axis the ray never crosses).
    f4 p0v, dpv;
    __m128d sp0[2], sinv[2], sbias[2];
    // No per-lane copies (run4 splats p0, dp... as it goes): a tile's planned rays keep their
    // RayCtx from planning to sampling, and at 720 bytes each the tile's 256 took 184 KiB,
    // which missed L1 on every write and read (14 lines a ray on unshaded engine 1024^2).
    i4 ahead;        // (x, y, z, 0): -1 on the axes dp goes up, else 0
    double count_d;  // seg.count
#endif
    Cell locate_k(int k) const {
      const float fk = float(k);
      return locate(p0[0] + dp[0] * fk, p0[1] + dp[1] * fk, p0[2] + dp[2] * fk);
    }
  };
  // Orthographic: the rays' one direction in index space and its RayCtx fields (see setup()).
  bool ortho = false;
  Vec3 ortho_d;
  RayCtx ortho_dir;
  // Up to four samples for run4: their indices, and how many samples leaps
  // skipped before each (counted from the group's start).
  struct Lanes {
    alignas(16) int k[4];
    alignas(16) long long skipped_upto[4];  // skipped since the first lane's turn, up to this lane's
    int n = 0;
#if VRW_IO_SIMD
    // Samples k0 .. k0+3, the same skip count before each: whole vectors.
    void four_from(int k0, long long skipped) {
      _mm_store_si128(reinterpret_cast<i4*>(k), _mm_add_epi32(_mm_set1_epi32(k0), _mm_setr_epi32(0, 1, 2, 3)));
      const i4 s = _mm_set1_epi64x(skipped);
      _mm_store_si128(reinterpret_cast<i4*>(skipped_upto), s);
      _mm_store_si128(reinterpret_cast<i4*>(skipped_upto + 2), s);
      n = 4;
    }
    // Unused lanes repeat the last sample (safe reads, never composited).
    void pad() {
      for (int l = n; l < 4; ++l) k[l] = k[n - 1];
    }
#endif
  };
  // What a ray has gathered so far.
  struct RayAcc {
    float C[3] = {0, 0, 0}, A = 0, vmax = 0;
    double xsum = 0;
    bool found = false;
    long long samples = 0, skipped = 0;
  };

  // The first sample at or after the ray leaves the level-sh block of cell c.
  static int block_exit(const RayCtx& r, const Cell& c, int sh, int k) {
    const int cell[3] = {c.i, c.j, c.k};
    double k_exit = 1e30;
    for (int a = 0; a < 3; ++a) {
      if (!r.dir[a]) continue;
      const double lo = (cell[a] >> sh) << sh, face = r.dir[a] > 0 ? lo + (1 << sh) : lo;
      k_exit = std::min(k_exit, (face - r.seg.p0[a]) * r.inv_dp[a]);
    }
    return std::max(k + 1, ceil_nonneg(std::min(k_exit, double(r.seg.count))));
  }

  // Sample k (cell c) of the ray, one at a time: every projection, every
  // gradient source, cells on the volume's faces. True when the ray stops.
  bool sample(const RayCtx& r, int k, const Cell& c, RayAcc& acc, RenderStats& st) const {
    const bool composite = p.projection == Projection::kComposite;
    const float fk = float(k);
    ++acc.samples;
    float vox[8];
    const bool in0 = vx.inside(c.i, c.j, c.k, 0);
    const float* gq = nullptr;
    if (gcache && need_gradient && in0)
      gq = gcache + 3 * (ptrdiff_t(c.k) * ptrdiff_t(vx.sz) + ptrdiff_t(c.j) * ptrdiff_t(vx.sy) + c.i);
    fetch8(vx, c, vox, in0);
    const float s = trilerp(vox, c.fx, c.fy, c.fz) * vx.scale;
    if (p.projection == Projection::kMip) {
      acc.vmax = std::max(acc.vmax, s);
      acc.found = true;
      return false;
    }
    if (p.projection == Projection::kWeightedSum) {
      acc.xsum += s;
      return false;
    }
    const FloatTables::Index q = FloatTables::index(kTable, s);
    const float a_value = tables.at(&FloatTables::Entry::a, q);
    if (a_value <= 0) return false;
    float g[3] = {0, 0, 0};
    float gmag = 0;
    if (need_gradient) {
      Vec3 gr;
      if (gq) {
        // gradient_raw's central differences, read from the cache: the same
        // halved differences, interpolated in the same order.
        float gx[8], gy[8], gz[8];
        for (int n = 0; n < 8; ++n) {
          const float* e = gq + gcorner[n];
          gx[n] = e[0];
          gy[n] = e[1];
          gz[n] = e[2];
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
    if (a_raw <= 0) return false;
    const bool opaque = a_raw >= float(p.opaque_threshold);
    if (!composite && !opaque) return false;
    const float base[3] = {tables.at(&FloatTables::Entry::r, q), tables.at(&FloatTables::Entry::g, q),
                           tables.at(&FloatTables::Entry::b, q)};
    float col[3] = {base[0], base[1], base[2]};
    if (p.shading) {
      const float pw[3] = {r.w0[0] + r.wd[0] * fk, r.w0[1] + r.wd[1] * fk, r.w0[2] + r.wd[2] * fk};
      float v[3] = {r.to_eye[0], r.to_eye[1], r.to_eye[2]};
      if (r.perspective) {
        v[0] = r.eye[0] - pw[0], v[1] = r.eye[1] - pw[1], v[2] = r.eye[2] - pw[2];
        const float vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if (vv > 0) {
          const float iv = 1.0f / std::sqrt(vv);
          v[0] *= iv, v[1] *= iv, v[2] *= iv;
        }
      }
      shade(g, gmag, pw, v, sample_t(r, k), base, tables.at(&FloatTables::Entry::ks, q), col);
    } else {
      apply_cue(sample_t(r, k), col);
    }
    if (!composite) {  // first / last opaque
      for (int n = 0; n < 3; ++n) acc.C[n] = col[n];
      acc.A = 1;
      acc.found = true;
      return p.projection == Projection::kFirstOpaque;
    }
    return composite_over(acc, col, grad_opacity_const ? tables.at(&FloatTables::Entry::a_corrected, q) : a_raw, st);
  }
  static float sample_t(const RayCtx& r, int k) { return float(r.seg.t0 + r.seg.dt * k); }
  // Opacity corrected for the step length (a_or_corrected is already corrected
  // when the gradient factor is constant), then front-to-back "over". True at
  // early ray termination.
  bool composite_over(RayAcc& acc, const float col[3], float a_or_corrected, RenderStats& st) const {
    const float w = over_weight(acc.A, a_or_corrected);
    for (int n = 0; n < 3; ++n) acc.C[n] += w * col[n];
    acc.A += w;
    return terminated(acc.A, st);
  }
  // composite_over()'s weight of a sample behind opacity A, and its ERT test.
  float over_weight(float A, float a_or_corrected) const {
    const float a = corrected ? a_or_corrected : 1.0f - std::pow(1.0f - std::min(a_or_corrected, 1.0f), alpha_exp);
    return (1.0f - A) * a;
  }
  bool terminated(float A, RenderStats& st) const {
    if (A < ert_f) return false;
    ++st.early_terminated;
    return true;
  }

#if VRW_IO_SIMD
  // Up to four samples of a composite ray whose cells lie inside the volume
  // (no bounds checks), at once: position, cell, the eight voxels (and
  // the cached gradients), tri-linear interpolation, classification and
  // shading run in the four lanes of SSE2 registers; the lanes are then
  // composited one by one in sample order, so early termination and every
  // accumulator see exactly the scalar sequence. Each lane computes the same
  // IEEE operations in the same order as sample() (no fused multiply-add on
  // this ISA), so the image is the same bit for bit. True when the ray stops.
  template <Kind K>
  __attribute__((always_inline)) bool run4(const RayCtx& r, const Lanes& q4, RayAcc& acc, RenderStats& st) const {
    // The frame's choices, constants in kValueOnly and kCachedGradient.
    const bool need_gradient = K == kCachedGradient || (K == kAnyKind && this->need_gradient);
    const bool cached = K == kCachedGradient || (K == kAnyKind && gcache && need_gradient);
    const bool central4 = K == kAnyKind && !cached && need_gradient && p.gradient == GradientMode::kCentral4;
    const bool grad_opacity_const = K == kValueOnly || this->grad_opacity_const;
    const bool shading = K != kValueOnly && p.shading;
    const bool cue = p.depth_cue > 0;
    const int lanes = q4.n;
    const int* kq = q4.k;  // all four set (Lanes::pad)
    const f4 fk = _mm_cvtepi32_ps(_mm_load_si128(reinterpret_cast<const i4*>(kq)));
    const f4 x = splat(r.p0[0]) + splat(r.dp[0]) * fk;
    const f4 y = splat(r.p0[1]) + splat(r.dp[1]) * fk;
    const f4 z = splat(r.p0[2]) + splat(r.dp[2]) * fk;
    const i4 one = _mm_set1_epi32(1);
    const i4 ci = _mm_sub_epi32(_mm_cvttps_epi32(x + splat(1.0f)), one);  // floor_above_minus1
    const i4 cj = _mm_sub_epi32(_mm_cvttps_epi32(y + splat(1.0f)), one);
    const i4 ck = _mm_sub_epi32(_mm_cvttps_epi32(z + splat(1.0f)), one);
    const f4 fx = x - _mm_cvtepi32_ps(ci), fy = y - _mm_cvtepi32_ps(cj), fz = z - _mm_cvtepi32_ps(ck);
    alignas(16) int li[4], lj[4], lk[4];
    _mm_store_si128(reinterpret_cast<i4*>(li), ci);
    _mm_store_si128(reinterpret_cast<i4*>(lj), cj);
    _mm_store_si128(reinterpret_cast<i4*>(lk), ck);
    // k*sz + j*sy + i in 64 bits, two lanes at a time (the indices are not
    // negative inside the volume).
    ptrdiff_t off[4];
    {
      const i4 sz = _mm_set1_epi32(int(vx.sz)), sy = _mm_set1_epi32(int(vx.sy));
      const i4 even = _mm_set_epi32(0, -1, 0, -1);
      const i4 o02 =
          _mm_add_epi64(_mm_add_epi64(_mm_mul_epu32(ck, sz), _mm_mul_epu32(cj, sy)), _mm_and_si128(ci, even));
      const i4 o13 = _mm_add_epi64(
          _mm_add_epi64(_mm_mul_epu32(_mm_srli_epi64(ck, 32), sz), _mm_mul_epu32(_mm_srli_epi64(cj, 32), sy)),
          _mm_srli_epi64(ci, 32));
      off[0] = _mm_cvtsi128_si64(o02);
      off[2] = _mm_cvtsi128_si64(_mm_unpackhi_epi64(o02, o02));
      off[1] = _mm_cvtsi128_si64(o13);
      off[3] = _mm_cvtsi128_si64(_mm_unpackhi_epi64(o13, o13));
    }
    f4 vox[8], value;
    f4 gxc[8], gyc[8], gzc[8];  // central4 on the fly: each corner's halved differences
    // The value from the voxels, also when the gradient comes from the cache (which holds
    // only the gradient): a group whose samples are all transparent then never reads the
    // cache (12 bytes a voxel, far beyond the caches: its loads and their interpolation were
    // a quarter of a shaded frame's sampling).
    {
      // Voxels o and o+1 (neighbours in x) of every lane, one load per lane.
      using Pair = typename std::conditional<sizeof(T) == 1, uint16_t, uint32_t>::type;
      const i4 low = _mm_set1_epi32(int(T(~T(0))));
      auto pair = [&](ptrdiff_t o, f4& a, f4& b) {
        Pair w[4];
        for (int l = 0; l < 4; ++l) std::memcpy(&w[l], vx.d + off[l] + o, sizeof(Pair));
        // 8-bit voxels: each lane's pair straight into its low word (pinsrw
        // from memory), the other words zero; the same integers as setr below.
        const i4 both =
            sizeof(T) == 1
                ? _mm_insert_epi16(
                      _mm_insert_epi16(_mm_insert_epi16(_mm_cvtsi32_si128(int(w[0])), int(w[1]), 2), int(w[2]), 4),
                      int(w[3]), 6)
                : _mm_setr_epi32(int(w[0]), int(w[1]), int(w[2]), int(w[3]));
        a = _mm_cvtepi32_ps(_mm_and_si128(both, low));  // little-endian: the lower x first
        b = _mm_cvtepi32_ps(_mm_srli_epi32(both, 8 * int(sizeof(T))));
      };
      if (central4) {
        // gradient_raw's central differences of the 8 corners from the 4^3
        // voxels around the cell (inside the volume by one voxel here):
        // the same voxels, differences, halvings and interpolation.
        const ptrdiff_t sy = ptrdiff_t(vx.sy), sz = ptrdiff_t(vx.sz);
        const f4 half = splat(0.5f);
        for (int m = 0; m < 4; ++m) {  // the corner row (y, z) = (m & 1, m >> 1), x = -1 .. 2
          f4 xm, x2;
          pair(vcorner[2 * m] - 1, xm, vox[2 * m]);
          pair(vcorner[2 * m] + 1, vox[2 * m + 1], x2);
          gxc[2 * m] = half * (vox[2 * m + 1] - xm);
          gxc[2 * m + 1] = half * (x2 - vox[2 * m]);
        }
        // Along axis d (stride s_d, corner bit b_d): the voxels at -1 and +2
        // beside the cell's two layers, for both layers w of the other axis e.
        auto differences = [&](ptrdiff_t s_d, int b_d, ptrdiff_t s_e, int b_e, f4* g) {
          for (int w = 0; w < 2; ++w) {
            f4 m0, m1, p0, p1;
            pair(-s_d + w * s_e, m0, m1);
            pair(2 * s_d + w * s_e, p0, p1);
            const int n = w * b_e;  // corner (0, 0) of this layer
            g[n] = half * (vox[n + b_d] - m0), g[n + 1] = half * (vox[n + b_d + 1] - m1);
            g[n + b_d] = half * (p0 - vox[n]), g[n + b_d + 1] = half * (p1 - vox[n + 1]);
          }
        };
        differences(sy, 2, sz, 4, gyc);
        differences(sz, 4, sy, 2, gzc);
      } else {
        for (int m = 0; m < 4; ++m) pair(vcorner[2 * m], vox[2 * m], vox[2 * m + 1]);
      }
      value = trilerp(vox, fx, fy, fz);
    }
    const f4 s = value * splat(vx.scale);
    // FloatTables::index, lane by lane.
    const f4 xs = _mm_min_ps(splat(1.0f), _mm_max_ps(splat(0.0f), s)) * splat(float(kTable));
    const i4 qi = _mm_cvttps_epi32(xs);
    const f4 qf = xs - _mm_cvtepi32_ps(qi);
    alignas(16) int q[4];
    _mm_store_si128(reinterpret_cast<i4*>(q), qi);
    const FloatTables::Entry* e0[4] = {&tables.cls[size_t(q[0])], &tables.cls[size_t(q[1])], &tables.cls[size_t(q[2])],
                                       &tables.cls[size_t(q[3])]};
    // Both entries of every lane, (a, r, g, b) transposed to a register each.
    f4 lo[4], hi[4];
    for (int l = 0; l < 4; ++l) {
      lo[l] = _mm_loadu_ps(&e0[l][0].a);
      hi[l] = _mm_loadu_ps(&e0[l][1].a);
    }
    _MM_TRANSPOSE4_PS(lo[0], lo[1], lo[2], lo[3]);
    _MM_TRANSPOSE4_PS(hi[0], hi[1], hi[2], hi[3]);
    // ks (m = 0) or a_corrected (m = 1) of every lane, interpolated.
    auto ks_or_corrected = [&](int m) {
      auto two = [&](int l0, int e) {
        const f4 z = _mm_setzero_ps();
        return _mm_loadh_pi(_mm_loadl_pi(z, reinterpret_cast<const __m64*>(&e0[l0][e].ks)),
                            reinterpret_cast<const __m64*>(&e0[l0 + 1][e].ks));
      };
      const f4 l01 = two(0, 0), l23 = two(2, 0), h01 = two(0, 1), h23 = two(2, 1);
      const f4 a = m == 0 ? _mm_shuffle_ps(l01, l23, _MM_SHUFFLE(2, 0, 2, 0))
                          : _mm_shuffle_ps(l01, l23, _MM_SHUFFLE(3, 1, 3, 1));
      const f4 b = m == 0 ? _mm_shuffle_ps(h01, h23, _MM_SHUFFLE(2, 0, 2, 0))
                          : _mm_shuffle_ps(h01, h23, _MM_SHUFFLE(3, 1, 3, 1));
      return a + (b - a) * qf;
    };
    const f4 a_value = lo[0] + (hi[0] - lo[0]) * qf;
    alignas(16) float av[4];
    _mm_store_ps(av, a_value);
    if (!(_mm_movemask_ps(_mm_cmpgt_ps(a_value, splat(0.0f))) & ((1 << lanes) - 1))) {
      acc.skipped += q4.skipped_upto[lanes - 1];
      acc.samples += lanes;  // every sample transparent
      return false;
    }
    f4 g0 = splat(0.0f), g1 = g0, g2 = g0, gmag = g0;
    if (need_gradient) {
      f4 gr[3];
      if (cached) {
        // Each lane's eight cache entries (dx/2, dy/2, dz/2, and the next voxel's dx/2,
        // unused) interpolated at once, then transposed to a register per quantity.
        alignas(16) float fxl[4], fyl[4], fzl[4];
        _mm_store_ps(fxl, fx), _mm_store_ps(fyl, fy), _mm_store_ps(fzl, fz);
        f4 e[4];
        for (int l = 0; l < 4; ++l) {
          const float* b = gcache + 3 * off[l];
          f4 c[8];
          for (int n = 0; n < 8; ++n) c[n] = _mm_loadu_ps(b + gcorner[n]);
          e[l] = trilerp(c, splat(fxl[l]), splat(fyl[l]), splat(fzl[l]));
        }
        _MM_TRANSPOSE4_PS(e[0], e[1], e[2], e[3]);
        gr[0] = e[0], gr[1] = e[1], gr[2] = e[2];
      } else if (central4) {
        gr[0] = trilerp(gxc, fx, fy, fz);
        gr[1] = trilerp(gyc, fx, fy, fz);
        gr[2] = trilerp(gzc, fx, fy, fz);
      } else if (p.gradient == GradientMode::kFast) {
        // gradient_raw's derivative of the tri-linear interpolant.
        const f4* v = vox;
        gr[0] = lerp(lerp(v[1] - v[0], v[3] - v[2], fy), lerp(v[5] - v[4], v[7] - v[6], fy), fz);
        gr[1] = lerp(lerp(v[2] - v[0], v[3] - v[1], fx), lerp(v[6] - v[4], v[7] - v[5], fx), fz);
        gr[2] = lerp(lerp(v[4] - v[0], v[5] - v[1], fx), lerp(v[6] - v[2], v[7] - v[3], fx), fy);
      } else {
        alignas(16) float vl[8][4], fxl[4], fyl[4], fzl[4], gl[3][4] = {};
        for (int n = 0; n < 8; ++n) _mm_store_ps(vl[n], vox[n]);
        _mm_store_ps(fxl, fx), _mm_store_ps(fyl, fy), _mm_store_ps(fzl, fz);
        for (int l = 0; l < lanes; ++l) {
          if (!(av[l] > 0)) continue;
          const float v8[8] = {vl[0][l], vl[1][l], vl[2][l], vl[3][l], vl[4][l], vl[5][l], vl[6][l], vl[7][l]};
          const Vec3 g = gradient_raw(vx, p.gradient, Cell{li[l], lj[l], lk[l], fxl[l], fyl[l], fzl[l]}, v8);
          for (int a = 0; a < 3; ++a) gl[a][l] = float(g[a]);
        }
        for (int a = 0; a < 3; ++a) gr[a] = _mm_load_ps(gl[a]);
      }
      g0 = gr[0] * splat(grad_scale[0]);
      g1 = gr[1] * splat(grad_scale[1]);
      g2 = gr[2] * splat(grad_scale[2]);
      gmag = _mm_sqrt_ps(g0 * g0 + g1 * g1 + g2 * g2);
    }
    const f4 a_raw =
        grad_opacity_const ? a_value : a_value * lookup4(tables.grad_opacity, kGradTable, gmag / splat(gmax_f));
    f4 cr = lo[1] + (hi[1] - lo[1]) * qf, cg = lo[2] + (hi[2] - lo[2]) * qf, cb = lo[3] + (hi[3] - lo[3]) * qf;
    if (shading) {
      const f4 pw[3] = {splat(r.w0[0]) + splat(r.wd[0]) * fk, splat(r.w0[1]) + splat(r.wd[1]) * fk,
                        splat(r.w0[2]) + splat(r.wd[2]) * fk};
      f4 v[3] = {splat(r.to_eye[0]), splat(r.to_eye[1]), splat(r.to_eye[2])};
      if (r.perspective) {
        for (int a = 0; a < 3; ++a) v[a] = splat(r.eye[a]) - pw[a];
        normalise_if_nonzero(v);
      }
      shade4(g0, g1, g2, gmag, pw, v, ks_or_corrected(0), cr, cg, cb);
    }
    if (cue) {  // apply_cue, each lane's factor times its colour
      alignas(16) float f[4];
      for (int l = 0; l < 4; ++l) f[l] = cue_factor(sample_t(r, kq[l]));
      const f4 cf = _mm_load_ps(f);
      cr = cr * cf, cg = cg * cf, cb = cb * cf;
    }
    // The lanes sample() would composite: a_value > 0 and a_raw > 0.
    const f4 live4 = _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(a_value, splat(0.0f)), _mm_cmpgt_ps(a_raw, splat(0.0f))),
                                _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_set1_epi32(lanes), _mm_setr_epi32(0, 1, 2, 3))));
    alignas(16) float ac[4];
    _mm_store_ps(ac, _mm_and_ps(live4, grad_opacity_const ? ks_or_corrected(1) : a_raw));
    // composite_over() lane by lane, each lane's (r, g, b, 0) one register:
    // C[n] += w * col[n] in three lanes at once, the same float operations.
    f4 col[4] = {cr, cg, cb, _mm_setzero_ps()};
    _MM_TRANSPOSE4_PS(col[0], col[1], col[2], col[3]);
    f4 C = _mm_setr_ps(acc.C[0], acc.C[1], acc.C[2], 0.0f);
    float A = acc.A;
    const auto keep = [&] {
      alignas(16) float c4[4];
      _mm_store_ps(c4, C);
      std::copy(c4, c4 + 3, acc.C);
      acc.A = A;
    };
    // Every lane in turn, without a branch on which are live (the live count was the group's
    // most mispredicted branch): a lane that is not live has weight +0 (ac is 0 there and
    // 1 - A > 0), so C + 0 * col and A + 0 leave C and A exactly as skipping it does (col is
    // finite: table colours, shaded ones clamped by min), and A, unchanged, cannot newly
    // terminate. Uncorrected opacities take over_weight's pow, for live lanes only.
    for (int l = 0; l < 4; ++l) {
      const float w = corrected ? (1.0f - A) * ac[l] : (ac[l] > 0 ? over_weight(A, ac[l]) : 0.0f);
      C = C + splat(w) * col[l];
      A += w;
      if (terminated(A, st)) {
        keep();
        acc.samples += l + 1;
        acc.skipped += q4.skipped_upto[l];
        return true;
      }
    }
    keep();
    acc.samples += lanes;
    acc.skipped += q4.skipped_upto[lanes - 1];
    return false;
  }
  // shade(), lane by lane: base colour (r, g, b) in, shaded colour out.
  __attribute__((always_inline)) void shade4(f4 g0, f4 g1, f4 g2, f4 gmag, const f4 pw[3], const f4 v[3], f4 ks, f4& r,
                                             f4& g, f4& b) const {
    const f4 zero = splat(0.0f);
    const f4 lit = _mm_cmpgt_ps(gmag, zero);
    const f4 inv = splat(1.0f) / gmag;
    f4 n[3] = {-g0 * inv, -g1 * inv, -g2 * inv};
    const f4 flip = _mm_cmplt_ps(n[0] * v[0] + n[1] * v[1] + n[2] * v[2], zero);  // two-sided
    for (int a = 0; a < 3; ++a) n[a] = select4(flip, -n[a], n[a]);
    f4 diff = zero, spec = zero;
    for (const LightF& lt : lights_f) {
      f4 L[3] = {splat(lt.pos[0]) - pw[0], splat(lt.pos[1]) - pw[1], splat(lt.pos[2]) - pw[2]};
      normalise_if_nonzero(L);
      f4 H[3] = {L[0] + v[0], L[1] + v[1], L[2] + v[2]};
      normalise_if_nonzero(H);
      const f4 I = splat(lt.intensity);
      diff = diff + I * _mm_max_ps(n[0] * L[0] + n[1] * L[1] + n[2] * L[2], zero);
      spec = spec + I * lookup4(spec_table, kSpec, n[0] * H[0] + n[1] * H[1] + n[2] * H[2]);
    }
    diff = select4(lit, diff, splat(1.0f));  // no gradient: fully lit, no highlight
    spec = select4(lit, spec, zero);
    const f4 f = splat(ambient_f) + splat(diffuse_f) * diff, one = splat(1.0f);
    r = _mm_min_ps(r * f + ks * spec, one);
    g = _mm_min_ps(g * f + ks * spec, one);
    b = _mm_min_ps(b * f + ks * spec, one);
  }
  // v *= 1/sqrt(v.v) in the lanes where v.v > 0.
  static void normalise_if_nonzero(f4 v[3]) {
    const f4 vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const f4 nz = _mm_cmpgt_ps(vv, splat(0.0f));
    const f4 iv = splat(1.0f) / _mm_sqrt_ps(vv);
    for (int a = 0; a < 3; ++a) v[a] = select4(nz, v[a] * iv, v[a]);
  }
  // FloatTables::lookup, lane by lane; NaN lanes (unused ones) read entry 0.
  static f4 lookup4(const std::vector<float>& t, int n, f4 x) {
    x = _mm_and_ps(x, _mm_cmpord_ps(x, x));
    x = _mm_min_ps(splat(1.0f), _mm_max_ps(splat(0.0f), x)) * splat(float(n));
    const i4 qi = _mm_cvttps_epi32(x);
    const f4 f = x - _mm_cvtepi32_ps(qi);
    alignas(16) int q[4];
    _mm_store_si128(reinterpret_cast<i4*>(q), qi);
    const float* d = t.data();
    const f4 lo = _mm_setr_ps(d[q[0]], d[q[1]], d[q[2]], d[q[3]]);
    const f4 hi = _mm_setr_ps(d[q[0] + 1], d[q[1] + 1], d[q[2] + 1], d[q[3] + 1]);
    return lo + (hi - lo) * f;
  }
  // Samples whose cells lie inside the volume by at least kMargin voxels on
  // every axis: k_lo..k_hi (empty when k_hi < k_lo). The margin exceeds the
  // float rounding of p0 + k*dp (a few 2^-24 of the position's magnitude,
  // under 0.01 voxel below 2^16 voxels per axis), so none of these cells
  // needs a bounds check. With margin m the cells lie m voxels further in
  // (central differences on the fly read one voxel around the cell).
  void interior(const RayCtx& r, int m, int& k_lo, int& k_hi) const {
    constexpr double kMargin = 1.0 / 16;
    const int n[3] = {vx.nx, vx.ny, vx.nz};
    double lo = 0, hi = r.seg.count - 1;
    k_lo = 0, k_hi = -1;
    for (int a = 0; a < 3; ++a) {
      const double a_lo = m + kMargin, a_hi = n[a] - 1 - m - kMargin, p0 = r.seg.p0[a], dp = r.seg.dp[a];
      if (a_hi < a_lo) return;
      if (dp == 0) {
        if (p0 < a_lo || p0 > a_hi) return;
        continue;
      }
      double t1, t2;
      div2(a_lo - p0, a_hi - p0, dp, t1, t2);
      if (t1 > t2) std::swap(t1, t2);
      lo = std::max(lo, t1);
      hi = std::min(hi, t2);
    }
    if (!(lo <= hi)) return;
    // One sample in from each end against rounding in the divisions.
    // 0 <= lo <= hi here: ceil_nonneg and truncation, not the library calls.
    const int a = ceil_nonneg(lo) + 1, b = int(hi) - 1;
    if (a <= b) k_lo = a, k_hi = b;
  }
#endif

  // The leap at sample k (cell c): jumps to the first sample at or after the
  // ray leaves the largest empty block holding c, or records in run_end how
  // far the non-empty 4^3 block reaches. True when it jumped (k is then the
  // next sample to look at).
  bool leap_at(const RayCtx& r, int& k, const Cell& c, int& run_end, long long& skipped) const {
    const int level = blocks.empty_level(c.i, c.j, c.k);
    if (level >= 0) {
      // A skipped sample that rounding put just past the block face lies
      // within ~1e-4 voxel of it, so its value is within the block's
      // [min, max] up to far less than the one-table-entry margin of
      // transparent(): its opacity is still exactly 0, so the leap never
      // changes the image.
      const int next = block_exit(r, c, BlockRange::kShifts[level], k);
      skipped += next - k;
      k = next;
      return true;
    }
    if (blocks.in_blocks(c.i, c.j, c.k)) run_end = block_exit(r, c, BlockRange::kShift, k);
    return false;
  }

#if VRW_IO_SIMD
  // leap_at() for a sample inside the volume (so inside the blocks): the
  // same answer from the cell's indices alone, the three axes in SSE2 lanes
  // (the same float position as locate_k, the same double arithmetic as block_exit).
  bool leap_inside(const RayCtx& r, int& k, int& run_end, long long& skipped) const {
    bool empty;
    const int next = decide_inside(r, k, empty);
    if (!empty) {
      run_end = next;
      return false;
    }
    skipped += next - k;
    k = next;
    return true;
  }
  // The walk's decision at sample k inside the volume: the samples [k, next) lie in an
  // empty block (leapt over) or in a non-empty 4^3 block (sampled without a check).
  int decide_inside(const RayCtx& r, int k, bool& empty) const {
    const i4 one = _mm_set1_epi32(1);
    const i4 c = _mm_sub_epi32(_mm_cvttps_epi32(r.p0v + r.dpv * splat(float(k)) + splat(1.0f)), one);
    // level_inside(): the 4^3 block's index, two 64-bit products at a time.
    const i4 b = _mm_srai_epi32(c, BlockRange::kShift);
    const i4 p = _mm_add_epi64(_mm_mul_epu32(b, block_stride02), _mm_mul_epu32(_mm_srli_epi64(b, 32), block_stride13));
    const int level = blocks.level[size_t(_mm_cvtsi128_si64(_mm_add_epi64(p, _mm_unpackhi_epi64(p, p))))];
    empty = level >= 0;
    return block_exit4(r, c, std::max(level, 0), k);
  }
  // The same decision at a sample outside the interior (leap_at's): outside the blocks,
  // [k, k + 1) is sampled and the next sample decides again.
  int decide_outside(const RayCtx& r, int k, bool& empty) const {
    const Cell c = r.locate_k(k);
    const int level = blocks.empty_level(c.i, c.j, c.k);
    empty = level >= 0;
    if (empty) return block_exit(r, c, BlockRange::kShifts[level], k);
    return blocks.in_blocks(c.i, c.j, c.k) ? block_exit(r, c, BlockRange::kShift, k) : k + 1;
  }

  // Planned walks. A ray's leaps depend only on the ray and the blocks, never on what it
  // has composited, so they can be decided before it is sampled: its samples as a list of
  // intervals, each either leapt over or sampled. One ray's decisions form a chain of
  // dependent steps (position, cell, block, exit, next position: about 100 cycles), which
  // a walk that samples as it goes waits for at every block, and which took about two
  // thirds of an unshaded frame. tile() decides kSlots rays at once (decide4: four in SSE2
  // lanes, two such planners stepped in turn), so their chains overlap, then samples the
  // tile's rays (walk_plan, which takes exactly the samples, lanes and counts walk() takes).
  struct alignas(16) Interval {
    int a, e;  // samples [a, e) are sampled
    int skip;  // samples leapt over just before a
    int pad;
  };
  // Rays are decided kLanes at a time, one per SSE2 lane (Planner), and kPlanners planners
  // are stepped in turn.
  static constexpr int kLanes = 4, kPlanners = 2, kSlots = kLanes * kPlanners;
  // Samples [k, e) of the interior into the lanes (q4), run4 whenever four are queued, the
  // samples leapt over before each counted with it; true when the ray stops.
  template <Kind K>
  __attribute__((always_inline)) bool queue_run(const RayCtx& r, Lanes& q4, int& k, int e, long long& skipped,
                                                RayAcc& acc, RenderStats& st) const {
    while (k < e) {
      if (q4.n == 0 && e - k >= 4) {
        q4.four_from(k, skipped);
        k += 4;
      } else {
        q4.k[q4.n] = k++;
        q4.skipped_upto[q4.n++] = skipped;
        if (q4.n < 4) continue;
      }
      if (run4<K>(r, q4, acc, st)) return true;
      q4.n = 0;
      skipped = 0;
    }
    return false;
  }

  // Where a planned ray's sampling stands between rounds of its plan (see tile()).
  struct WalkState {
    RayAcc acc;
    Lanes q4;
    long long skipped = 0;  // interior: leapt over since the current group began
    bool tail = false;      // past the interior: the lanes are flushed
    bool stopped = false;   // early ray termination
  };

  // A tile's planned rays (their intervals side by side in PlanScratch::all), sampled
  // after the whole tile is planned, so that nothing breaks the planners' overlap.
  struct RayPlan {
    int x, y, k_lo, k_hi, ctx;
    size_t first;
    int n;
    int k, skip;    // where the plan stopped (the ray's end, or a pause), and the leaps since its last interval
    bool complete;  // the plan reaches the ray's end
  };
  struct PlanScratch {
    std::vector<Interval> iv[kSlots];  // per slot, the ray being planned
    std::vector<Interval> all;
    std::vector<RayPlan> rays;
    std::vector<RayCtx> ctx;  // the tile's rays' constants
    std::vector<WalkState> walks;
    std::vector<RayPlan> paused;  // rays to plan further in the next round
  };
  // The rays of kLanes slots: per lane what decide_inside reads of its RayCtx (by axis),
  // and where its decisions stand.
  struct Planner {
    alignas(16) float p0[3][kLanes], dp[3][kLanes];
    alignas(16) int ahead[3][kLanes];  // -1 where the ray goes up the axis (RayCtx::face_ahead)
    alignas(16) double sp0[3][kLanes], sinv[3][kLanes], sbias[3][kLanes], count_d[kLanes];
    alignas(16) int k[kLanes], k_lo[kLanes], k_hi[kLanes], count[kLanes], busy[kLanes], next[kLanes];
    alignas(16) int skip[kLanes];  // leapt over since the lane's last sampled interval
    alignas(16) int n[kLanes];     // intervals so far
    int x[kLanes], y[kLanes], ctx[kLanes];
    Interval* iv[kLanes];  // the lane's intervals (PlanScratch::iv, at least cap entries)
    size_t cap;
    const RayCtx* r[kLanes];  // in PlanScratch::ctx
  };

  // decide_inside() for every lane of P at its k (exactly its operations, lane by lane);
  // lanes outside their interior take decide_outside(). Sets P.next; returns the mask of
  // lanes whose [k, next) is empty.
  int decide4(Planner& P) const {
    const i4 one = _mm_set1_epi32(1);
    const i4 K = _mm_load_si128(reinterpret_cast<const i4*>(P.k));
    const f4 fk = _mm_cvtepi32_ps(K);
    i4 c[3], b[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = _mm_sub_epi32(_mm_cvttps_epi32(_mm_load_ps(P.p0[a]) + _mm_load_ps(P.dp[a]) * fk + splat(1.0f)), one);
      b[a] = _mm_srai_epi32(c[a], BlockRange::kShift);
    }
    // The 4^3 block's index b0 + b1 * bx + b2 * bx * by (32-bit products, lanes 0 and 2, then 1 and 3).
    auto mul = [](i4 v, i4 m) {
      const i4 even = _mm_mul_epu32(v, m), odd = _mm_mul_epu32(_mm_srli_epi64(v, 32), m);
      return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(3, 1, 2, 0)),
                                _mm_shuffle_epi32(odd, _MM_SHUFFLE(3, 1, 2, 0)));
    };
    const i4 K_lo = _mm_load_si128(reinterpret_cast<const i4*>(P.k_lo));
    const i4 K_hi = _mm_load_si128(reinterpret_cast<const i4*>(P.k_hi));
    const i4 inside = _mm_and_si128(
        _mm_load_si128(reinterpret_cast<const i4*>(P.busy)),
        _mm_andnot_si128(_mm_cmplt_epi32(K, K_lo), _mm_andnot_si128(_mm_cmpgt_epi32(K, K_hi), _mm_set1_epi32(-1))));
    const i4 idx = _mm_and_si128(inside, _mm_add_epi32(_mm_add_epi32(b[0], mul(b[1], _mm_set1_epi32(blocks.bx))),
                                                       mul(b[2], _mm_set1_epi32(blocks.bx * blocks.by))));
    alignas(16) int ix[kLanes];
    _mm_store_si128(reinterpret_cast<i4*>(ix), idx);
    const int8_t* lv = blocks.level.data();
    const i4 L = _mm_setr_epi32(lv[ix[0]], lv[ix[1]], lv[ix[2]], lv[ix[3]]);
    // block_exit4 at level max(L, 0): its block's size, 4 plus the steps up to that level
    // (SSE2 has no per-lane shift).
    const i4 l0 = _mm_andnot_si128(_mm_srai_epi32(L, 31), L);
    i4 size = _mm_set1_epi32(1 << BlockRange::kShifts[0]);
    for (int q = 1; q < BlockRange::kLevels; ++q)
      size = _mm_add_epi32(
          size, _mm_and_si128(_mm_cmpgt_epi32(l0, _mm_set1_epi32(q - 1)),
                              _mm_set1_epi32((1 << BlockRange::kShifts[q]) - (1 << BlockRange::kShifts[q - 1]))));
    const i4 mask = _mm_sub_epi32(_mm_setzero_si128(), size);  // ~(size - 1)
    __m128d lo = _mm_setzero_pd(), hi = lo;
    for (int a = 0; a < 3; ++a) {
      const i4 face = _mm_add_epi32(_mm_and_si128(c[a], mask),
                                    _mm_and_si128(_mm_load_si128(reinterpret_cast<const i4*>(P.ahead[a])), size));
      const __m128d el =
          (_mm_cvtepi32_pd(face) - _mm_load_pd(P.sp0[a])) * _mm_load_pd(P.sinv[a]) + _mm_load_pd(P.sbias[a]);
      const __m128d eh =
          (_mm_cvtepi32_pd(_mm_unpackhi_epi64(face, face)) - _mm_load_pd(P.sp0[a] + 2)) * _mm_load_pd(P.sinv[a] + 2) +
          _mm_load_pd(P.sbias[a] + 2);
      lo = a == 0 ? el : _mm_min_pd(lo, el);  // min_sd(min_sd(x, y), z), lane by lane
      hi = a == 0 ? eh : _mm_min_pd(hi, eh);
    }
    // ceil_nonneg(std::min(k_exit, count)), then std::max(k + 1, it).
    auto ceil2 = [](__m128d x) {
      const i4 i = _mm_cvttpd_epi32(x);
      const __m128d below = _mm_cmplt_pd(_mm_cvtepi32_pd(i), x);
      return _mm_sub_epi32(i, _mm_shuffle_epi32(_mm_castpd_si128(below), _MM_SHUFFLE(3, 3, 2, 0)));
    };
    lo = _mm_min_pd(_mm_load_pd(P.count_d), lo);
    hi = _mm_min_pd(_mm_load_pd(P.count_d + 2), hi);
    const i4 e = _mm_unpacklo_epi64(ceil2(lo), ceil2(hi));
    const i4 k1 = _mm_add_epi32(K, one);
    const i4 up = _mm_cmpgt_epi32(e, k1);
    _mm_store_si128(reinterpret_cast<i4*>(P.next), _mm_or_si128(_mm_and_si128(up, e), _mm_andnot_si128(up, k1)));
    const int in_bits = _mm_movemask_ps(_mm_castsi128_ps(inside));
    int empty = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(L, _mm_set1_epi32(-1)))) & in_bits;
    // The rare busy lanes outside their interior (at the volume's faces).
    for (int out = _mm_movemask_ps(_mm_castsi128_ps(_mm_load_si128(reinterpret_cast<const i4*>(P.busy)))) & ~in_bits;
         out; out &= out - 1) {
      const int l = __builtin_ctz(unsigned(out));
      bool em;
      P.next[l] = decide_outside(*P.r[l], P.k[l], em);
      empty |= int(em) << l;
    }
    return empty;
  }

  // walk() over a planned ray's intervals iv[0, n) (the next part of its plan; last: the
  // plan's end, leapt over by tail_skip after iv[n - 1]): the same samples, the same groups
  // of four lanes and the same counts (leaps are counted where walk() counts them: before
  // the next sample that is composited, or at the end).
  template <Kind K>
  void walk_plan(const RayCtx& r, const Interval* iv, int n, bool last, long long tail_skip, int k_lo, int k_hi,
                 WalkState& w, RenderStats& st) const {
    RayAcc& acc = w.acc;
    Lanes& q4 = w.q4;
    long long& skipped = w.skipped;
    auto flush = [&]() -> bool {
      if (q4.n) {
        q4.pad();
        if (run4<K>(r, q4, acc, st)) return true;
        skipped -= q4.skipped_upto[q4.n - 1];
        q4.n = 0;
      }
      acc.skipped += skipped;
      skipped = 0;
      return false;
    };
    auto stop = [&] { w.stopped = true; };
    for (int i = 0; i < n; ++i) {
      long long sk = iv[i].skip;
      const int e_iv = iv[i].e;
      int k = iv[i].a;
      while (k < e_iv) {
        if (k < k_lo || w.tail) {  // before the interior, or after it: one at a time
          acc.skipped += sk;
          sk = 0;
          if (sample(r, k, r.locate_k(k), acc, st)) return stop();
          ++k;
          continue;
        }
        if (k > k_hi) {
          if (flush()) return stop();
          w.tail = true;
          continue;
        }
        skipped += sk;
        sk = 0;
        if (queue_run<K>(r, q4, k, std::min(e_iv, k_hi + 1), skipped, acc, st)) return stop();
      }
    }
    if (!last) return;
    if (!w.tail && flush()) return stop();
    acc.skipped += tail_skip;
  }

  // The pixels of [x0, x1) x [y0, y1), in rows, kSlots rays decided at a time (see
  // Interval): every planner decides a step of each of its rays; a lane whose ray is
  // decided takes the next ray. A tile's rays are planned, then sampled, in two rounds: the
  // first plans kFirstRound sampled intervals of every ray, the second the rest of those
  // that have not stopped (a ray stopped by early termination would waste the rest of its
  // plan: about a third of an unshaded bonsai frame's decisions).
  static constexpr int kFirstRound = 8;
  void tile(int x0, int y0, int x1, int y1, Image& img, RenderStats& st, PlanScratch& ps) const {
    if (x0 >= x1) return;
    const int m = !gcache && need_gradient && p.gradient == GradientMode::kCentral4;
    const size_t pixels = size_t(x1 - x0) * size_t(y1 - y0);
    if (ps.ctx.size() < pixels) ps.ctx.resize(pixels), ps.walks.resize(pixels);
    int px = x0, py = y0;  // round one: the next pixel
    int n_ctx = 0;
    size_t resume = 0;  // round two: the next paused ray
    int round = 1;
    Planner planners[kPlanners];
    auto load = [&](Planner& P, int l, const RayPlan& rp) {
      const RayCtx& r = ps.ctx[size_t(rp.ctx)];
      P.r[l] = &r;
      P.ctx[l] = rp.ctx;
      P.x[l] = rp.x, P.y[l] = rp.y;
      P.k[l] = rp.k, P.n[l] = 0, P.skip[l] = rp.skip;
      P.k_lo[l] = rp.k_lo, P.k_hi[l] = rp.k_hi;
      for (int a = 0; a < 3; ++a) {
        P.p0[a][l] = r.p0[a], P.dp[a][l] = r.dp[a];
        P.ahead[a][l] = -int(r.dir[a] > 0);
        P.sp0[a][l] = r.seg.p0[a], P.sinv[a][l] = r.inv_dp[a], P.sbias[a][l] = r.dir[a] ? 0.0 : 1e30;
      }
      P.count[l] = r.seg.count;
      P.count_d[l] = r.count_d;
      P.busy[l] = -1;
    };
    auto start = [&](Planner& P, int l) {
      P.busy[l] = 0;
      if (round == 1) {
        while (py < y1) {
          const int x = px, y = py;
          if (++px == x1) px = x0, ++py;
          RayCtx& r = ps.ctx[size_t(n_ctx)];
          if (!setup(x, y, r, img.px(x, y))) continue;
          ++st.rays;
          ps.walks[size_t(n_ctx)] = WalkState{};
          RayPlan rp{x, y, 0, -1, n_ctx++, 0, 0, 0, 0, false};
          interior(r, m, rp.k_lo, rp.k_hi);
          load(P, l, rp);
          return;
        }
      } else if (resume < ps.paused.size()) {
        load(P, l, ps.paused[resume++]);
        return;
      }
      P.k[l] = 0, P.n[l] = 0, P.skip[l] = 0;  // an idle lane decides on harmless values
      for (int a = 0; a < 3; ++a) P.p0[a][l] = P.dp[a][l] = 0, P.sinv[a][l] = 0, P.sp0[a][l] = 0, P.sbias[a][l] = 1e30;
      P.count_d[l] = 1;
    };
    ps.paused.clear();
    for (; round <= 2; ++round) {
      ps.all.clear();
      ps.rays.clear();
      const i4 cap_n = _mm_set1_epi32(round == 1 ? kFirstRound : std::numeric_limits<int>::max());
      for (int q = 0; q < kPlanners; ++q) {
        Planner& P = planners[q];
        P.cap = std::max<size_t>(64, ps.iv[size_t(q * kLanes)].size());
        for (int l = 0; l < kLanes; ++l) {
          std::vector<Interval>& v = ps.iv[size_t(q * kLanes + l)];
          if (v.size() < P.cap) v.resize(P.cap);
          P.iv[l] = v.data();
          start(P, l);
        }
      }
      for (bool any = true; any;) {
        any = false;
        for (int q = 0; q < kPlanners; ++q) {
          Planner& P = planners[q];
          const i4 busy = _mm_load_si128(reinterpret_cast<const i4*>(P.busy));
          const int busy_bits = _mm_movemask_ps(_mm_castsi128_ps(busy));
          if (!busy_bits) continue;
          any = true;
          // Room for this step's intervals in every lane.
          const int n_max = std::max(std::max(P.n[0], P.n[1]), std::max(P.n[2], P.n[3]));
          if (size_t(n_max) >= P.cap) {
            P.cap = P.cap * 2;
            for (int l = 0; l < kLanes; ++l) {
              std::vector<Interval>& v = ps.iv[size_t(q * kLanes + l)];
              v.resize(P.cap);
              P.iv[l] = v.data();
            }
          }
          const int em_bits = decide4(P);
          // Every lane's decision appended (idle lanes write into their own room), without a
          // branch on its outcome: interval (k, next, skip) at n; n grows where [k, next) is
          // sampled; skip grows where it is leapt over and restarts where it is not.
          const i4 K = _mm_load_si128(reinterpret_cast<const i4*>(P.k));
          const i4 next = _mm_load_si128(reinterpret_cast<const i4*>(P.next));
          const i4 skip = _mm_load_si128(reinterpret_cast<const i4*>(P.skip));
          const i4 N = _mm_load_si128(reinterpret_cast<const i4*>(P.n));
          const i4 em =
              _mm_cmpgt_epi32(_mm_and_si128(_mm_setr_epi32(em_bits & 1, em_bits & 2, em_bits & 4, em_bits & 8), busy),
                              _mm_setzero_si128());
          const i4 kn_lo = _mm_unpacklo_epi32(K, next), kn_hi = _mm_unpackhi_epi32(K, next);
          const i4 s_lo = _mm_unpacklo_epi32(skip, _mm_setzero_si128()),
                   s_hi = _mm_unpackhi_epi32(skip, _mm_setzero_si128());
          _mm_store_si128(reinterpret_cast<i4*>(P.iv[0] + P.n[0]), _mm_unpacklo_epi64(kn_lo, s_lo));
          _mm_store_si128(reinterpret_cast<i4*>(P.iv[1] + P.n[1]), _mm_unpackhi_epi64(kn_lo, s_lo));
          _mm_store_si128(reinterpret_cast<i4*>(P.iv[2] + P.n[2]), _mm_unpacklo_epi64(kn_hi, s_hi));
          _mm_store_si128(reinterpret_cast<i4*>(P.iv[3] + P.n[3]), _mm_unpackhi_epi64(kn_hi, s_hi));
          const i4 n_new = _mm_sub_epi32(N, _mm_andnot_si128(em, busy));
          _mm_store_si128(reinterpret_cast<i4*>(P.n), n_new);
          _mm_store_si128(reinterpret_cast<i4*>(P.skip),
                          _mm_and_si128(em, _mm_add_epi32(skip, _mm_sub_epi32(next, K))));
          _mm_store_si128(reinterpret_cast<i4*>(P.k), next);
          // Lanes whose ray is decided to its end, or (round one) far enough for now.
          const i4 more = _mm_and_si128(_mm_cmpgt_epi32(_mm_load_si128(reinterpret_cast<const i4*>(P.count)), next),
                                        _mm_cmplt_epi32(n_new, cap_n));
          for (int done = busy_bits & ~_mm_movemask_ps(_mm_castsi128_ps(more)); done; done &= done - 1) {
            const int l = __builtin_ctz(unsigned(done));
            ps.rays.push_back({P.x[l], P.y[l], P.k_lo[l], P.k_hi[l], P.ctx[l], ps.all.size(), P.n[l], P.k[l], P.skip[l],
                               P.k[l] >= P.count[l]});
            ps.all.insert(ps.all.end(), P.iv[l], P.iv[l] + P.n[l]);
            start(P, l);
          }
        }
      }
      // The round's rays sampled; those not stopped and not at their end are paused.
      if (round == 1) ps.paused.clear();
      for (const RayPlan& rp : ps.rays) {
        const RayCtx& r = ps.ctx[size_t(rp.ctx)];
        WalkState& w = ps.walks[size_t(rp.ctx)];
        const Interval* iv = ps.all.data() + rp.first;
        switch (kind) {
          case kValueOnly:
            walk_plan<kValueOnly>(r, iv, rp.n, rp.complete, rp.skip, rp.k_lo, rp.k_hi, w, st);
            break;
          case kCachedGradient:
            walk_plan<kCachedGradient>(r, iv, rp.n, rp.complete, rp.skip, rp.k_lo, rp.k_hi, w, st);
            break;
          default:
            walk_plan<kAnyKind>(r, iv, rp.n, rp.complete, rp.skip, rp.k_lo, rp.k_hi, w, st);
        }
        if (rp.complete || w.stopped)
          finish(r, w.acc, img.px(rp.x, rp.y), st);
        else
          ps.paused.push_back(rp);
      }
      if (ps.paused.empty()) break;
    }
  }

  // block_exit() with the cell as (i, j, k, 0) lanes: faces as integers,
  // then (face - p0) * inv_dp in double, two axes per register.
  // Level l's faces: the cell's indices with the low bits cleared, plus the
  // block size on the axes the ray goes up.
  static int block_exit4(const RayCtx& r, i4 c, int l, int k) {
    const int size = 1 << BlockRange::kShifts[l];
    const i4 face =
        _mm_add_epi32(_mm_and_si128(c, _mm_set1_epi32(-size)), _mm_and_si128(r.ahead, _mm_set1_epi32(size)));
    const __m128d xy = (_mm_cvtepi32_pd(face) - r.sp0[0]) * r.sinv[0] + r.sbias[0];
    const __m128d z = (_mm_cvtepi32_pd(_mm_unpackhi_epi64(face, face)) - r.sp0[1]) * r.sinv[1] + r.sbias[1];
    const double k_exit = _mm_cvtsd_f64(_mm_min_sd(_mm_min_sd(xy, _mm_unpackhi_pd(xy, xy)), z));
    return std::max(k + 1, ceil_nonneg(std::min(k_exit, r.count_d)));
  }
#endif

  // The ray's samples in order, until it ends or stops.
  template <Kind K>
  void walk(const RayCtx& r, RayAcc& acc, RenderStats& st) const {
    // Samples before run_end lie in a 4^3 block already found non-empty, so
    // they skip the emptiness check. Rounding may put one of them just past
    // the block's face into an empty block; it is then sampled instead of
    // skipped and its opacity is exactly 0 (the argument in leap_at), so the
    // image is the same either way.
    int run_end = 0;
    int k = 0;
#if VRW_IO_SIMD
    // Four lanes where the ray's samples lie inside the volume with a margin
    // that float rounding of the positions cannot cross; the faces and the
    // other projections take sample().
    int k_lo = 0, k_hi = -1;
    if (simd) interior(r, !gcache && need_gradient && p.gradient == GradientMode::kCentral4, k_lo, k_hi);
    // Samples of non-empty blocks queue up four at a time (not necessarily
    // neighbours: leaps may lie between them); the samples a leap skipped
    // before each are counted when that sample is composited, so a ray that
    // stops counts exactly what the one-at-a-time walk counts.
    Lanes q4;
    long long skipped = 0;  // jumped since the current group began
    while (k <= k_hi) {
      if (k < k_lo) {
        const Cell c = r.locate_k(k);
        if (leap && k >= run_end && leap_at(r, k, c, run_end, acc.skipped)) continue;
        if (sample(r, k, c, acc, st)) return;
        ++k;
        continue;
      }
      if (leap && k >= run_end && leap_inside(r, k, run_end, skipped)) continue;
      // This sample and the rest of its non-empty block (all of the interior
      // without leaping).
      const int e = std::min(leap ? std::max(run_end, k + 1) : k_hi + 1, k_hi + 1);
      if (queue_run<K>(r, q4, k, e, skipped, acc, st)) return;
    }
    if (q4.n) {
      q4.pad();
      if (run4<K>(r, q4, acc, st)) return;
      skipped -= q4.skipped_upto[q4.n - 1];
    }
    acc.skipped += skipped;
#endif
    while (k < r.seg.count) {
      const Cell c = r.locate_k(k);
      if (leap && k >= run_end && leap_at(r, k, c, run_end, acc.skipped)) continue;
      if (sample(r, k, c, acc, st)) return;
      ++k;
    }
  }

  // The constants of pixel (u, v)'s ray; false (and a zero pixel) when it misses the volume.
  // An orthographic frame's rays share their direction: its division by the spacing and the
  // fields that follow from it alone are made once a frame (ortho_d, ortho_dir), by the same
  // operations, so every ray gets the same values as its own setup would give it.
  bool setup(int u, int v, RayCtx& r, float* out) const {
    const Ray ray = frame.camera.ray(u, v);
    r.seg = ortho ? setup_ray_index(vol, to_index(vol, ray.origin), ortho_d, frame.step_world)
                  : setup_ray(vol, ray, frame.step_world);
    out[0] = out[1] = out[2] = out[3] = 0;
    if (r.seg.count == 0) return false;  // before the per-ray constants: most pixels of a frame miss the volume
    if (ortho)
      copy_direction(ortho_dir, r);
    else
      set_direction(ray, r);
    const RaySegment& seg = r.seg;
    for (int a = 0; a < 3; ++a) {
      r.w0[a] = float(seg.p0[a] * vol.spacing[a]);
      r.eye[a] = float(ray.origin[a]);
      r.p0[a] = float(seg.p0[a]);
    }
#if VRW_IO_SIMD
    r.p0v = _mm_setr_ps(r.p0[0], r.p0[1], r.p0[2], 0.0f);
    r.sp0[0] = _mm_setr_pd(seg.p0[0], seg.p0[1]);
    r.sp0[1] = _mm_setr_pd(seg.p0[2], 0.0);
    r.count_d = double(seg.count);
#endif
    return true;
  }
  // The fields of r that follow from the ray's direction and r.seg.dp alone.
  void set_direction(const Ray& ray, RayCtx& r) const {
    const RaySegment& seg = r.seg;
    r.perspective = frame.camera.perspective();
    for (int a = 0; a < 3; ++a) {
      r.wd[a] = float(seg.dp[a] * vol.spacing[a]);
      r.to_eye[a] = float(-ray.direction[a]);
      r.dp[a] = float(seg.dp[a]);
      r.inv_dp[a] = seg.dp[a] != 0 ? 1 / seg.dp[a] : 0;
      r.dir[a] = seg.dp[a] > 0 ? 1 : (seg.dp[a] < 0 ? -1 : 0);
    }
#if VRW_IO_SIMD
    r.dpv = _mm_setr_ps(r.dp[0], r.dp[1], r.dp[2], 0.0f);
    auto bias = [&](int a) { return a < 3 && r.dir[a] ? 0.0 : 1e30; };
    r.sinv[0] = _mm_setr_pd(r.inv_dp[0], r.inv_dp[1]);
    r.sinv[1] = _mm_setr_pd(r.inv_dp[2], 0.0);
    r.sbias[0] = _mm_setr_pd(bias(0), bias(1));
    r.sbias[1] = _mm_setr_pd(bias(2), bias(3));
    r.ahead = _mm_setr_epi32(-int(r.dir[0] > 0), -int(r.dir[1] > 0), -int(r.dir[2] > 0), 0);
#endif
  }
  static void copy_direction(const RayCtx& from, RayCtx& r) {
    r.perspective = from.perspective;
    for (int a = 0; a < 3; ++a) {
      r.wd[a] = from.wd[a];
      r.to_eye[a] = from.to_eye[a];
      r.dp[a] = from.dp[a];
      r.inv_dp[a] = from.inv_dp[a];
      r.dir[a] = from.dir[a];
    }
#if VRW_IO_SIMD
    r.dpv = from.dpv;
    r.sinv[0] = from.sinv[0], r.sinv[1] = from.sinv[1];
    r.sbias[0] = from.sbias[0], r.sbias[1] = from.sbias[1];
    r.ahead = from.ahead;
#endif
  }

  void ray(int u, int v, float* out, RenderStats& st) const {
    RayCtx r;
    if (!setup(u, v, r, out)) return;
    ++st.rays;
    RayAcc acc;
    switch (kind) {
      case kValueOnly:
        walk<kValueOnly>(r, acc, st);
        break;
      case kCachedGradient:
        walk<kCachedGradient>(r, acc, st);
        break;
      default:
        walk<kAnyKind>(r, acc, st);
    }
    finish(r, acc, out, st);
  }

  // The pixel from what its ray gathered.
  void finish(const RayCtx& r, const RayAcc& acc, float* out, RenderStats& st) const {
    const RaySegment& seg = r.seg;
    st.samples += acc.samples;
    st.skipped += acc.skipped;
    if (p.projection == Projection::kMip) {
      if (acc.found) out[0] = out[1] = out[2] = acc.vmax, out[3] = 1;
      return;
    }
    if (p.projection == Projection::kWeightedSum) {
      const float x = float(std::min(1.0, p.xray_gain * acc.xsum * seg.dt / frame.camera.diagonal()));
      out[0] = out[1] = out[2] = x;
      out[3] = 1;
      return;
    }
    for (int n = 0; n < 3; ++n) out[n] = acc.C[n];
    out[3] = acc.A;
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
  Image img(p.view.width, p.view.height, Image::Unset{});  // each tile zeroes its own pixels (below)
  const int threads = resolve_threads(p.threads);
  std::vector<RenderStats> per(static_cast<size_t>(threads));
#if VRW_IO_SIMD
  // tile(): composite rays with leaping, their leaps decided kSlots rays at a time.
  const bool planned = r.simd && r.leap;
  std::vector<typename FloatRenderer<T>::PlanScratch> scratch(planned ? size_t(threads) : 0);
#endif
  parallel_tiles(
      img.width, img.height, 16, threads,
      [&](int t, int x0, int y0, int x1, int y1) {
        const int u0 = std::max(x0, r.u_lo), u1 = std::min(x1, r.u_hi);
        const int w0 = std::max(y0, r.v_lo), w1 = std::min(y1, r.v_hi);
        // The tile's pixels zeroed first, in its own thread (where no ray can reach the volume
        // they stay 0): the tile's lines come in together, just before its rays write them.
        // Zeroing only the pixels no ray writes made shaded engine 1024^2 at 2 threads 10 %
        // slower: each ray's write then missed on its own, between the gradient-cache reads.
        for (int y = y0; y < y1; ++y) std::fill(img.px(x0, y), img.px(x1 - 1, y) + 4, 0.0f);
#if VRW_IO_SIMD
        if (planned) {
          if (w0 < w1) r.tile(u0, w0, u1, w1, img, per[size_t(t)], scratch[size_t(t)]);
          return;
        }
#endif
        for (int y = w0; y < w1; ++y)
          for (int x = u0; x < u1; ++x) r.ray(x, y, img.px(x, y), per[size_t(t)]);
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
  grad3.clear();
  leap = LeapTable{};
}

// Uninitialised (every entry is written by the build), in huge pages where the kernel offers
// them: faulting in 4 KiB pages cost more than the build.
void VolumeAccel::FloatBuffer::allocate(size_t count) {
  p.reset(static_cast<float*>(huge_page_alloc(count * sizeof(float))));
  n = count;
}
void VolumeAccel::FloatBuffer::Free::operator()(float* q) const { std::free(q); }

void VolumeAccel::build_gradient_cache(const Volume& vol, int threads) {
  if (u8.empty() || vol.voxel_count() * 3 * sizeof(float) > kGradCacheMaxBytes) return;
  const int nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2];
  const size_t sy = size_t(nx), sz = size_t(nx) * ny;
  grad3.allocate(vol.voxel_count() * 3 + 1);
  const uint8_t* d = u8.data();
  float* out = grad3.data();
  out[vol.voxel_count() * 3] = 0;                  // read by the last voxel's load, never used
  const std::vector<uint8_t> zero(size_t(nx), 0);  // the row beyond a face of the volume
  parallel_tiles(nz, 1, 1, threads, [&](int, int k0, int, int k1, int) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < ny; ++j) {
        const uint8_t* r = d + size_t(k) * sz + size_t(j) * sy;
        const uint8_t* ym = j > 0 ? r - sy : zero.data();
        const uint8_t* yp = j + 1 < ny ? r + sy : zero.data();
        const uint8_t* zm = k > 0 ? r - sz : zero.data();
        const uint8_t* zp = k + 1 < nz ? r + sz : zero.data();
        float* e = out + (size_t(k) * sz + size_t(j) * sy) * 3;
        auto one = [&](int i) {
          const int xm = i > 0 ? r[i - 1] : 0, xp = i + 1 < nx ? r[i + 1] : 0;
          e[3 * i + 0] = 0.5f * float(xp - xm);
          e[3 * i + 1] = 0.5f * float(int(yp[i]) - int(ym[i]));
          e[3 * i + 2] = 0.5f * float(int(zp[i]) - int(zm[i]));
        };
        int i = 0;
#if VRW_IO_SIMD
        // Four voxels at a time away from the x faces, the same integers into the same
        // float operations; each voxel's store of four floats writes the next voxel's first
        // one too, which that voxel's own store then overwrites (the last, voxel i + 4 of the
        // row, is written after the loop).
        one(i++);
        const i4 z = _mm_setzero_si128();
        auto load4 = [&](const uint8_t* q) {
          int32_t w;
          std::memcpy(&w, q, 4);
          return _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(w), z), z);
        };
        const f4 half = splat(0.5f);
        for (; i + 4 < nx; i += 4) {
          f4 dx = half * _mm_cvtepi32_ps(_mm_sub_epi32(load4(r + i + 1), load4(r + i - 1)));
          f4 dy = half * _mm_cvtepi32_ps(_mm_sub_epi32(load4(yp + i), load4(ym + i)));
          f4 dz = half * _mm_cvtepi32_ps(_mm_sub_epi32(load4(zp + i), load4(zm + i)));
          f4 unused = _mm_setzero_ps();
          _MM_TRANSPOSE4_PS(dx, dy, dz, unused);
          float* q = e + 3 * i;
          _mm_storeu_ps(q, dx), _mm_storeu_ps(q + 3, dy), _mm_storeu_ps(q + 6, dz), _mm_storeu_ps(q + 9, unused);
        }
#endif
        for (; i < nx; ++i) one(i);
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
  if (cache && p.gradient_cache && p.needs_gradient() && p.gradient == GradientMode::kCentral4 && accel.grad3.empty())
    accel.build_gradient_cache(vol, resolve_threads(p.threads));
  if (!accel.u8.empty()) return render_with(vol, p, stats, accel.u8.data(), accel, start);
  return render_with(vol, p, stats, vol.data.data(), accel, start);
}

}  // namespace vrw
