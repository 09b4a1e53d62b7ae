#include "reference/hybrid/trilin.h"

#include <cmath>

namespace vrw {

std::vector<int64_t> trilin_ray_weights(int S, int W) {
  std::vector<int64_t> ws(static_cast<size_t>(S));
  for (int s = 0; s < S; ++s) ws[size_t(s)] = (int64_t(s) * (int64_t(1) << W) + S / 2) / S;
  return ws;
}

namespace {
inline int64_t beam_at(const uint16_t* beam, int nu, int64_t c) { return uint64_t(c) < uint64_t(nu) ? beam[c] : 0; }
int log2i(int x) {
  int l = 0;
  while ((1 << l) < x) ++l;
  return l;
}
}  // namespace

void trilin_plane_fixed(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, int V, int W,
                        const std::vector<int64_t>& ws, std::vector<int32_t>& slice_tmp, std::vector<int32_t>& plane) {
  const int nu = g.n[0], nm = g.n[2], R = g.plane_rays(), K = g.K, S = g.S, F = g.F;
  const int64_t ray_unit = int64_t(1) << (F - log2i(g.B));  // 2^F / B
  const int64_t mask = (int64_t(1) << F) - 1;
  const int vshift = 16 - V, wshift = F - W;
  slice_tmp.resize(size_t(R) * nm);
  plane.resize(size_t(R) * K);
  const int64_t DWb = g.ray_DW(b);  // DW for parallel views
  for (int t = 0; t < nm; ++t) {
    const int64_t Wp = int64_t(b) * ray_unit + int64_t(t) * DWb;
    const int r = int(Wp >> F);
    const int64_t fw = (Wp & mask) >> wshift;
    const uint16_t *top, *bot;
    buf.rows(t, r, count, top, bot);
    for (int ia = 0; ia < R; ++ia) {
      const int a = g.a_min - g.border() + ia;
      const int64_t U = int64_t(a) * ray_unit + int64_t(t) * g.ray_DU(a);
      const int64_t c = U >> F, fu = (U & mask) >> wshift;
      const int64_t v00 = beam_at(top, nu, c) >> vshift, v10 = beam_at(top, nu, c + 1) >> vshift;
      const int64_t v01 = beam_at(bot, nu, c) >> vshift, v11 = beam_at(bot, nu, c + 1) >> vshift;
      slice_tmp[size_t(ia) * nm + t] =
          int32_t(trilin_lerp(trilin_lerp(v00, v10, fu, W), trilin_lerp(v01, v11, fu, W), fw, W));
    }
  }
  for (int ia = 0; ia < R; ++ia) {
    const int32_t* sl = &slice_tmp[size_t(ia) * nm];
    int32_t* out = &plane[size_t(ia) * K];
    for (int t = 0; t < nm; ++t) {
      out[size_t(t) * S] = sl[t];
      if (t + 1 < nm)
        for (int s = 1; s < S; ++s) out[size_t(t) * S + s] = int32_t(trilin_lerp(sl[t], sl[t + 1], ws[size_t(s)], W));
    }
  }
}

void trilin_plane_float(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, std::vector<float>& slice_tmp,
                        std::vector<float>& plane) {
  const int nu = g.n[0], nm = g.n[2], R = g.plane_rays(), K = g.K, S = g.S;
  const double inv_b = 1.0 / g.B;
  slice_tmp.resize(size_t(R) * nm);
  plane.resize(size_t(R) * K);
  constexpr float kInv = 1.0f / 65535.0f;
  const double dwb = g.ray_dw(b);  // dw for parallel views
  for (int t = 0; t < nm; ++t) {
    const double wp = b * inv_b + dwb * t;
    const double rf = std::floor(wp);
    const int r = int(rf);
    const float fw = float(wp - rf);
    const uint16_t *top, *bot;
    buf.rows(t, r, count, top, bot);
    for (int ia = 0; ia < R; ++ia) {
      const int a = g.a_min - g.border() + ia;
      const double up = a * inv_b + g.ray_du(a) * t;
      const double cf = std::floor(up);
      const int64_t c = int64_t(cf);
      const float fu = float(up - cf);
      const float v00 = float(beam_at(top, nu, c)), v10 = float(beam_at(top, nu, c + 1));
      const float v01 = float(beam_at(bot, nu, c)), v11 = float(beam_at(bot, nu, c + 1));
      const float x0 = v00 + (v10 - v00) * fu, x1 = v01 + (v11 - v01) * fu;
      slice_tmp[size_t(ia) * nm + t] = (x0 + (x1 - x0) * fw) * kInv;
    }
  }
  for (int ia = 0; ia < R; ++ia) {
    const float* sl = &slice_tmp[size_t(ia) * nm];
    float* out = &plane[size_t(ia) * K];
    for (int t = 0; t < nm; ++t) {
      out[size_t(t) * S] = sl[t];
      if (t + 1 < nm)
        for (int s = 1; s < S; ++s) out[size_t(t) * S + s] = sl[t] + (sl[t + 1] - sl[t]) * (float(s) / float(S));
    }
  }
}

}  // namespace vrw
