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
#pragma once
#include <cstdint>
#include <vector>

#include "image.h"
#include "templates.h"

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

}  // namespace vrw
