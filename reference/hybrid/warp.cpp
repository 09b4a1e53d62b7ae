#include "reference/hybrid/warp.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "reference/hybrid/trilin.h"
#include "reference/parallel.h"
#include "reference/vec.h"

namespace vrw {

namespace {
typedef float F4 __attribute__((vector_size(16)));  // one pixel's four channels (GCC/Clang vector extension)
inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// The bilinear of base pixels (a, b) .. (a+1, b+1), 0 outside the base image,
// fa, fb in [0, 1): the four corners are found once and the channels mixed
// four lanes at once (the same float operations per channel as one channel
// at a time).
struct FloatCorners {
  const Image& base;
  const float zero[4] = {0, 0, 0, 0};
  const float* at(int a, int b) const {
    return a < 0 || b < 0 || a >= base.width || b >= base.height ? zero : base.px(a, b);
  }
  void mix(int a, int b, float fa, float fb, float* o) const {
    const float *p00, *p10, *p01, *p11;
    if (a >= 0 && b >= 0 && a + 1 < base.width && b + 1 < base.height) {
      p00 = base.px(a, b), p10 = p00 + 4, p01 = base.px(a, b + 1), p11 = p01 + 4;
    } else {
      p00 = at(a, b), p10 = at(a + 1, b), p01 = at(a, b + 1), p11 = at(a + 1, b + 1);
    }
    const F4 v00 = load4(p00), v10 = load4(p10), v01 = load4(p01), v11 = load4(p11);
    const F4 t = v00 + (v10 - v00) * fa, u = v01 + (v11 - v01) * fa, r = t + (u - t) * fb;
    std::memcpy(o, &r, sizeof r);
  }
};
}  // namespace

Image warp_float(const Image& base, const double warp[2][3], int width, int height, int threads) {
  Image out(width, height, Image::Unset{});  // every pixel written below, in the tiles' threads
  const FloatCorners px{base};
  const double a_hi = base.width + 1, b_hi = base.height + 1;
  parallel_tiles(width, height, 32, threads, [&](int, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y) {
      float* const o = out.px(0, y);
      for (int x = x0; x < x1; ++x) {
        const double pa = warp[0][0] + warp[0][1] * x + warp[0][2] * y;
        const double pb = warp[1][0] + warp[1][1] * x + warp[1][2] * y;
        const double fa0 = floor_inline(pa), fb0 = floor_inline(pb);
        if (fa0 < -2 || fb0 < -2 || fa0 > a_hi || fb0 > b_hi) {
          std::fill(o + size_t(x) * 4, o + size_t(x) * 4 + 4, 0.0f);
          continue;
        }
        px.mix(int(fa0), int(fb0), float(pa - fa0), float(pb - fb0), o + size_t(x) * 4);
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

Image warp_float_projective(const Image& base, const double h[3][3], int width, int height, int threads) {
  Image out(width, height, Image::Unset{});  // every pixel zeroed or written below, in the tiles' threads
  const FloatCorners px{base};
  parallel_tiles(width, height, 32, threads, [&](int, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        std::fill(out.px(x, y), out.px(x, y) + 4, 0.0f);
        const double den = h[2][0] + h[2][1] * x + h[2][2] * y;
        if (!(den > 0)) continue;
        const double pa = (h[0][0] + h[0][1] * x + h[0][2] * y) / den;
        const double pb = (h[1][0] + h[1][1] * x + h[1][2] * y) / den;
        if (!(std::fabs(pa) < 1e9 && std::fabs(pb) < 1e9)) continue;  // far outside (and floor_inline's range)
        const double fa0 = floor_inline(pa), fb0 = floor_inline(pb);
        if (fa0 < -2 || fb0 < -2 || fa0 > base.width + 1 || fb0 > base.height + 1) continue;
        px.mix(int(fa0), int(fb0), float(pa - fa0), float(pb - fb0), out.px(x, y));
      }
  });
  return out;
}

namespace {
__int128 floor_div(__int128 n, __int128 d) {  // d > 0
  __int128 q = n / d;
  if ((n % d) != 0 && n < 0) --q;
  return q;
}
}  // namespace

BaseImageFixed warp_fixed_projective(const BaseImageFixed& base, const double h[3][3], int width, int height, int FW,
                                     int WW, int threads) {
  BaseImageFixed out;
  out.width = width;
  out.height = height;
  out.rgba.assign(size_t(width) * height * 4, 0);
  const int HF = 2 * FW;
  __int128 H[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H[r][c] = (__int128)std::llround(std::ldexp(h[r][c], HF));
  const int64_t mask = (int64_t(1) << FW) - 1;
  auto at = [&](int64_t a, int64_t b, int q) -> int64_t {
    return a < 0 || b < 0 || a >= base.width || b >= base.height ? 0 : base.px(int(a), int(b))[q];
  };
  parallel_tiles(width, height, 32, threads, [&](int, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        __int128 N[3];
        for (int r = 0; r < 3; ++r) N[r] = H[r][0] + x * H[r][1] + y * H[r][2];
        if (N[2] <= 0) continue;
        const __int128 one = (__int128)1 << FW;
        const __int128 qa = floor_div(N[0] * one, N[2]), qb = floor_div(N[1] * one, N[2]);
        const __int128 lim = (__int128)1 << 62;
        if (qa < -lim || qa > lim || qb < -lim || qb > lim) continue;
        const int64_t pa = int64_t(qa), pb = int64_t(qb);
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
