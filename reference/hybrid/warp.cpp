#include "warp.h"

#include <cmath>

#include "parallel.h"
#include "trilin.h"

namespace vrw {

Image warp_float(const Image& base, const double warp[2][3], int width, int height, int threads) {
  Image out(width, height);
  auto at = [&](int a, int b, int q) -> float {
    return a < 0 || b < 0 || a >= base.width || b >= base.height ? 0.0f : base.px(a, b)[q];
  };
  parallel_tiles(width, height, 32, threads, [&](int, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const double pa = warp[0][0] + warp[0][1] * x + warp[0][2] * y;
        const double pb = warp[1][0] + warp[1][1] * x + warp[1][2] * y;
        const double fa0 = std::floor(pa), fb0 = std::floor(pb);
        if (fa0 < -2 || fb0 < -2 || fa0 > base.width + 1 || fb0 > base.height + 1) continue;
        const int a = int(fa0), b = int(fb0);
        const float fa = float(pa - fa0), fb = float(pb - fb0);
        float* o = out.px(x, y);
        for (int q = 0; q < 4; ++q) {
          const float t = at(a, b, q) + (at(a + 1, b, q) - at(a, b, q)) * fa;
          const float u = at(a, b + 1, q) + (at(a + 1, b + 1, q) - at(a, b + 1, q)) * fa;
          o[q] = t + (u - t) * fb;
        }
      }
  });
  return out;
}

BaseImageFixed warp_fixed(const BaseImageFixed& base, const double warp[2][3], int width, int height, int FW, int WW,
                          int threads) {
  BaseImageFixed out;
  out.width = width;
  out.height = height;
  out.rgba.assign(size_t(width) * height * 4, 0);
  int64_t P[2][3];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) P[r][c] = std::llround(std::ldexp(warp[r][c], FW));
  const int64_t mask = (int64_t(1) << FW) - 1;
  auto at = [&](int64_t a, int64_t b, int q) -> int64_t {
    return a < 0 || b < 0 || a >= base.width || b >= base.height ? 0 : base.px(int(a), int(b))[q];
  };
  parallel_tiles(width, height, 32, threads, [&](int, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const int64_t pa = P[0][0] + x * P[0][1] + y * P[0][2], pb = P[1][0] + x * P[1][1] + y * P[1][2];
        const int64_t a = pa >> FW, b = pb >> FW;
        if (a < -2 || b < -2 || a > base.width + 1 || b > base.height + 1) continue;
        const int64_t fa = (pa & mask) >> (FW - WW), fb = (pb & mask) >> (FW - WW);
        int64_t* o = &out.rgba[(size_t(y) * width + x) * 4];
        for (int q = 0; q < 4; ++q)
          o[q] = trilin_lerp(trilin_lerp(at(a, b, q), at(a + 1, b, q), fa, WW),
                             trilin_lerp(at(a, b + 1, q), at(a + 1, b + 1, q), fa, WW), fb, WW);
      }
  });
  return out;
}

}  // namespace vrw
