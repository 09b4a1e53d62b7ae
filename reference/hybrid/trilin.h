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

#include "reference/hybrid/prp.h"
#include "reference/hybrid/templates.h"

namespace vrw {

inline int64_t trilin_lerp(int64_t a, int64_t b, int64_t w, int W) {
  return a + (((b - a) * w + (int64_t(1) << (W - 1))) >> W);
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
class HybridLeap;
// Slices t_begin .. t_end-1 only (t_end -1: to the last), so a caller can work on
// the rows already made while the plane is still in cache: calls must follow
// each other in order from t_begin 0 (which sizes the plane), and
// trilin_rows_ready(g, t_end) sample rows are complete after the call up to t_end.
void trilin_plane_float(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, std::vector<float>& slice_tmp,
                        std::vector<float>& plane, const HybridLeap* leap = nullptr,
                        std::vector<uint64_t>* live = nullptr, int t_begin = 0, int t_end = -1);
int trilin_rows_ready(const HybridGeometry& g, int t_end);

}  // namespace vrw
