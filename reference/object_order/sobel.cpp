#include "reference/object_order/sobel.h"

#include <algorithm>

namespace vrw::oo {

void sobel_float(const float* r0, const float* r1, const float* r2, int W, int K, float* gx, float* gy) {
  const size_t stride = size_t(W) + 2;
  for (int k = 0; k < K; ++k) {
    const size_t base = size_t(k + 1) * stride + 1;
    const float *a = r0 + base, *b = r1 + base, *c = r2 + base;
    float* ox = gx + size_t(k) * W;
    float* oy = gy + size_t(k) * W;
    for (int u = 0; u < W; ++u) {
      const float right = a[u + 1] + 2.0f * b[u + 1] + c[u + 1], left = a[u - 1] + 2.0f * b[u - 1] + c[u - 1];
      const float below = c[u - 1] + 2.0f * c[u] + c[u + 1], above = a[u - 1] + 2.0f * a[u] + a[u + 1];
      ox[u] = (right - left) * 0.125f;
      oy[u] = (below - above) * 0.125f;
    }
  }
}

namespace {
inline int16_t finish(int32_t s, int e, int grad_bits) {
  const int32_t hi = (1 << (grad_bits - 1)) - 1, lo = -(1 << (grad_bits - 1));
  const int32_t g = (s + (1 << (2 + e))) >> (3 + e);
  return int16_t(std::min(hi, std::max(lo, g)));
}
}  // namespace

void sobel_fixed(const uint16_t* r0, const uint16_t* r1, const uint16_t* r2, int W, int K, int density_bits,
                 int grad_bits, int16_t* gx, int16_t* gy) {
  const size_t stride = size_t(W) + 2;
  const int e = density_bits - grad_bits;
  for (int k = 0; k < K; ++k) {
    const size_t base = size_t(k + 1) * stride + 1;
    const uint16_t *a = r0 + base, *b = r1 + base, *c = r2 + base;
    int16_t* ox = gx + size_t(k) * W;
    int16_t* oy = gy + size_t(k) * W;
    for (int u = 0; u < W; ++u) {
      const int32_t right = int32_t(a[u + 1]) + 2 * int32_t(b[u + 1]) + int32_t(c[u + 1]);
      const int32_t left = int32_t(a[u - 1]) + 2 * int32_t(b[u - 1]) + int32_t(c[u - 1]);
      const int32_t below = int32_t(c[u - 1]) + 2 * int32_t(c[u]) + int32_t(c[u + 1]);
      const int32_t above = int32_t(a[u - 1]) + 2 * int32_t(a[u]) + int32_t(a[u + 1]);
      ox[u] = finish(right - left, e, grad_bits);
      oy[u] = finish(below - above, e, grad_bits);
    }
  }
}

void sobel_window_fixed(const int32_t d[3][3], int density_bits, int grad_bits, int16_t& gx, int16_t& gy) {
  const int e = density_bits - grad_bits;
  const int32_t sx = (d[0][2] + 2 * d[1][2] + d[2][2]) - (d[0][0] + 2 * d[1][0] + d[2][0]);
  const int32_t sy = (d[2][0] + 2 * d[2][1] + d[2][2]) - (d[0][0] + 2 * d[0][1] + d[0][2]);
  gx = finish(sx, e, grad_bits);
  gy = finish(sy, e, grad_bits);
}

}  // namespace vrw::oo
