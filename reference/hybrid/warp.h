// Host-side 2D warp of the base-plane image to the final image (Section 5.1:
// "transmitted to the host where it is 2D transformed and interpolated").
// Parallel projection: an affine map from final-pixel centres to base-image
// coordinates (HybridGeometry::warp), bilinear interpolation, 0 (transparent
// black) outside the base image.
//
// Bit-accurate warp (what a host must compute to match; FW = warp_frac_bits,
// WW = warp_weight_bits): per axis P0 = round(warp[r][0]*2^FW), DX, DY likewise;
//   P = P0 + x*DX + y*DY;  i = P >> FW;  f = (P mod 2^FW) >> (FW - WW)
//   out = lerp(lerp(p[i][j], p[i+1][j], fa), lerp(p[i][j+1], p[i+1][j+1], fa), fb)
// with the TRILIN lerp at WW bits, per channel on the integer base pixels.
//
// Perspective projection: a projective map (HybridGeometry::warp_h, the
// denominator normalised to 1 at the image centre), the same bilinear
// interpolation and borders. Bit-accurate (HF = 2*FW fraction bits for the
// nine coefficients, 128-bit integers, floor division):
//   Hrc = round(warp_h[r][c]*2^HF);  N_r = Hr0 + x*Hr1 + y*Hr2   (r = 0, 1, 2)
//   N_2 <= 0: the pixel is 0 (geometry rejects views where this can happen)
//   Pa = floor(N_0*2^FW / N_2),  Pb = floor(N_1*2^FW / N_2)
// then i, f and the lerps exactly as for the affine warp. Why 2*FW bits: the
// denominator's coefficients are small (~ 1/width), and at FW bits their
// rounding would move pixels by ~0.1 base pixel across a 128-pixel image.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/hybrid/templates.h"
#include "reference/image.h"

namespace vrw {

struct BaseImageFixed {
  int width = 0, height = 0;
  std::vector<int64_t> rgba;  // 4 integers per pixel, row-major (b rows, a columns)
  const int64_t* px(int a, int b) const { return &rgba[(size_t(b) * width + a) * 4]; }
};

Image warp_float(const Image& base, const double warp[2][3], int width, int height, int threads);
// Integer warp; returns integer pixels (same units as the base pixels).
BaseImageFixed warp_fixed(const BaseImageFixed& base, const double warp[2][3], int width, int height, int frac_bits,
                          int weight_bits, int threads);
Image warp_float_projective(const Image& base, const double h[3][3], int width, int height, int threads);
BaseImageFixed warp_fixed_projective(const BaseImageFixed& base, const double h[3][3], int width, int height,
                                     int frac_bits, int weight_bits, int threads);

}  // namespace vrw
