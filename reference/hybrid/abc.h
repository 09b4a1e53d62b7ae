// ABC buffers: the sample planes of the scanline above (A), the current one
// (B) and the one below (C), and the central-difference gradient from the
// rays left/right (same plane), above/below (planes A and C) and along the
// current ray (Section 5.1). No voxel is read again: gradients come from
// samples already interpolated. Samples beyond a ray's ends read 0, as voxels
// outside the volume do.
//
// The differences are taken in the sheared traversal frame: left/right and
// above/below are steps of 1/B voxel along u and w at the same slice
// position, along-ray steps of 1/S slice along (du, dw, 1). The derivative
// along m follows by removing the shear: d/dm = d/dray - du d/du - dw d/dw.
//
// Bit-accurate stage, "2x-derivative" units (a unit step over one voxel = 2):
//   Gu = B*(s[a+1][k] - s[a-1][k])            Gw = B*(C[a][k] - A[a][k])
//   Gr = S*(s[a][k+1] - s[a][k-1])            Gm = Gr - ((DU*Gu + DW*Gw + 2^(F-1)) >> F)
//   then per component g = clamp(G >> (V + 2 - grad_bits), +-(2^(grad_bits-1) - 1)),
//   g = (g*AX + 2^13) >> 14, AX = ref_length/spacing of that axis (14-bit fraction).
#pragma once
#include <cstdint>
#include <vector>

#include "templates.h"

namespace vrw {

template <typename T>
struct AbcBuffers {
  std::vector<T> plane[3];  // 0 = above (A), 1 = current (B), 2 = below (C)
  int R = 0, K = 0;
  void rotate() {  // B becomes A, C becomes B; the old A is reused for the new C
    std::swap(plane[0], plane[1]);
    std::swap(plane[1], plane[2]);
  }
  T at(int p, int ia, int k) const { return k < 0 || k >= K ? T(0) : plane[p][size_t(ia) * K + k]; }
};

struct AbcFixedConsts {
  int B = 1, S = 1, F = 16;
  int64_t DU = 0, DW = 0;
  int gshift = 0;
  int64_t gmax = 0;
  int64_t ax[3] = {1 << 14, 1 << 14, 1 << 14};  // u, w, m
};
AbcFixedConsts abc_fixed_consts(const HybridGeometry& g, const Volume& vol, int voxel_bits, int grad_bits);

// Gradient of ray plane index ia, sample k (traversal frame, world-scaled).
void abc_gradient_fixed(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t g[3]);

// Float gradient: normalised value per reference length, traversal frame.
struct AbcFloatConsts {
  double half_b = 0.5, half_s = 0.5, du = 0, dw = 0;
  double ax[3] = {1, 1, 1};
};
AbcFloatConsts abc_float_consts(const HybridGeometry& g, const Volume& vol);
void abc_gradient_float(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double g[3]);

}  // namespace vrw
