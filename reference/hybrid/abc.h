// ABC buffers: the sample planes of the scanlines above (A), the current one
// (B) and below (C), and the central-difference gradient from the rays
// left/right (same plane), above/below (planes A and C) and along the current
// ray (Section 5.1). No voxel is read again: gradients come from samples
// already interpolated. Samples beyond a ray's ends read 0, as voxels outside
// the volume do.
//
// Reach: the differences are taken one voxel (one slice) apart, i.e. between
// the rays B apart and the samples S apart. At B = S = 1 (Cube-3) these are
// the immediate neighbours and the buffer is exactly the three planes A, B, C.
// With oversampling the buffer holds 2B+1 planes (scanlines b-B .. b+B). Why
// not the immediate neighbours then: differences 1/S or 1/B voxel apart are
// the derivative of the piecewise-linear interpolant, which is flat inside a
// cell and jumps across it; shading from it gets worse, not better, as
// sampling is refined (measured: a sphere drops from 33 to 30 dB against
// the image-order caster), while the one-voxel reach converges.
//
// The differences are taken in the sheared traversal frame: left/right and
// above/below are steps along u and w at the same slice position, along-ray
// steps are along (du, dw, 1). The derivative along m follows by removing
// the shear: d/dm = d/dray - du d/du - dw d/dw.
//
// Bit-accurate stage, "2x-derivative" units (a unit step over one voxel = 2):
//   Gu = s[a+B][k] - s[a-B][k]                Gw = plane(b+B)[a][k] - plane(b-B)[a][k]
//   Gr = s[a][k+S] - s[a][k-S]                Gm = Gr - ((DU*Gu + DW*Gw + 2^(F-1)) >> F)
//   then per component g = clamp(G >> (V + 2 - grad_bits), +-(2^(grad_bits-1) - 1)),
//   g = (g*AX + 2^13) >> 14, AX = ref_length/spacing of that axis (14-bit fraction).
//
// Perspective (templates.h): the rays B apart are (1 + kappa*t) voxels apart
// at slice t (the bundle spreads), and each ray has its own slope DU(a),
// DW(b). The cross-ray differences are rescaled to one voxel before the shear
// removal, by a per-sample reciprocal-spread table loaded by the host:
//   SPR[k] = 2^F + ((k*KAP) >> KX) / S     (integer division; slice position k/S)
//   RS[k]  = (2^(F+14) + SPR[k]/2) / SPR[k]   (14-bit fraction, integer division)
//   Gu' = (Gu*RS[k] + 2^13) >> 14,  Gw' = (Gw*RS[k] + 2^13) >> 14
//   Gm  = Gr - ((DU(a)*Gu' + DW(b)*Gw' + 2^(F-1)) >> F)
// then (Gu', Gw', Gm) take the same width shift, clamp and axis scale.
// Float: gu' = gu/(1 + kappa*k/S), gw' likewise, gm = gr - du(a)*gu' - dw(b)*gw'.
//
// The 10- and 12-sample estimators (Table 4: "ABC gradient estimation using 10
// or 12 samples from neighboring rays"). The paper cites [22] for them, which
// is not available here, so they are defined here, over the same A, B, C
// planes and the same reach (rays B apart, planes B apart, samples S apart).
// Write s(d, e, r) for the sample of plane b + d*B, ray a + e*B, sample
// k + r*S (d, e, r in {-1, 0, 1}); the 6-sample estimator above is
//   Gu = s(0,1,0) - s(0,-1,0),  Gw = s(1,0,0) - s(-1,0,0),  Gr = s(0,0,1) - s(0,0,-1).
// With the differences Du(d, r) = s(d,1,r) - s(d,-1,r), Dw(e, r) = s(1,e,r) - s(-1,e,r),
// Dr(d, e) = s(d,e,1) - s(d,e,-1):
//   10 samples: the six face neighbours and the four in-slice diagonals s(+-1, +-1, 0)
//     (the rays left and right in planes A and C). Gu and Gw are smoothed across
//     the other cross-ray axis with weights (1, 2, 1) (a Sobel operator in the
//     slice plane, where the ABC buffers have all neighbours); Gr stays central:
//       Gu = (2*Du(0,0) + Du(-1,0) + Du(1,0) + 2) >> 2
//       Gw = (2*Dw(0,0) + Dw(-1,0) + Dw(1,0) + 2) >> 2      Gr = Dr(0,0)
//   12 samples: the twelve edge midpoints of the 3x3x3 neighbourhood (two
//     offsets non-zero), no face neighbour: every component is the mean of four
//     parallel differences around its axis, so all three are smoothed alike:
//       Gu = (Du(-1,0) + Du(1,0) + Du(0,-1) + Du(0,1) + 2) >> 2
//       Gw = (Dw(-1,0) + Dw(1,0) + Dw(0,-1) + Dw(0,1) + 2) >> 2
//       Gr = (Dr(-1,0) + Dr(1,0) + Dr(0,-1) + Dr(0,1) + 2) >> 2
// (">> 2" rounds the mean; every component stays in the 6-sample estimator's
// "2x-derivative" units, so the width shift, clamp, axis scale, shear removal
// and perspective rescale that follow are unchanged; float: the same means, no
// rounding.) Why these: both use only samples the ABC buffers already hold (no
// extra voxel access, the point of the ABC scheme), both are symmetric, and
// they are the two standard ways to average central differences over a 3x3x3
// cell: the slice-plane Sobel (the samples across rays are where the ABC
// scheme's sampling is densest) and the edge stencil. Their measured quality
// against the image-order caster is in tests/hybrid (test_hybrid_abc.cpp) and
// the Cube-3 README.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/hybrid/templates.h"

namespace vrw {

// Padded row length of a plane: n elements rounded up to an odd number of
// 64-byte lines (of 4-byte elements), so that elements one row apart, which
// are written or read together, do not all fall into a few cache sets as they
// do with a power-of-two row (n = 256).
inline int abc_plane_stride(int n) {
  const int lines = (n + 15) / 16;
  return 16 * (lines % 2 ? lines : lines + 1);
}

// A plane holds sample k of ray ia at ia*ray_stride + k*sample_stride: ray-major
// (sample_stride 1) for the bit-accurate path, slice-major (ray_stride 1) for
// the float path, whose TRILIN writes a slice's samples of all rays together.
template <typename T>
struct AbcBuffers {
  std::vector<std::vector<T>> planes;  // ring of 2B+1 planes: scanlines b-B .. b+B
  int B = 1, R = 0, K = 0, head = 0;   // planes[head] holds scanline b-B
  int ray_stride = 0, sample_stride = 1;
  void init(int b_, int r, int k, int rs = 0, int ks = 1) {
    B = b_, R = r, K = k, head = 0;
    ray_stride = rs > 0 ? rs : k, sample_stride = ks;
    planes.assign(size_t(2 * B + 1), {});
  }
  // Ring slot of the plane of scanline b + d, d in [-B, B] (side data kept per plane uses the same slots).
  size_t slot(int d) const { return size_t((head + B + d) % (2 * B + 1)); }
  // The plane that receives scanline b+B after advance().
  std::vector<T>& incoming() { return planes[slot(B)]; }
  void advance() { head = (head + 1) % (2 * B + 1); }  // drop scanline b-B
  // Plane of scanline b + d, d in [-B, B].
  const std::vector<T>& plane(int d) const { return planes[slot(d)]; }
  T at(int d, int ia, int k) const {
    return k < 0 || k >= K ? T(0) : plane(d)[size_t(ia) * ray_stride + size_t(k) * sample_stride];
  }
};

struct AbcFixedConsts {
  int B = 1, S = 1, F = 16;
  int samples = 6;  // estimator: 6, 10 or 12 samples
  int64_t DU = 0, DW = 0;
  int gshift = 0;
  int64_t gmax = 0;
  int64_t ax[3] = {1 << 14, 1 << 14, 1 << 14};  // u, w, m
  std::vector<int64_t> rs;                      // perspective: RS[k], k = 0..K-1 (empty for parallel views)
};
AbcFixedConsts abc_fixed_consts(const HybridGeometry& g, const Volume& vol, int voxel_bits, int grad_bits,
                                int samples = 6);

// Gradient of plane ray index ia, sample k of the current scanline (traversal
// frame, world-scaled).
void abc_gradient_fixed(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t g[3]);
// Perspective: the same with the spread rescale and the ray's own slopes DU(a), DW(b).
void abc_gradient_fixed_ray(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t DUr,
                            int64_t DWr, int64_t g[3]);

// Float gradient: normalised value per reference length, traversal frame.
struct AbcFloatConsts {
  int B = 1, S = 1;
  int samples = 6;
  double du = 0, dw = 0;
  double ax[3] = {1, 1, 1};
  std::vector<double> inv_spread;  // perspective: 1/(1 + kappa*k/S) (empty for parallel views)
};
AbcFloatConsts abc_float_consts(const HybridGeometry& g, const Volume& vol, int samples = 6);
// The raw differences (Gu, Gw, Gr) of the chosen estimator before any rescale or
// shear removal, "2x-derivative" units (fixed) or derivative units (float).
void abc_raw_fixed(const AbcBuffers<int32_t>& abc, int samples, int B, int S, int ia, int k, int64_t d[3]);
void abc_raw_float(const AbcBuffers<float>& abc, int samples, int B, int S, int ia, int k, double d[3]);
void abc_gradient_float(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double g[3]);
void abc_gradient_float_ray(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double du, double dw,
                            double g[3]);

}  // namespace vrw
