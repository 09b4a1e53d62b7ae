// TRILIN: sheared tri-linear interpolation between the top and bottom PRP.
//
// Continuous ray (a, b) at slice t lies between discrete rays i and i+1 of the
// top PRP row r and the bottom row r+1. Its slice sample is bilinear in that
// 2x2 square of the slice (u first, then w). Between slices (slice_samples
// S > 1) the sample at t + s/S is the linear interpolation, along the ray,
// of the ray's own slice samples at t and t+1: the interpolation cell is the
// parallelepiped sheared along the template, not the axis-aligned voxel cell
// (the "sheared" tri-linear interpolation; it needs only the voxels of the
// two discrete rays of each PRP, never a third ray). At S = 1 every sample
// lies on a slice and the interpolation is bilinear.
//
// One call computes a whole scanline plane of samples: rays a_min-B ..
// a_max+B (the border rays feed the ABC gradients of their neighbours), K
// samples each, plane[(a - a_min + B) * abc_plane_stride(K) + k] (abc.h).
//
// Bit-accurate stage (widths V = voxel_bits, W = weight_bits, F = pos_frac_bits):
//   U = a*2^F/B + t*DU,  i = U >> F,  fu = (U mod 2^F) >> (F - W)   (same for w, row r)
//   (perspective: DU -> DU(a), DW -> DW(b), the per-ray slopes of templates.h)
//   v = voxel >> (16 - V), 0 outside the volume
//   lerp(x, y, f) = x + (((y - x)*f + 2^(W-1)) >> W)
//   slice sample  = lerp(lerp(v[i][r], v[i+1][r], fu), lerp(v[i][r+1], v[i+1][r+1], fu), fw)
//   sample(t, s)  = lerp(slice(t), slice(t+1), ws[s]),  ws[s] = round(s*2^W/S); ws[0] = 0
// Samples stay V-bit unsigned.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/hybrid/leap.h"
#include "reference/hybrid/prp.h"
#include "reference/hybrid/templates.h"
#include "reference/vec.h"

namespace vrw {

inline int64_t trilin_lerp(int64_t a, int64_t b, int64_t w, int W) {
  return a + (((b - a) * w + (int64_t(1) << (W - 1))) >> W);
}

// The float slice sample from voxels v00, v10 (top beam, columns c, c+1) and
// v01, v11 (bottom beam): u first, then w, normalised to [0, 1]. The one
// formula of every float slice sample, so the vectorised, scalar and run
// (classified.h) paths agree.
inline float mix_slice(float v00, float v10, float v01, float v11, float fu, float fw) {
  constexpr float kInv = 1.0f / 65535.0f;
  const float x0 = v00 + (v10 - v00) * fu, x1 = v01 + (v11 - v01) * fu;
  return (x0 + (x1 - x0) * fw) * kInv;
}

// Along-ray weights ws[s], s = 0..S-1, W bits.
std::vector<int64_t> trilin_ray_weights(int S, int W);

// Bit-accurate scanline plane for scanline b (V-bit samples).
void trilin_plane_fixed(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, int voxel_bits, int weight_bits,
                        const std::vector<int64_t>& ws, std::vector<int32_t>& slice_tmp, std::vector<int32_t>& plane);
// Float scanline plane (values normalised to [0, 1]), slice-major (abc.h). With
// leap, the slice samples it calls dead (leap.h) are not interpolated: their
// values are left as they were (nothing reads them), and live[t*W + ia/64] bit
// ia%64 (W = ceil(rays/64), slice-major like the plane) says which slice
// samples t of ray ia are live (the samples t*S .. t*S+S-1).
// Slices t_begin .. t_end-1 only (t_end -1: to the last), so a caller can work on
// the rows already made while the plane is still in cache: calls must follow
// each other in order from t_begin 0 (which sizes the plane), and
// trilin_rows_ready(g, t_end) sample rows are complete after the call up to t_end.
void trilin_plane_float(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, std::vector<float>& slice_tmp,
                        std::vector<float>& plane, const HybridLeap* leap = nullptr,
                        std::vector<uint64_t>* live = nullptr, int t_begin = 0, int t_end = -1);
int trilin_rows_ready(const HybridGeometry& g, int t_end);

// The top PRP row r = floor(w) of scanline b at slice t (the bottom one is
// r + 1), w = b/B + dw(b)*t, and the fraction fw = w - r.
inline int trilin_row(const HybridGeometry& g, int b, int t, float& fw) {
  const double w = b * (1.0 / g.B) + g.ray_dw(b) * t, rf = floor_inline(w);
  fw = float(w - rf);
  return int(rf);
}

// Clears bits i0 .. i1 of a bit vector (bit i of word i/64).
inline void clear_bits(uint64_t* words, int i0, int i1) {
  for (int i = i0; i <= i1;) {
    const int b0 = i & 63, n = std::min(64 - b0, i1 - i + 1);
    words[i >> 6] &= ~(n == 64 ? ~uint64_t(0) : ((uint64_t(1) << n) - 1) << b0);
    i += n;
  }
}

// Slice t of scanline b for parallel views, the unit trilin_plane_float works
// in: ray a = q*B + p sits at u = q + y_p, y_p = p/B + du*t, so its column is
// q + floor(y_p) and its fraction that of y_p (one column offset and one
// fraction per phase p, as in the fixed path, where U mod 2^F is the same for
// every ray of a phase). Rays lo .. hi-1 have a column in [-1, n_u); the
// others read 0 (as do all when the slice's rows lie outside the volume).
class TrilinSlice {
 public:
  TrilinSlice(const HybridGeometry& g, BeamBuffer& buf, int b, int t, bool count);
  int lo = 0, hi = 0;
  int64_t col(int ia) const { return ((a0_ + ia) >> lb_) + cfp_[(a0_ + ia) & (B_ - 1)]; }  // non-decreasing in ia
  float sample(int ia) const;                      // the bilinear slice sample of ray ia, lo <= ia < hi
  void samples(int i0, int i1, float* out) const;  // out[ia] = sample(ia), ia = i0 .. i1 (B = 1: vectorised)
  // Leaping (leap.h, may be null: all live): the rays lo .. hi-1 in stretches
  // of columns all live or all dead, in order: live(i0, i1) or dead(i0, i1).
  template <class Live, class Dead>
  void stretches(const HybridLeap* leap, Live&& live, Dead&& dead) const;

 private:
  float edge(int64_t c, float fu) const;  // with the beams' bounds checked
  void fill() const {                     // a lazy BeamBuffer copies the beams on first use
    if (!filled_) buf_->fill(t_), filled_ = true;
  }
  BeamBuffer* buf_;
  mutable bool filled_ = false;
  const uint16_t *top_ = nullptr, *bot_ = nullptr;
  int nu_ = 0, a0_ = 0, B_ = 1, lb_ = 0, t_ = 0, r_ = 0;
  bool outside_ = false;
  float fw_ = 0;
  int64_t cfp_[16] = {};  // B <= 16 (HybridParams::validate)
  float fup_[16] = {};
};

template <class Live, class Dead>
void TrilinSlice::stretches(const HybridLeap* leap, Live&& live, Dead&& dead) const {
  const uint64_t* const row = leap && !outside_ ? leap->row(t_, r_) : nullptr;
  if (!row) {
    if (lo < hi) live(lo, hi - 1);
    return;
  }
  for (int ia = lo; ia < hi;) {
    // The stretch of blocks from ray ia's on, and its last ray (columns grow with the ray).
    bool is_dead;
    const int64_t end = leap->stretch_end(row, leap->run(col(ia)), is_dead);
    int last = int(std::min<int64_t>(hi - 1, std::max<int64_t>(ia, (end - cfp_[0] + 1) * B_ - 1 - a0_)));
    while (last > ia && col(last) > end) --last;
    while (last + 1 < hi && col(last + 1) <= end) ++last;
    if (is_dead)
      dead(ia, last);
    else
      live(ia, last);
    ia = last + 1;
  }
}

}  // namespace vrw
