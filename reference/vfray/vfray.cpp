#include "reference/vfray/vfray.h"

#include <emmintrin.h>  // SSE2, the x86-64 baseline: the walk's 4-wide table and vertex steps
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "reference/camera.h"
#include "reference/error.h"
#include "reference/parallel.h"

namespace vrw::vfray {

const char* to_string(Precision p) { return p == Precision::kFloat ? "float" : "double"; }
const char* to_string(FloatMode m) { return m == FloatMode::kIeee ? "ieee" : "spe"; }

void VfrayParams::validate() const {
  if (face_buffer < 0 || face_buffer > (1 << 20) || (face_buffer & (face_buffer - 1)) != 0)
    throw param_error("face buffer size must be 0 or a power of two up to 1048576 entries");
  if (float_mode == FloatMode::kSpe && precision != Precision::kFloat)
    throw param_error("vfray: the spe float mode is a single-precision mode (precision float)");
}

Volume frame_volume(const TetMesh& m) {
  Volume v;
  v.dims = {2, 2, 2};
  for (int a = 0; a < 3; ++a) v.spacing[size_t(a)] = m.bbox_max[size_t(a)] - m.bbox_min[size_t(a)];
  v.window_lo = m.window_lo;
  v.window_hi = m.window_hi;
  v.source_type = VoxelType::kFloat32;
  v.name = m.name;
  return v;
}

size_t peak_rss_bytes() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return size_t(ru.ru_maxrss) * 1024;  // Linux reports KiB
}

nlohmann::json VfrayStats::to_json() const {
  nlohmann::json j = base.to_json();
  j["cells_integrated"] = base.samples;  // cells walked, the transparent ones among them
  j["transparent_cells_skipped"] = base.skipped;
  j["visible_faces"] = visible_faces;
  j["visible_set_pixels"] = visible_set_pixels;
  j["segments"] = segments;
  j["multi_segment_pixels"] = multi_segment_pixels;
  j["face_buffer_hits"] = face_buffer_hits;
  j["face_buffer_misses"] = face_buffer_misses;
  j["walk_failures"] = walk_failures;
  j["max_cells_per_segment"] = max_cells_per_segment;
  j["lighting_error_bound"] = lighting_error_bound;
  j["cpu_seconds"] = cpu_seconds;
  j["project_seconds"] = project_seconds;
  j["visible_seconds"] = visible_seconds;
  j["walk_seconds"] = walk_seconds;
  j["bytes"] = {{"L_v", bytes_lv},
                {"L_c", bytes_lc},
                {"L_c_links", bytes_lc_links},
                {"L_ext", bytes_lext},
                {"projected_vertices", bytes_projected},
                {"visible_faces", bytes_visible},
                {"face_buffer", bytes_face_buffer},
                {"tables", bytes_tables},
                {"segments", bytes_segments},
                {"image", bytes_image},
                {"total", bytes_total()}};
  return j;
}

nlohmann::json Trace::to_json() const {
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : segments) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& t : s.steps)
      steps.push_back({{"cell", t.cell},
                       {"exit_face", t.exit_face},
                       {"next_cell", t.next_cell},
                       {"t_in", t.t_in},
                       {"t_out", t.t_out},
                       {"s_in", t.s_in},
                       {"s_out", t.s_out},
                       {"alpha", t.alpha},
                       {"accumulated", t.accumulated}});
    segs.push_back({{"entry_face", s.entry_face},
                    {"failed", s.failed},
                    {"rgba", {s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]}},
                    {"steps", steps}});
  }
  return {{"pixel", {x, y}}, {"rgba", {rgba[0], rgba[1], rgba[2], rgba[3]}}, {"segments", segs}};
}

namespace {

using i64 = int64_t;
constexpr i64 kSub = i64(1) << kSubpixelBits;
constexpr i64 kHalf = kSub / 2;
// |X|, |Y| < 2^30 keeps every orientation product below 2^62: exact in int64.
constexpr double kMaxCoord = double(i64(1) << 30);

// Which side of the directed edge a->b the ray through p passes: exact, with
// ties broken as if p were moved by (eps, eps^2) (a real perturbation of the
// ray, so the answers for all edges stay mutually consistent). Zero only when
// a and b project to the same point, where no ray can cross the edge.
inline int side(i64 ax, i64 ay, i64 bx, i64 by, i64 px, i64 py) {
  const i64 o = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
  if (o != 0) return o > 0 ? 1 : -1;
  if (by != ay) return ay > by ? 1 : -1;  // d/dpx of the orientation is -(by-ay)
  return (bx > ax) - (bx < ax);           // d/dpy is (bx-ax)
}

// FindNextFace's decision: bits 0-2 say side(k->P[i]) < 0, bits 3-5 say
// side(k->P[i]) > 0. The exit is face (k, P[i], P[i+1]) for the one i with
// P[i] negative and P[i+1] positive; -1 where no i (or, impossibly, two) qualify.
constexpr std::array<int8_t, 64> make_exit_table() {
  std::array<int8_t, 64> t{};
  for (int code = 0; code < 64; ++code) {
    int found = -1, count = 0;
    for (int i = 0; i < 3; ++i) {
      const int i1 = (i + 1) % 3;
      if ((code >> i & 1) && (code >> (3 + i1) & 1)) found = i, ++count;
    }
    const bool contradictory = (code & 7) & (code >> 3);
    t[size_t(code)] = int8_t(count == 1 && !contradictory ? found : -1);
  }
  return t;
}
constexpr std::array<int8_t, 64> kExitTable = make_exit_table();
// The walk keeps the slots of its three face vertices P[0..2] in the current cell packed two
// bits each (lp: P[q]'s slot at bit 2q), and turns an exit index i into what it selects with
// one lookup instead of variable shifts (x86-64's baseline shifts by cl only) or a branch on i
// (data-dependent: it mispredicted on a third of the cells). kExitOf[lp * 4 + i] holds
// i | (i + 1) % 3 << 2 | the slots of P[i] << 4, of P[i + 1] << 6 and of P[i - 1] << 8 (the
// vertex opposite the exit face); kExitOfNeg[lp * 8 + neg] is the same for the exit index of
// the sign bits neg when no side is zero (code neg | (neg ^ 7) << 3), -1 where there is none.
constexpr std::array<int16_t, 256> make_exit_of() {
  std::array<int16_t, 256> t{};
  for (int lp = 0; lp < 64; ++lp)
    for (int i = 0; i < 3; ++i) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      t[size_t(lp * 4 + i)] =
          int16_t(i | i1 << 2 | (lp >> (2 * i) & 3) << 4 | (lp >> (2 * i1) & 3) << 6 | (lp >> (2 * i2) & 3) << 8);
    }
  return t;
}
constexpr std::array<int16_t, 256> kExitOf = make_exit_of();
constexpr std::array<int16_t, 512> make_exit_of_neg() {
  std::array<int16_t, 512> t{};
  for (size_t lp = 0; lp < 64; ++lp)
    for (size_t neg = 0; neg < 8; ++neg) {
      const int i = kExitTable[neg | (neg ^ 7) << 3];
      t[lp * 8 + neg] = int16_t(i < 0 ? -1 : kExitOf[lp * 4 + size_t(i)]);
    }
  return t;
}
constexpr std::array<int16_t, 512> kExitOfNeg = make_exit_of_neg();
// kSlotOf[code * 4 + s]: two-bit field s of a TetMesh::lc_links code (the slot in the neighbour
// of the current cell's slot s), by lookup for the same reason.
constexpr std::array<uint8_t, 1024> make_slot_of() {
  std::array<uint8_t, 1024> t{};
  for (size_t c = 0; c < 256; ++c)
    for (size_t q = 0; q < 4; ++q) t[c * 4 + q] = uint8_t(c >> (2 * q) & 3);
  return t;
}
constexpr std::array<uint8_t, 1024> kSlotOf = make_slot_of();

// SPU single precision (FloatMode::kSpe): results rounded toward zero, denormals flushed.
// Each operation is evaluated exactly as hi + lo in double (a float product is exact in
// double; a sum's rounding error is recovered exactly by TwoSum) and then truncated: hi's
// truncation, one float further toward zero when hi is itself a float and lo points inward.
// A float quotient is never closer to a float than 2^-47 relative unless equal, so the double
// quotient truncates correctly as well.
namespace spu {
inline float chop(double hi, double lo = 0) {
  double mag = std::fabs(hi);
  float f = static_cast<float>(mag);
  if (static_cast<double>(f) > mag) f = std::nextafter(f, 0.0f);
  if (static_cast<double>(f) == mag && lo != 0 && (lo > 0) != (hi > 0)) f = std::nextafter(f, 0.0f);
  if (f < std::numeric_limits<float>::min()) f = 0;  // the SPU flushes denormal results
  return hi < 0 ? -f : f;
}
inline float exact_sum(double x, double y) {
  const double hi = x + y, yv = hi - x, lo = (x - (hi - yv)) + (y - yv);
  return chop(hi, lo);
}
inline float sub(float a, float b) { return exact_sum(a, -static_cast<double>(b)); }
inline float mul(float a, float b) { return chop(static_cast<double>(a) * b); }
inline float fma(float a, float b, float c) { return exact_sum(static_cast<double>(a) * b, c); }
inline float fnms(float a, float b, float c) { return exact_sum(c, -(static_cast<double>(a) * b)); }
inline float div(float a, float b) { return chop(static_cast<double>(a) / b); }
inline float exp(float a) { return chop(std::exp(static_cast<double>(a))); }
}  // namespace spu

// std::min({a, b, c}) / std::max({a, b, c}) without the initializer-list loop; the
// same value (the first of equals, as min_element / max_element pick it).
template <typename Real>
inline Real min3(Real a, Real b, Real c) {
  return std::min(std::min(a, b), c);
}
template <typename Real>
inline Real max3(Real a, Real b, Real c) {
  return std::max(std::max(a, b), c);
}

template <bool Spe, typename Real>
inline Real op_sub(Real a, Real b) {
  if constexpr (Spe) return spu::sub(a, b);
  return a - b;
}
template <bool Spe, typename Real>
inline Real op_mul(Real a, Real b) {
  if constexpr (Spe) return spu::mul(a, b);
  return a * b;
}

// An integer difference in single precision (csflt on the SPU truncates; exact here anyway).
template <typename Real, bool Spe>
inline Real from_int(i64 v) {
  if constexpr (Spe) return spu::chop(static_cast<double>(v));
  return Real(v);
}

// A vertex rotated into the camera frame: snapped screen position, and the
// depth (orthographic: along the view axis from the mesh centre;
// perspective: 1/distance along the view axis) and the scalar.
template <typename Real>
struct PV {
  int32_t X, Y;
  Real z, s;
};

template <typename Real>
inline int side(const PV<Real>& a, const PV<Real>& b, i64 px, i64 py) {
  return side(a.X, a.Y, b.X, b.Y, px, py);
}

// Face-buffer entry: the exit face's depth and scalar as planes over the
// screen, about the face's lowest-numbered vertex (perspective: planes of
// 1/z and s/z, which are linear on the screen).
template <typename Real>
struct FaceCoef {
  uint64_t tag;  // the face buffer's stamp << 32 | key: one compare finds a hit
  int32_t X0, Y0;
  Real z0, s0, zx, sx, zy, sy;  // (z, s) pairs side by side: eval() does each pair in one SSE2 step
};

constexpr int8_t kSort3[8][3] = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1}, {0, 1, 2},
                                 {0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// Always inlined into the face-buffer miss path: as a call it took its six arguments and its
// 40-byte result through the stack (the walk ran 1.03-1.06x faster inlined).
template <typename Real, bool Persp, bool Spe = false>
__attribute__((always_inline)) inline FaceCoef<Real> face_coef(int32_t ia, const PV<Real>& a, int32_t ib,
                                                               const PV<Real>& b, int32_t ic, const PV<Real>& c) {
  // Sorted by vertex number, so the coefficients are a function of the face
  // alone (whichever cell and ray computed them).
  // The order of a face's vertex numbers is random and branches on it mispredict: the
  // three comparisons index kSort3, the result of compare-and-swap on slots (0,1), (1,2),
  // (0,1) for each outcome, ties included (codes 3 and 4 cannot occur).
  const PV<Real>* const p3[3] = {&a, &b, &c};
  const int8_t* o = kSort3[(ia > ib) | (ib > ic) << 1 | (ia > ic) << 2];
  const PV<Real>* v[3] = {p3[o[0]], p3[o[1]], p3[o[2]]};
  const Real dx1 = from_int<Real, Spe>(i64(v[1]->X) - v[0]->X), dy1 = from_int<Real, Spe>(i64(v[1]->Y) - v[0]->Y);
  const Real dx2 = from_int<Real, Spe>(i64(v[2]->X) - v[0]->X), dy2 = from_int<Real, Spe>(i64(v[2]->Y) - v[0]->Y);
  FaceCoef<Real> f;
  f.X0 = v[0]->X;
  f.Y0 = v[0]->Y;
  if constexpr (Spe) {  // SPU order: fm, then fnms (the second product unrounded); truncated
    const float det = spu::fnms(dy1, dx2, spu::mul(dx1, dy2));
    const float inv = det != 0 ? spu::div(1.0f, det) : 0.0f;
    auto plane = [&](float f0, float f1, float f2, float& c0, float& cx, float& cy) {
      const float d1 = spu::sub(f1, f0), d2 = spu::sub(f2, f0);
      c0 = f0;
      cx = spu::mul(spu::fnms(d2, dy1, spu::mul(d1, dy2)), inv);
      cy = spu::mul(spu::fnms(d1, dx2, spu::mul(d2, dx1)), inv);
    };
    plane(v[0]->z, v[1]->z, v[2]->z, f.z0, f.zx, f.zy);
    plane(v[0]->s, v[1]->s, v[2]->s, f.s0, f.sx, f.sy);
    return f;
  }
  const Real det = dx1 * dy2 - dy1 * dx2;
  const Real inv = det != 0 ? Real(1) / det : Real(0);
  if constexpr (std::is_same_v<Real, float> && !Persp) {
    // The z and s planes as the two low lanes of one register: per lane the operations of
    // the scalar plane() below, in its order (the same bits). (z0, s0), (zx, sx) and
    // (zy, sy) sit side by side in FaceCoef as (z, s) do in PV.
    auto pair = [](const float* q) { return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q))); };
    auto store = [](float* q, __m128 x) { _mm_storel_epi64(reinterpret_cast<__m128i*>(q), _mm_castps_si128(x)); };
    const __m128 f0 = pair(&v[0]->z), d1 = _mm_sub_ps(pair(&v[1]->z), f0), d2 = _mm_sub_ps(pair(&v[2]->z), f0);
    const __m128 vinv = _mm_set1_ps(inv);
    store(&f.z0, f0);
    store(&f.zx, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(d1, _mm_set1_ps(dy2)), _mm_mul_ps(d2, _mm_set1_ps(dy1))), vinv));
    store(&f.zy, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(d2, _mm_set1_ps(dx1)), _mm_mul_ps(d1, _mm_set1_ps(dx2))), vinv));
    return f;
  }
  auto plane = [&](Real f0, Real f1, Real f2, Real& c0, Real& cx, Real& cy) {
    const Real d1 = f1 - f0, d2 = f2 - f0;
    c0 = f0;
    cx = (d1 * dy2 - d2 * dy1) * inv;
    cy = (d2 * dx1 - d1 * dx2) * inv;
  };
  plane(v[0]->z, v[1]->z, v[2]->z, f.z0, f.zx, f.zy);
  if (Persp)
    plane(v[0]->z * v[0]->s, v[1]->z * v[1]->s, v[2]->z * v[2]->s, f.s0, f.sx, f.sy);
  else
    plane(v[0]->s, v[1]->s, v[2]->s, f.s0, f.sx, f.sy);
  return f;
}

// Per-thread face buffer: direct-mapped, cleared per visible face by bumping
// a stamp. Entries are pure functions of the face, so hits never change a result.
template <typename Real>
struct FaceBuffer {
  std::vector<FaceCoef<Real>> e;
  uint32_t stamp = 1, shift = 32;
  long long lookups = 0, misses = 0;  // hits = lookups - misses (no count on the hit path)
  explicit FaceBuffer(int n) : e(size_t(n)) {
    for (auto& x : e) x.tag = 0;
    int b = 0;
    while ((1 << b) < n) ++b;
    shift = uint32_t(32 - b);
  }
  void clear() {
    if (++stamp == 0) {
      for (auto& x : e) x.tag = 0;
      stamp = 1;
    }
  }
};

// Lighting-integral tables over the normalised scalar: cumulative integrals
// T(s) of tau (per unit length) and G_c(s) of colour_c * tau, at kTableBins+1
// nodes, with each bin's slope so a value inside a bin is exact for the
// linear interpolant (and differences inside one bin never cancel). Node and
// slope of a bin sit together (32 bytes in float) so a cell touches few lines.
template <typename Real>
struct Bin {
  Real node[4];   // T, G_r, G_g, G_b at the bin's lower edge
  Real slope[4];  // their derivatives over the bin
};

template <typename Real>
struct Tables {
  std::vector<Bin<Real>> bin;   // kTableBins + 1 (the last repeats the slope)
  double colour_lipschitz = 0;  // largest |d colour / ds| of the TF
  // Scalars below zero_below lie in bins whose cumulative integrals and slopes
  // are all zero (the TF's transparent range at the bottom): a cell whose
  // two scalars are both below it has kappa = alpha = 0 and no emission, and
  // adding its (signed) zeros leaves the pixel's sums bit for bit as they
  // are, so the walk skips its lighting integral. A multiple of 1/kTableBins,
  // so s < zero_below implies that s's bin (int(s * kTableBins), exact) is below.
  Real zero_below = 0;
  explicit Tables(const TransferFunction& tf) {
    const int n = kTableBins;
    // Opacity is capped just below 1 so tau stays finite (an opacity of
    // exactly 1 would make a single point opaque); 1 - 1e-6 per unit length.
    constexpr double kMaxAlpha = 1.0 - 1e-6;
    auto tau = [&](double s) { return -std::log1p(-std::min(tf.opacity(s), kMaxAlpha)); };
    std::vector<double> cuts;  // TF control points: the integrand is smooth between them
    for (const auto& p : tf.opacity.points()) cuts.push_back(p.first);
    for (const auto& c : tf.color)
      for (const auto& p : c.points()) cuts.push_back(p.first);
    std::sort(cuts.begin(), cuts.end());
    // 5-point Gauss-Legendre on each smooth piece of each bin (exact to
    // rounding for the piecewise-linear colour times a smooth tau).
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                 0.2369268850561891};
    std::vector<double> cum(4 * size_t(n + 1), 0.0);
    std::vector<double> edges;
    for (int i = 0; i < n; ++i) {
      const double a = double(i) / n, b = double(i + 1) / n;
      edges.assign(1, a);
      for (double c : cuts)
        if (c > a && c < b) edges.push_back(c);
      edges.push_back(b);
      double acc[4] = {0, 0, 0, 0};
      for (size_t e = 0; e + 1 < edges.size(); ++e) {
        const double lo = edges[e], hi = edges[e + 1], h = (hi - lo) / 2, m = (hi + lo) / 2;
        for (int q = 0; q < 5; ++q) {
          const double s = m + h * gx[q], t = tau(s), w = gw[q] * h;
          acc[0] += w * t;
          for (int c = 0; c < 3; ++c) acc[c + 1] += w * t * tf.color[size_t(c)](s);
        }
      }
      for (int c = 0; c < 4; ++c) cum[4 * size_t(i + 1) + size_t(c)] = cum[4 * size_t(i) + size_t(c)] + acc[c];
    }
    bin.resize(size_t(n) + 1);
    for (int i = 0; i <= n; ++i)
      for (int c = 0; c < 4; ++c) {
        const size_t k = 4 * size_t(i) + size_t(c);
        bin[size_t(i)].node[c] = Real(cum[k]);
        bin[size_t(i)].slope[c] = i < n ? Real((cum[k + 4] - cum[k]) * n) : bin[size_t(i) - 1].slope[c];
      }
    for (const auto& c : tf.color) {
      const auto& p = c.points();
      for (size_t i = 1; i < p.size(); ++i)
        colour_lipschitz =
            std::max(colour_lipschitz, std::fabs((p[i].second - p[i - 1].second) / (p[i].first - p[i - 1].first)));
    }
    int z = 0;
    auto zero = [&](int i) {
      for (int c = 0; c < 4; ++c)
        if (bin[size_t(i)].node[c] != 0 || bin[size_t(i)].slope[c] != 0) return false;
      return true;
    };
    while (z < n && zero(z) && zero(z + 1)) ++z;
    zero_below = Real(z) / Real(n);
  }
  size_t bytes() const { return bin.capacity() * sizeof(Bin<Real>); }
};

// phi = (1 - e^-kappa) / kappa: the emission of a segment of optical depth
// kappa whose colour is the opacity-weighted mean colour; alpha = 1 - e^-kappa.
// A series below 1/64 (truncation < kappa^4/120 < 2e-9) avoids the
// cancellation of 1 - e^-kappa.
template <typename Real>
inline Real emission_factor(Real kappa, Real& alpha) {
  Real phi;
  if (kappa < Real(1.0 / 64)) {
    phi = Real(1) - kappa * (Real(0.5) - kappa * (Real(1.0 / 6) - kappa * Real(1.0 / 24)));
    alpha = kappa * phi;
  } else {
    alpha = Real(1) - std::exp(-kappa);
    phi = alpha / kappa;
  }
  return phi;
}

// One cell's contribution: optical depth kappa, opacity alpha, emitted colour.
template <typename Real>
struct CellLight {
  Real alpha, kappa, e[3];
};

template <typename Real, bool Spe = false>
inline CellLight<Real> integrate_cell(const Tables<Real>& tb, Real s0, Real s1, Real len_units) {
  constexpr Real kN = Real(kTableBins);
  // Scalars are in [0,1] (L_v is normalised and faces interpolate within their vertices' range).
  const int i0 = std::min(kTableBins - 1, int(s0 * kN)), i1 = std::min(kTableBins - 1, int(s1 * kN));
  Real d[4];  // means of tau and colour * tau over the scalar range [s0, s1]
  if (i0 == i1) {
    const Bin<Real>& b = tb.bin[size_t(i0)];
    for (int c = 0; c < 4; ++c) d[c] = b.slope[c];
  } else {
    // Partial bins at both ends plus whole bins between: no cancellation
    // between nearly equal cumulative values when the range is short.
    const bool up = s0 < s1;
    const Real slo = up ? s0 : s1, shi = up ? s1 : s0;
    const int ilo = up ? i0 : i1, ihi = up ? i1 : i0;
    const Bin<Real>&bl = tb.bin[size_t(ilo)], &bn = tb.bin[size_t(ilo) + 1], &bh = tb.bin[size_t(ihi)];
    if constexpr (Spe) {  // fma, fma, fm; truncated
      const float wlo = spu::sub(float(ilo + 1) / kN, slo), whi = spu::sub(shi, float(ihi) / kN);
      const float inv = spu::div(1.0f, spu::sub(shi, slo));
      for (int c = 0; c < 4; ++c)
        d[c] = spu::mul(spu::fma(bh.slope[c], whi, spu::fma(bl.slope[c], wlo, spu::sub(bh.node[c], bn.node[c]))), inv);
    } else {
      const Real wlo = Real(ilo + 1) / kN - slo, whi = shi - Real(ihi) / kN, inv = Real(1) / (shi - slo);
      for (int c = 0; c < 4; ++c) d[c] = (bl.slope[c] * wlo + (bh.node[c] - bn.node[c]) + bh.slope[c] * whi) * inv;
    }
  }
  CellLight<Real> r;
  if constexpr (Spe) {
    r.kappa = spu::mul(len_units, d[0]);
    float phi;
    if (r.kappa < float(1.0 / 64)) {  // Horner with fnms
      phi = spu::fnms(r.kappa, spu::fnms(r.kappa, spu::fnms(r.kappa, float(1.0 / 24), float(1.0 / 6)), 0.5f), 1.0f);
      r.alpha = spu::mul(r.kappa, phi);
    } else {
      r.alpha = spu::sub(1.0f, spu::exp(-r.kappa));
      phi = spu::div(r.alpha, r.kappa);
    }
    for (int c = 0; c < 3; ++c) r.e[c] = spu::mul(spu::mul(len_units, d[c + 1]), phi);
    return r;
  }
  r.kappa = len_units * d[0];
  const Real phi = emission_factor(r.kappa, r.alpha);
  for (int c = 0; c < 3; ++c) r.e[c] = len_units * d[c + 1] * phi;
  return r;
}

// integrate_cell<float> (IEEE) with the four channels in one SSE2 register, lane c
// computed by the same single-precision operations in the same order as the scalar
// code (the baseline ISA has no FMA to fuse them): the same bits. e: lanes 1-3 the
// emitted colour (lane 0 is not used).
struct CellLightSse {
  float alpha, kappa;
  __m128 e;
};
// The table bin of a scalar, as integrate_cell computes it.
inline int table_bin(float s) { return std::min(kTableBins - 1, int(s * float(kTableBins))); }
// i0, i1: table_bin(s0), table_bin(s1) (a walk carries a cell's exit bin to the next cell).
inline CellLightSse integrate_cell_sse(const Tables<float>& tb, float s0, float s1, int i0, int i1, float len_units) {
  constexpr float kN = float(kTableBins);
  // Both cases computed and one selected, no branch: which one a cell takes is data-dependent
  // (one bin on one cell in six) and the branch mispredicted on most of those. The two-bin
  // value of a one-bin cell (possibly 0/0) is discarded. Where the bins differ, s0 != s1, so
  // min / max give the ordered pair however they treat ties.
  const float slo = std::min(s0, s1), shi = std::max(s0, s1);
  const int ilo = std::min(i0, i1), ihi = std::max(i0, i1);
  const Bin<float>&bl = tb.bin[size_t(ilo)], &bn = tb.bin[size_t(ilo) + 1], &bh = tb.bin[size_t(ihi)];
  const float wlo = float(ilo + 1) / kN - slo, whi = shi - float(ihi) / kN, inv = 1.0f / (shi - slo);
  const __m128 t = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(bl.slope), _mm_set1_ps(wlo)),
                              _mm_sub_ps(_mm_loadu_ps(bh.node), _mm_loadu_ps(bn.node)));
  const __m128 two = _mm_mul_ps(_mm_add_ps(t, _mm_mul_ps(_mm_loadu_ps(bh.slope), _mm_set1_ps(whi))), _mm_set1_ps(inv));
  const __m128 one = _mm_castsi128_ps(_mm_set1_epi32(-int(i0 == i1)));
  const __m128 d = _mm_or_ps(_mm_and_ps(one, _mm_loadu_ps(bl.slope)), _mm_andnot_ps(one, two));
  CellLightSse r;
  r.kappa = len_units * _mm_cvtss_f32(d);
  const float phi = emission_factor(r.kappa, r.alpha);
  r.e = _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(len_units), d), _mm_set1_ps(phi));
  return r;
}

struct Visible {
  uint32_t ext;            // index into L_ext
  int32_t va, vb, vc;      // outward vertex order
  int32_t u0, v0, u1, v1;  // pixel range (inclusive) of the covered pixel centres
};

template <typename Real>
struct SegRec {
  double depth;  // entry depth, for depth ordering
  uint32_t vis;  // visible-face index: tie-break
  Real rgba[4];  // composite: colour and opacity; mip: max in [0]; weighted sum: integral in [0]
  Real bound;    // lighting-integral error bound of the segment
};

template <typename Real, bool Persp, bool Spe = false>
class Renderer {
 public:
  Renderer(const TetMesh& m, const RenderParams& p, const VfrayParams& vp)
      : m_(m), p_(p), vp_(vp), frame_(frame_volume(m)), cam_(frame_, p.view), tables_(p.tf) {
    p.validate();
    vp.validate();
    if (p.bit_accurate) throw param_error("vfray has no bit-accurate datapath (use the float or double path)");
    if (p.shading) throw param_error("vfray renders emission and absorption only: turn shading off");
    if (p.depth_cue > 0) throw param_error("vfray does not support depth cueing");
    if (p.tf.gradient_opacity.points().size() != 1 || p.tf.gradient_opacity.points()[0].second != 1.0)
      throw param_error("vfray does not support gradient opacity");
    if (p.projection != Projection::kComposite && p.projection != Projection::kMip &&
        p.projection != Projection::kWeightedSum)
      throw param_error(std::string("vfray supports the composite, mip and weighted-sum projections, not ") +
                        vrw::to_string(p.projection));
    if (Spe && (Persp || p.projection != Projection::kComposite))
      throw param_error("vfray: the spe float mode renders the composite projection of an orthographic view");
    if (m.lc_links.size() != 4 * m.lc.size())
      throw param_error("vfray: mesh " + m.name + " has no cell links (build it with finish_mesh)");
    links_ = m.lc_links.data();
    inv_unit_ = 1.0 / m.unit_length;
    W_ = p.view.width;
    H_ = p.view.height;
    tiles_x_ = (W_ + kTile - 1) / kTile;
    tiles_y_ = (H_ + kTile - 1) / kTile;
  }

  // Rotate and project L_v (the paper's "rotate the data").
  void project(int threads) {
    const auto t0 = std::chrono::steady_clock::now();
    pv_.resize(m_.lv.size());
    const Vec3 eye = cam_.eye(), r = cam_.right(), d = cam_.down(), f = cam_.forward(), centre = cam_.centre();
    const double ps = cam_.pixel_size();
    const double dist = length(centre - eye);
    const double sp = ps / dist;  // perspective: screen units per pixel at unit depth
    const double zc0 = dot(centre - eye, f);
    const Vec3 o{m_.bbox_min[0], m_.bbox_min[1], m_.bbox_min[2]};
    bool range_ok = true;
    const int nv = int(m_.lv.size());
    parallel_tiles(nv, 1, 65536, threads, [&](int, int x0, int, int x1, int) {
      bool ok = true;
      for (int i = x0; i < x1; ++i) {
        const Vertex& q = m_.lv[size_t(i)];
        const Vec3 c = Vec3(q.x, q.y, q.z) - o - eye;
        const double xr = dot(c, r), yd = dot(c, d), zf = dot(c, f);
        double xp, yp;
        PV<Real>& out = pv_[size_t(i)];
        if (Persp) {
          xp = xr / zf / sp + W_ / 2.0;
          yp = yd / zf / sp + H_ / 2.0;
          out.z = Real(1.0 / zf);
          ok &= zf > 0;
        } else {
          xp = xr / ps + W_ / 2.0;
          yp = yd / ps + H_ / 2.0;
          out.z = Real(zf - zc0);
        }
        const double X = std::nearbyint(xp * double(kSub)), Y = std::nearbyint(yp * double(kSub));
        ok &= std::fabs(X) < kMaxCoord && std::fabs(Y) < kMaxCoord;
        out.X = ok ? int32_t(X) : 0;
        out.Y = ok ? int32_t(Y) : 0;
        out.s = Real(q.s);
      }
      if (!ok) range_ok = false;  // benign race: only ever set to false
    });
    if (!range_ok)
      throw param_error(Persp ? "perspective view: the mesh reaches behind the eye or too far off screen"
                              : "view too close: projected vertices lie more than 262144 pixels off centre");
    ortho_depth0_ = zc0;
    persp_sp_ = sp;
    project_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Visible faces: external faces whose outward normal faces the viewer, i.e.
  // whose outward-ordered projection winds negatively (clockwise with y down);
  // exact, so a face seen edge-on is never half visible. Binned into tiles.
  void find_visible() {
    const auto t0 = std::chrono::steady_clock::now();
    vis_.clear();
    for (size_t e = 0; e < m_.lext.size(); ++e) {
      const ExtFace f = m_.lext[e];
      const Cell& c = m_.lc[f.cell()];
      const int* lv = kFaceVerts[f.face()];
      int32_t va = c.v[size_t(lv[0])], vb = c.v[size_t(lv[1])], vc = c.v[size_t(lv[2])];
      if (f.flipped()) std::swap(vb, vc);
      const PV<Real>&A = pv_[size_t(va)], &B = pv_[size_t(vb)], &C = pv_[size_t(vc)];
      const i64 area = (i64(B.X) - A.X) * (i64(C.Y) - A.Y) - (i64(B.Y) - A.Y) * (i64(C.X) - A.X);
      if (area >= 0) continue;
      const i64 xmin = std::min({A.X, B.X, C.X}), xmax = std::max({A.X, B.X, C.X});
      const i64 ymin = std::min({A.Y, B.Y, C.Y}), ymax = std::max({A.Y, B.Y, C.Y});
      // Pixel u's centre is at u*kSub + kHalf.
      auto first = [](i64 lo) { return lo - kHalf >= 0 ? (lo - kHalf + kSub - 1) / kSub : -((kHalf - lo) / kSub); };
      auto last = [](i64 hi) { return hi - kHalf >= 0 ? (hi - kHalf) / kSub : -((kHalf - hi + kSub - 1) / kSub); };
      const i64 u0 = std::max<i64>(0, first(xmin)), u1 = std::min<i64>(W_ - 1, last(xmax));
      const i64 v0 = std::max<i64>(0, first(ymin)), v1 = std::min<i64>(H_ - 1, last(ymax));
      if (u0 > u1 || v0 > v1) continue;
      vis_.push_back({uint32_t(e), va, vb, vc, int32_t(u0), int32_t(v0), int32_t(u1), int32_t(v1)});
    }
    const size_t nt = size_t(tiles_x_) * tiles_y_;
    bin_start_.assign(nt + 1, 0);
    for (const Visible& v : vis_)
      for (int ty = v.v0 / kTile; ty <= v.v1 / kTile; ++ty)
        for (int tx = v.u0 / kTile; tx <= v.u1 / kTile; ++tx) ++bin_start_[size_t(ty) * tiles_x_ + tx + 1];
    for (size_t i = 0; i < nt; ++i) bin_start_[i + 1] += bin_start_[i];
    bins_.resize(bin_start_[nt]);
    std::vector<uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
    for (size_t i = 0; i < vis_.size(); ++i) {
      const Visible& v = vis_[i];
      for (int ty = v.v0 / kTile; ty <= v.v1 / kTile; ++ty)
        for (int tx = v.u0 / kTile; tx <= v.u1 / kTile; ++tx) bins_[fill[size_t(ty) * tiles_x_ + tx]++] = uint32_t(i);
    }
    visible_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  struct ThreadState {
    FaceBuffer<Real> fb;
    FaceCoef<Real> scratch;  // coef()'s result without a face buffer
    std::vector<SegRec<Real>> first;
    std::vector<uint8_t> count;
    std::vector<std::pair<int, SegRec<Real>>> overflow;
    std::vector<SegRec<Real>> sort_buf;
    VfrayStats st;
    explicit ThreadState(int fbn) : fb(std::max(fbn, 1)), first(kTile * kTile), count(kTile * kTile) {}
  };

  Image render(VfrayStats* stats) {
    const int threads = resolve_threads(p_.threads);
    project(threads);
    find_visible();
    const auto t0 = std::chrono::steady_clock::now();
    Image img(W_, H_);
    std::vector<ThreadState> ts;
    ts.reserve(size_t(threads));
    for (int t = 0; t < threads; ++t) ts.emplace_back(vp_.face_buffer);
    parallel_tiles(
        W_, H_, kTile, threads,
        [&](int t, int x0, int y0, int x1, int y1) { render_tile(ts[size_t(t)], img, x0, y0, x1, y1); }, p_.progress);
    if (stats) {
      VfrayStats s;
      size_t overflow_bytes = 0;
      for (const auto& t : ts) {
        s.base.add(t.st.base);
        s.visible_set_pixels += t.st.visible_set_pixels;
        s.segments += t.st.segments;
        s.multi_segment_pixels += t.st.multi_segment_pixels;
        s.face_buffer_hits += t.fb.lookups - t.fb.misses;
        s.face_buffer_misses += t.fb.misses;
        s.walk_failures += t.st.walk_failures;
        s.max_cells_per_segment = std::max(s.max_cells_per_segment, t.st.max_cells_per_segment);
        s.lighting_error_bound = std::max(s.lighting_error_bound, t.st.lighting_error_bound);
        overflow_bytes += t.overflow.capacity() * sizeof(t.overflow[0]) + t.sort_buf.capacity() * sizeof(SegRec<Real>) +
                          t.first.capacity() * sizeof(SegRec<Real>) + t.count.capacity();
      }
      s.visible_faces = (long long)vis_.size();
      s.project_seconds = project_seconds_;
      s.visible_seconds = visible_seconds_;
      s.walk_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      s.bytes_lv = m_.bytes_lv();
      s.bytes_lc = m_.bytes_lc();
      s.bytes_lc_links = m_.bytes_lc_links();
      s.bytes_lext = m_.bytes_lext();
      s.bytes_projected = pv_.capacity() * sizeof(PV<Real>);
      s.bytes_visible =
          vis_.capacity() * sizeof(Visible) + (bins_.capacity() + bin_start_.capacity()) * sizeof(uint32_t);
      s.bytes_face_buffer =
          vp_.face_buffer > 0 ? size_t(threads) * size_t(vp_.face_buffer) * sizeof(FaceCoef<Real>) : 0;
      s.bytes_tables = tables_.bytes();
      s.bytes_segments = overflow_bytes;
      s.bytes_image = img.rgba.capacity() * sizeof(float);
      *stats = s;
    }
    return img;
  }

  Trace trace(int x, int y) {
    if (x < 0 || y < 0 || x >= W_ || y >= H_)
      throw param_error("--pixel " + std::to_string(x) + " " + std::to_string(y) + " is outside the " +
                        std::to_string(W_) + "x" + std::to_string(H_) + " image");
    project(resolve_threads(p_.threads));
    find_visible();
    ThreadState ts(vp_.face_buffer);
    Trace tr;
    tr.x = x;
    tr.y = y;
    const i64 px = i64(x) * kSub + kHalf, py = i64(y) * kSub + kHalf;
    const size_t tile = size_t(y / kTile) * tiles_x_ + x / kTile;
    std::vector<std::pair<SegRec<Real>, TraceSegment>> found;
    for (uint32_t b = bin_start_[tile]; b < bin_start_[tile + 1]; ++b) {
      const Visible& v = vis_[bins_[b]];
      if (!covers(v, px, py)) continue;
      ts.fb.clear();
      TraceSegment seg;
      seg.entry_face = int(v.ext);
      SegRec<Real> rec;
      rec.vis = bins_[b];
      if (p_.projection == Projection::kComposite)
        walk<true, true>(ts, v, x, y, px, py, rec, &seg);
      else
        walk<true, false>(ts, v, x, y, px, py, rec, &seg);
      for (int c = 0; c < 4; ++c) seg.rgba[c] = float(rec.rgba[c]);
      found.emplace_back(rec, std::move(seg));
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return a.first.depth != b.first.depth ? a.first.depth < b.first.depth : a.first.vis < b.first.vis;
    });
    std::vector<SegRec<Real>> recs;
    for (auto& f : found) {
      recs.push_back(f.first);
      tr.segments.push_back(std::move(f.second));
    }
    finish_pixel(recs.data(), int(recs.size()), tr.rgba, ts.st);
    return tr;
  }

 private:
  bool covers(const Visible& v, i64 px, i64 py) const {
    // Front-facing faces wind negatively: inside means all three sides are -1.
    const PV<Real>&A = pv_[size_t(v.va)], &B = pv_[size_t(v.vb)], &C = pv_[size_t(v.vc)];
    return side(A, B, px, py) < 0 && side(B, C, px, py) < 0 && side(C, A, px, py) < 0;
  }

  void render_tile(ThreadState& ts, Image& img, int x0, int y0, int x1, int y1) {
    const size_t tile = size_t(y0 / kTile) * tiles_x_ + x0 / kTile;
    std::fill(ts.count.begin(), ts.count.end(), 0);
    ts.overflow.clear();
    const bool composite = p_.projection == Projection::kComposite;
    for (uint32_t b = bin_start_[tile]; b < bin_start_[tile + 1]; ++b) {
      const Visible& v = vis_[bins_[b]];
      ts.fb.clear();  // Algorithm 1, line 12: the face buffer is per visible face
      const int u0 = std::max(v.u0, x0), u1 = std::min(v.u1, x1 - 1);
      const int w0 = std::max(v.v0, y0), w1 = std::min(v.v1, y1 - 1);
      for (int y = w0; y <= w1; ++y)
        for (int x = u0; x <= u1; ++x) {
          const i64 px = i64(x) * kSub + kHalf, py = i64(y) * kSub + kHalf;
          if (!covers(v, px, py)) continue;
          ++ts.st.visible_set_pixels;
          SegRec<Real> rec;
          rec.vis = bins_[b];
          if (composite)
            walk<false, true>(ts, v, x, y, px, py, rec, nullptr);
          else
            walk<false, false>(ts, v, x, y, px, py, rec, nullptr);
          const int local = (y - y0) * kTile + (x - x0);
          if (ts.count[size_t(local)] == 0)
            ts.first[size_t(local)] = rec;
          else
            ts.overflow.emplace_back(local, rec);
          if (ts.count[size_t(local)] < 255) ++ts.count[size_t(local)];
        }
    }
    // Several segments per pixel (non-convex meshes): gather, depth order, composite.
    if (!ts.overflow.empty())
      std::stable_sort(ts.overflow.begin(), ts.overflow.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t ov = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const int local = (y - y0) * kTile + (x - x0);
        float* out = img.px(x, y);
        const int n = ts.count[size_t(local)];
        if (n == 0) continue;
        if (n == 1) {
          finish_pixel(&ts.first[size_t(local)], 1, out, ts.st);
          continue;
        }
        ts.sort_buf.clear();
        ts.sort_buf.push_back(ts.first[size_t(local)]);
        while (ov < ts.overflow.size() && ts.overflow[ov].first < local) ++ov;
        while (ov < ts.overflow.size() && ts.overflow[ov].first == local)
          ts.sort_buf.push_back(ts.overflow[ov++].second);
        std::sort(ts.sort_buf.begin(), ts.sort_buf.end(), [](const SegRec<Real>& a, const SegRec<Real>& b) {
          return a.depth != b.depth ? a.depth < b.depth : a.vis < b.vis;
        });
        finish_pixel(ts.sort_buf.data(), int(ts.sort_buf.size()), out, ts.st);
      }
  }

  template <typename S>
  void finish_pixel(const SegRec<Real>* s, int n, float* out, S& st) const {
    out[0] = out[1] = out[2] = out[3] = 0;
    if (n == 0) return;
    ++st.base.rays;
    st.segments += n;
    if (n > 1) ++st.multi_segment_pixels;
    if (p_.projection == Projection::kMip) {
      Real v = 0;
      for (int i = 0; i < n; ++i) v = std::max(v, s[i].rgba[0]);
      out[0] = out[1] = out[2] = float(v);
      out[3] = 1;
      return;
    }
    if (p_.projection == Projection::kWeightedSum) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += double(s[i].rgba[0]);
      const float x = float(std::min(1.0, p_.xray_gain * sum / cam_.diagonal()));
      out[0] = out[1] = out[2] = x;
      out[3] = 1;
      return;
    }
    // Segments in depth order, "over" front to back.
    Real C[3] = {0, 0, 0}, A = 0, bound = 0;
    for (int i = 0; i < n && A < Real(p_.ert_threshold); ++i) {
      const Real w = Real(1) - A;
      for (int c = 0; c < 3; ++c) C[c] += w * s[i].rgba[c];
      A += w * s[i].rgba[3];
      bound += w * s[i].bound;
    }
    for (int c = 0; c < 3; ++c) out[c] = float(C[c]);
    out[3] = float(A);
    st.lighting_error_bound = std::max(st.lighting_error_bound, double(bound));
  }

  // Algorithm 1, lines 3-11, for the ray through pixel (x, y) entering the
  // mesh through visible face v: FindNextFace, exit point from the face
  // buffer, lighting integral, repeat until the ray leaves the mesh (or is opaque); the
  // integrals in batches of kLightBatch cells behind the walk (see pending below).
  // One ray at a time on purpose: 2-8 rays walked at once per thread (a state each, stepped in
  // turn, the next cell entered half a round ahead so its line and vertex are prefetched) ran
  // slower, Blunt Fin 512^2 0.44 -> 0.49-0.52 s CPU: the states live in memory (+17-31 %
  // instructions), and the cell-to-cell chain is short, its data in L2 (a simulated 32 KiB L1
  // and 512 KiB L2: 1.8 and 0.02 misses per cell), so there is little to overlap.
  // Batches of 4, 8, 16 and 32 cells ran within 1.5 % of each other (Blunt Fin 512^2); 8 bounds
  // what a ray that turns opaque walks in vain.
  static constexpr int kLightBatch = 8;
  template <bool kTrace, bool kComposite>  // kComposite: p_.projection is composite (a constant in the walk)
  void walk(ThreadState& ts, const Visible& v, int x, int y, i64 px, i64 py, SegRec<Real>& rec, TraceSegment* tr) {
    const ExtFace ef = m_.lext[v.ext];
    int32_t t = int32_t(ef.cell());
    const Cell* cell = &m_.lc[size_t(t)];
    // The entry face (outward order) as three slots: global vertex, local
    // index in the current cell, projected vertex; j = the opposite vertex.
    const int32_t g[3] = {v.va, v.vb, v.vc};
    uint32_t lp = 0;  // the slots of P[0..2] in the current cell, two bits each
    for (int i = 0; i < 4; ++i)
      for (int q = 0; q < 3; ++q)
        if (cell->v[size_t(i)] == g[q]) lp |= uint32_t(i) << (2 * q);
    int j = ef.face();
    PV<Real> P[3] = {pv_[size_t(g[0])], pv_[size_t(g[1])], pv_[size_t(g[2])]};
    FaceLookup fl(ts, vp_.face_buffer > 0);
    // Entry point on the visible face.
    Real z_in, s_in;
    {
      const FaceCoef<Real> f = coef(fl, uint32_t(t) * 4 + uint32_t(j), g[0], P[0], g[1], P[1], g[2], P[2]);
      eval(f, P[0], P[1], P[2], px, py, z_in, s_in);
    }
    Real tfac = 1;
    if (Persp) {
      const double xs = (double(px) / kSub - W_ / 2.0) * persp_sp_, ys = (double(py) / kSub - H_ / 2.0) * persp_sp_;
      tfac = Real(std::sqrt(1 + xs * xs + ys * ys));
    }
    rec.depth = Persp ? 1.0 / double(z_in) : double(z_in);
    Real Cc[3] = {0, 0, 0}, Aa = 0, bound = 0, vmax = s_in, xsum = 0;
    constexpr bool kSse = std::is_same_v<Real, float> && !Spe;
    __m128 Cv = _mm_setzero_ps();  // kSse: Cc in lanes 1-3, as CellLightSse::e
    constexpr bool composite = kComposite;
    const Real ert = Real(p_.ert_threshold);
    const Real lip = Real(tables_.colour_lipschitz);
    const Real zero_below = vp_.skip_transparent ? tables_.zero_below : Real(0);
    long long skipped = 0;
    const Real inv_unit = Real(inv_unit_);
    long long cells = 0;
    const long long max_cells = (long long)m_.lc.size();
    bool failed = false;
    long long walked = 0;  // cells walked; cells: those integrated (fewer when the ray turns opaque)
    // The lighting integrals run in batches behind the walk, over the cells it has left
    // (their exit scalar and length; a cell's entry scalar is the previous cell's exit).
    // Each integral is a long chain (a divide, then the series or exp) that the walk does
    // not need; done in the walk, the in-order retirement of each cell's chain held the
    // walk back (batched: 1.06-1.08x, Blunt Fin and Oxygen Post 512^2). Moving the exit
    // point's face-buffer lookup and plane evaluation into the batches as well ran 0.83x.
    // The integrals, accumulation, early termination and counts are those of integrating
    // each cell as it is left: the same operations in the same order. A ray that turns
    // opaque has walked up to kLightBatch - 1 cells further than it integrates (counted
    // as face-buffer lookups, never as samples).
    struct Pending {
      Real s_out, len;
    };
    Pending pending[kLightBatch];
    int n_pending = 0;
    Real s_light = s_in;                                  // the entry scalar of pending[0]
    int bin_in = kSse ? table_bin(float(s_in)) : 0;       // kSse: s_light's table bin
    const size_t trace0 = kTrace ? tr->steps.size() : 0;  // this walk's first trace step
    // Integrates the pending cells; true when the ray turns opaque (the rest are dropped).
    // last: the final pending cell is where the ray leaves the mesh (no early termination there).
    auto light = [&](bool last) {
      for (int q = 0; q < n_pending; ++q) {
        const Real s0 = s_light, s1 = pending[q].s_out, len = pending[q].len;
        s_light = s1;
        ++cells;
        Real alpha = 0;
        if (s0 < zero_below && s1 < zero_below) {
          ++skipped;  // transparent: alpha = 0, no emission (Tables::zero_below)
          if constexpr (kSse) bin_in = table_bin(s1);
        } else if constexpr (kSse) {
          const int bin_out = table_bin(s1);
          const CellLightSse L = integrate_cell_sse(tables_, s0, s1, bin_in, bin_out, len * inv_unit);
          bin_in = bin_out;
          const Real w = Real(1) - Aa;
          Cv = _mm_add_ps(Cv, _mm_mul_ps(_mm_set1_ps(w), L.e));  // Cc[c] += w * L.e[c]
          Aa += w * L.alpha;
          // std::min(1, x) as minss(x, 1), the same value without a branch (which mispredicted on
          // one cell in eight: with a steep TF x lands on either side of 1).
          bound +=
              w * L.kappa * L.alpha * _mm_cvtss_f32(_mm_min_ss(_mm_set_ss(std::fabs(s1 - s0) * lip), _mm_set_ss(1.0f)));
          alpha = L.alpha;
        } else {
          const CellLight<Real> L = integrate_cell<Real, Spe>(tables_, s0, s1, op_mul<Spe>(len, inv_unit));
          const Real w = Real(1) - Aa;  // the error bound's weight (and the IEEE path's)
          if constexpr (Spe) {          // fma: the products are not rounded
            const float ws = spu::sub(1.0f, Aa);
            for (int c = 0; c < 3; ++c) Cc[c] = spu::fma(ws, L.e[c], Cc[c]);
            Aa = spu::fma(ws, L.alpha, Aa);
          } else {
            for (int c = 0; c < 3; ++c) Cc[c] += w * L.e[c];
            Aa += w * L.alpha;
          }
          bound += w * L.kappa * L.alpha * std::min(Real(1), std::fabs(s1 - s0) * lip);
          alpha = L.alpha;
        }
        if (kTrace) {
          TraceStep& st = tr->steps[trace0 + size_t(cells) - 1];
          st.alpha = double(alpha);
          st.accumulated = double(Aa);
        }
        if (Aa >= ert && !(last && q == n_pending - 1)) {
          ++ts.st.base.early_terminated;
          if (kTrace) tr->steps.resize(trace0 + size_t(cells));
          return true;
        }
      }
      n_pending = 0;
      return false;
    };
    int32_t gk = cell->v[size_t(j)];
    // The walk ends (done) where the ray leaves the mesh (left) or on a failure (fail), after
    // the pending integrals, which may find the ray opaque first (then it did not fail). One
    // call of light(), at the top of the loop: called from each exit, it was not inlined.
    bool done = false, left = false, fail = false;
    for (;;) {
      if (composite && (n_pending == kLightBatch || done) && light(left)) break;  // opaque
      if (done) {
        failed = fail;
        break;
      }
      const PV<Real> K = pv_[size_t(gk)];
      {  // The next cell's opposite vertex, whichever face the ray leaves by (TetMesh::lc_links):
         // its projection is fetched while this cell is worked on, off the cell-to-cell chain.
        const uint64_t* ln = &links_[size_t(t) * 4];
        for (int q = 0; q < 4; ++q) __builtin_prefetch(&pv_[size_t(ln[q] >> 32)]);
      }
      // FindNextFace: the exit face is the one among the three faces at the
      // opposite vertex k whose two edges from k the ray passes on opposite
      // sides. The entry face runs with all sides -1, so face (k, P[i],
      // P[i+1]) is crossed iff side(k->P[i]) == -1 and side(k->P[i+1]) == +1;
      // with exact sides exactly one i qualifies. Table lookup, no branches.
      // The three orientations share the ray's offset from k; a zero (the ray
      // through an edge's line) takes side()'s tie-break, on the rare path.
      const i64 qx = px - K.X, qy = py - K.Y;
      const i64 o0 = (i64(P[0].X) - K.X) * qy - (i64(P[0].Y) - K.Y) * qx;
      const i64 o1 = (i64(P[1].X) - K.X) * qy - (i64(P[1].Y) - K.Y) * qx;
      const i64 o2 = (i64(P[2].X) - K.X) * qy - (i64(P[2].Y) - K.Y) * qx;
      // Sign bits; with no zero among them "positive" is "not negative".
      const int neg = int(uint64_t(o0) >> 63) | int(uint64_t(o1) >> 63) << 1 | int(uint64_t(o2) >> 63) << 2;
      int ex = kExitOfNeg[lp * 8 + uint32_t(neg)];
      if (__builtin_expect((o0 == 0) | (o1 == 0) | (o2 == 0), 0)) {
        const int s0 = side(K, P[0], px, py), s1 = side(K, P[1], px, py), s2 = side(K, P[2], px, py);
        const int ie = kExitTable[size_t((s0 < 0) | (s1 < 0) << 1 | (s2 < 0) << 2 | (s0 > 0) << 3 | (s1 > 0) << 4 |
                                         (s2 > 0) << 5)];
        ex = ie < 0 ? -1 : kExitOf[lp * 4 + uint32_t(ie)];
      }
      if (ex < 0) {  // impossible with exact sides on a valid mesh; counted, never hidden
        done = fail = true;
        continue;
      }
      const int i = ex & 3, i1 = ex >> 2 & 3;
      const int lx = ex >> 4 & 3, ly = ex >> 6 & 3, lopp = ex >> 8;  // lopp: the vertex opposite the exit face
      const int32_t gx = cell->v[size_t(lx)], gy = cell->v[size_t(ly)];
      const PV<Real> X = P[i], Y = P[i1];
      const int32_t next = cell->n[size_t(lopp)];
      if (next >= 0) __builtin_prefetch(&m_.lc[size_t(next)]);  // the next step's first load
      const FaceCoef<Real>& f = coef(fl, uint32_t(t) * 4 + uint32_t(lopp), gk, K, gx, X, gy, Y);
      Real z_out, s_out;
      eval(f, K, X, Y, px, py, z_out, s_out);
      Real len = Persp ? (Real(1) / z_out - Real(1) / z_in) * tfac : op_sub<Spe>(z_out, z_in);
      len = std::max(len, Real(0));  // negative only by rounding: the topology says the ray goes forward
      ++walked;
      if (composite) {
        pending[n_pending++] = {s_out, len};
      } else if (p_.projection == Projection::kMip) {
        vmax = std::max(vmax, s_out);
      } else {
        xsum += len * (s_in + s_out) * Real(0.5);
      }
      if (kTrace) {
        TraceStep st;
        st.cell = t;
        st.exit_face = lopp;
        st.next_cell = next;
        st.t_in = Persp ? double(tfac) / double(z_in) : double(z_in) + ortho_depth0_;
        st.t_out = Persp ? double(tfac) / double(z_out) : double(z_out) + ortho_depth0_;
        st.s_in = double(s_in);
        st.s_out = double(s_out);
        st.alpha = 0;
        st.accumulated = 0;
        tr->steps.push_back(st);
      }
      if (next < 0) {  // left the mesh
        done = left = true;
        continue;
      }
      if (walked > max_cells) {  // unreachable (the walk is a simple path); a guard, counted
        done = fail = true;
        continue;
      }
      // Enter the neighbour through face (k, x, y): the slots there of those three and of
      // the new opposite vertex, from L_c's links (TetMesh::lc_links).
      const uint64_t link = links_[size_t(t) * 4 + size_t(lopp)];
      const uint32_t code8 = uint32_t(link) & 255;
      gk = int32_t(link >> 32);
      const uint8_t* slot = &kSlotOf[code8 * 4];
      lp = uint32_t(slot[j]) | uint32_t(slot[lx]) << 2 | uint32_t(slot[ly]) << 4;
      j = slot[lopp];
      t = next;
      cell = &m_.lc[size_t(t)];
      P[0] = K, P[1] = X, P[2] = Y;
      z_in = z_out;
      s_in = s_out;
    }
    (void)x, (void)y;
    if (!composite) cells = walked;  // every cell walked is sampled
    ts.st.base.samples += cells;
    ts.st.base.skipped += skipped;
    if (fl.on) ts.fb.lookups += walked + 1;  // the entry face's and one exit face's a cell walked
    ts.fb.misses += fl.misses;
    ts.st.max_cells_per_segment = std::max(ts.st.max_cells_per_segment, cells);
    if (failed) ++ts.st.walk_failures;
    if (kTrace) tr->failed = failed;
    if (composite) {
      if constexpr (kSse) {
        alignas(16) float cv[4];
        _mm_store_ps(cv, Cv);
        for (int c = 0; c < 3; ++c) Cc[c] = cv[c + 1];
      }
      for (int c = 0; c < 3; ++c) rec.rgba[c] = Cc[c];
      rec.rgba[3] = Aa;
    } else {
      rec.rgba[0] = p_.projection == Projection::kMip ? vmax : xsum;
      rec.rgba[1] = rec.rgba[2] = rec.rgba[3] = 0;
    }
    rec.bound = bound;
  }

  // A walk's view of its thread's face buffer, in locals: the buffer's fields are not read
  // again through the thread state at every cell. Misses go back to the buffer at the walk's end.
  struct FaceLookup {
    FaceCoef<Real>* e;
    FaceCoef<Real>* scratch;  // no buffer: every face computed into this
    uint64_t stamp_hi;        // the buffer's stamp << 32
    uint32_t shift;
    bool on;
    long long misses = 0;
    explicit FaceLookup(ThreadState& ts, bool buffered)
        : e(ts.fb.e.data()),
          scratch(&ts.scratch),
          stamp_hi(uint64_t(ts.fb.stamp) << 32),
          shift(ts.fb.shift),
          on(buffered) {}
  };

  // A reference to the buffer entry (no buffer: to the thread's scratch entry), valid until the next call.
  static const FaceCoef<Real>& coef(FaceLookup& fl, uint32_t key, int32_t ia, const PV<Real>& a, int32_t ib,
                                    const PV<Real>& b, int32_t ic, const PV<Real>& c) {
    if (!fl.on) return *fl.scratch = face_coef<Real, Persp, Spe>(ia, a, ib, b, ic, c);
    FaceCoef<Real>& e = fl.e[(key * 2654435761u) >> fl.shift];
    const uint64_t tag = fl.stamp_hi | key;
    if (e.tag == tag) return e;
    ++fl.misses;
    e = face_coef<Real, Persp, Spe>(ia, a, ib, b, ic, c);
    e.tag = tag;
    return e;
  }

  // Depth and scalar of the face at the ray, clamped to the face's vertex
  // range (the ray is inside the face up to the 1/8192-pixel snap).
  void eval(const FaceCoef<Real>& f, const PV<Real>& a, const PV<Real>& b, const PV<Real>& c, i64 px, i64 py, Real& z,
            Real& s) const {
    const Real dx = from_int<Real, Spe>(px - f.X0), dy = from_int<Real, Spe>(py - f.Y0);
    if constexpr (Spe) {  // fma, fma
      z = spu::fma(f.zy, dy, spu::fma(f.zx, dx, f.z0));
      z = std::min(std::max(z, min3(a.z, b.z, c.z)), max3(a.z, b.z, c.z));
      const float q = spu::fma(f.sy, dy, spu::fma(f.sx, dx, f.s0));
      s = std::min(std::max(q, min3(a.s, b.s, c.s)), max3(a.s, b.s, c.s));
      return;
    }
    if constexpr (std::is_same_v<Real, float> && !Persp) {
      // z and s as the two low lanes: per lane the same operations as the scalar lines
      // below. std::min(p, q) is _mm_min_ps(q, p) and std::max(p, q) _mm_max_ps(q, p),
      // bit for bit (ties, signed zeros and NaNs included).
      auto pair = [](const float* p) { return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))); };
      const __m128 r = _mm_add_ps(_mm_add_ps(pair(&f.z0), _mm_mul_ps(pair(&f.zx), _mm_set1_ps(dx))),
                                  _mm_mul_ps(pair(&f.zy), _mm_set1_ps(dy)));
      const __m128 pa = pair(&a.z), pb = pair(&b.z), pc = pair(&c.z);
      const __m128 lo = _mm_min_ps(pc, _mm_min_ps(pb, pa)), hi = _mm_max_ps(pc, _mm_max_ps(pb, pa));
      const __m128 q = _mm_min_ps(hi, _mm_max_ps(lo, r));
      z = _mm_cvtss_f32(q);
      s = _mm_cvtss_f32(_mm_shuffle_ps(q, q, 1));
      return;
    }
    z = f.z0 + f.zx * dx + f.zy * dy;
    z = std::min(std::max(z, min3(a.z, b.z, c.z)), max3(a.z, b.z, c.z));
    Real q = f.s0 + f.sx * dx + f.sy * dy;
    if (Persp) q /= z;
    s = std::min(std::max(q, min3(a.s, b.s, c.s)), max3(a.s, b.s, c.s));
  }

  const TetMesh& m_;
  const RenderParams& p_;
  const VfrayParams& vp_;
  Volume frame_;
  Camera cam_;
  Tables<Real> tables_;
  double inv_unit_ = 1, ortho_depth0_ = 0, persp_sp_ = 1;
  int W_ = 0, H_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  const uint64_t* links_ = nullptr;  // m_.lc_links
  std::vector<PV<Real>> pv_;
  std::vector<Visible> vis_;
  std::vector<uint32_t> bin_start_, bins_;
  double project_seconds_ = 0, visible_seconds_ = 0;
};

template <typename F>
auto dispatch(const RenderParams& p, const VfrayParams& vp, F&& f) {
  if (vp.float_mode == FloatMode::kSpe) {
    vp.validate();
    if (p.view.perspective)
      throw param_error("vfray: the spe float mode renders the composite projection of an orthographic view");
    return f(static_cast<float*>(nullptr), std::false_type{}, std::true_type{});
  }
  if (vp.precision == Precision::kDouble) {
    if (p.view.perspective) return f(static_cast<double*>(nullptr), std::true_type{}, std::false_type{});
    return f(static_cast<double*>(nullptr), std::false_type{}, std::false_type{});
  }
  if (p.view.perspective) return f(static_cast<float*>(nullptr), std::true_type{}, std::false_type{});
  return f(static_cast<float*>(nullptr), std::false_type{}, std::false_type{});
}

}  // namespace

namespace {
double cpu_seconds() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
}  // namespace

Image render_vfray(const TetMesh& m, const RenderParams& p, const VfrayParams& vp, VfrayStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  Image img = dispatch(p, vp, [&](auto* real, auto persp, auto spe) {
    using Real = std::remove_pointer_t<decltype(real)>;
    Renderer<Real, decltype(persp)::value, decltype(spe)::value> r(m, p, vp);
    return r.render(stats);
  });
  if (stats) {
    stats->base.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->cpu_seconds = cpu_seconds() - c0;
  }
  return img;
}

Trace trace_pixel(const TetMesh& m, const RenderParams& p, const VfrayParams& vp, int x, int y) {
  return dispatch(p, vp, [&](auto* real, auto persp, auto spe) {
    using Real = std::remove_pointer_t<decltype(real)>;
    Renderer<Real, decltype(persp)::value, decltype(spe)::value> r(m, p, vp);
    return r.trace(x, y);
  });
}

}  // namespace vrw::vfray
