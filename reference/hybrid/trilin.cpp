#include "reference/hybrid/trilin.h"

#include <algorithm>
#include <cmath>

#include "reference/hybrid/abc.h"
#include "reference/hybrid/leap.h"
#include "reference/vec.h"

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
  const int ps = abc_plane_stride(K), ss = abc_plane_stride(nm);
  slice_tmp.resize(size_t(R) * ss);
  plane.resize(size_t(R) * ps);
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
      slice_tmp[size_t(ia) * ss + t] =
          int32_t(trilin_lerp(trilin_lerp(v00, v10, fu, W), trilin_lerp(v01, v11, fu, W), fw, W));
    }
  }
  for (int ia = 0; ia < R; ++ia) {
    const int32_t* sl = &slice_tmp[size_t(ia) * ss];
    int32_t* out = &plane[size_t(ia) * ps];
    for (int t = 0; t < nm; ++t) {
      out[size_t(t) * S] = sl[t];
      if (t + 1 < nm)
        for (int s = 1; s < S; ++s) out[size_t(t) * S + s] = int32_t(trilin_lerp(sl[t], sl[t + 1], ws[size_t(s)], W));
    }
  }
}

namespace {
// Columns c, c+1 of both beams at fractions fu, fw; 0 outside [0, n_u).
inline float bilinear(const uint16_t* top, const uint16_t* bot, int nu, int64_t c, float fu, float fw) {
  if (c < -1 || c >= nu) return 0.0f;
  return mix_slice(float(beam_at(top, nu, c)), float(beam_at(top, nu, c + 1)), float(beam_at(bot, nu, c)),
                   float(beam_at(bot, nu, c + 1)), fu, fw);
}
}  // namespace

TrilinSlice::TrilinSlice(const HybridGeometry& g, BeamBuffer& buf, int b, int t, bool count)
    : buf_(&buf), nu_(g.n[0]), a0_(g.a_min - g.border()), B_(g.B), lb_(g.log2B), t_(t) {
  r_ = trilin_row(g, b, t, fw_);
  buf.rows(t, r_, count, top_, bot_);
  outside_ = r_ + 1 < 0 || r_ >= g.n[1];
  if (outside_) return;  // lo = hi = 0
  for (int ph = 0; ph < B_; ++ph) {
    const double y = double(ph) / B_ + g.du * t, cf = floor_inline(y);
    cfp_[ph] = int64_t(cf), fup_[ph] = float(y - cf);
  }
  const int R = g.plane_rays();
  auto first = [&](int64_t cmin) {  // first ray with column >= cmin: a guess within B rays, stepped
    const int64_t guess = (cmin - cfp_[0]) * B_ - a0_;
    int i = guess <= 0 ? 0 : guess >= R ? R : int(guess);
    while (i > 0 && col(i - 1) >= cmin) --i;
    while (i < R && col(i) < cmin) ++i;
    return i;
  };
  lo = first(-1);
  hi = first(nu_);
}

float TrilinSlice::edge(int64_t c, float fu) const { return bilinear(top_, bot_, nu_, c, fu, fw_); }

float TrilinSlice::sample(int ia) const {
  fill();
  const int64_t c = col(ia);
  const float fu = fup_[(a0_ + ia) & (B_ - 1)];
  if (uint64_t(c) >= uint64_t(nu_ - 1)) return edge(c, fu);
  return mix_slice(float(top_[c]), float(top_[c + 1]), float(bot_[c]), float(bot_[c + 1]), fu, fw_);
}

void TrilinSlice::samples(int i0, int i1, float* out) const {
  fill();
  if (B_ != 1) {
    for (int ia = i0; ia <= i1; ++ia) out[ia] = sample(ia);
    return;
  }
  // B = 1: the columns are ia + off; those inside the beams are read directly
  // in a loop the compiler vectorises (the same float operations as sample()).
  const int64_t off = a0_ + cfp_[0];
  const float fu = fup_[0], fw = fw_;
  const int j0 = int(std::max<int64_t>(i0, -off)), j1 = int(std::min<int64_t>(i1, nu_ - 2 - off));
  for (int ia = i0; ia <= std::min(i1, j0 - 1); ++ia) out[ia] = edge(ia + off, fu);
  if (j0 <= j1) {
    const uint16_t* const tp = top_ + (j0 + off);
    const uint16_t* const bp = bot_ + (j0 + off);
    float* const o = out + j0;
    for (int i = 0; i <= j1 - j0; ++i) {
      o[i] = mix_slice(float(tp[i]), float(tp[i + 1]), float(bp[i]), float(bp[i + 1]), fu, fw);
    }
  }
  for (int ia = std::max(i0, j1 + 1); ia <= i1; ++ia) out[ia] = edge(ia + off, fu);
}

int trilin_rows_ready(const HybridGeometry& g, int t_end) {
  return t_end >= g.n[2] ? g.K : g.S == 1 ? t_end : (t_end - 1) * g.S;
}

void trilin_plane_float(const HybridGeometry& g, BeamBuffer& buf, int b, bool count, std::vector<float>& slice_tmp,
                        std::vector<float>& plane, const HybridLeap* leap, std::vector<uint64_t>* live, int t_begin,
                        int t_end) {
  if (t_end < 0) t_end = g.n[2];
  const int nu = g.n[0], nm = g.n[2], R = g.plane_rays(), K = g.K, S = g.S;
  const double inv_b = 1.0 / g.B;
  // Slice-major: sample k of ray ia at plane[k*rs + ia]. S = 1: every sample
  // is a slice sample, written straight into the plane.
  const int rs = abc_plane_stride(R);
  if (t_begin == 0) {
    plane.resize(size_t(K) * rs);
    if (S > 1) slice_tmp.resize(size_t(nm) * rs);
  }
  float* const slices = S == 1 ? plane.data() : slice_tmp.data();
  // Live slice samples (leap.h), a bit per (ray, slice); with S > 1 a dead
  // slice sample is still interpolated when the one before it on the ray is
  // live (the samples between them lerp the two).
  const int W = (R + 63) / 64;
  if (leap && t_begin == 0) live->assign(size_t(nm) * W, ~uint64_t(0));
  uint64_t* const lv = leap ? live->data() : nullptr;
  auto is_live = [&](int ia, int t) { return (lv[size_t(t) * W + size_t(ia >> 6)] >> (ia & 63)) & 1; };
  const int a0 = g.a_min - g.border();
  for (int t = t_begin; t < t_end; ++t) {
    float* const out = slices + size_t(t) * rs;
    if (g.perspective) {  // per-ray slopes: each ray's own column and fraction
      float fw;
      const int r = trilin_row(g, b, t, fw);
      const uint16_t *top, *bot;
      buf.rows(t, r, count, top, bot);
      if (r + 1 < 0 || r >= g.n[1]) {  // outside the volume every voxel reads 0, and so does the interpolation
        std::fill(out, out + R, 0.0f);
        continue;
      }
      for (int ia = 0; ia < R; ++ia) {
        const int a = a0 + ia;
        const double up = a * inv_b + g.ray_du(a) * t, cf = floor_inline(up);
        out[ia] = bilinear(top, bot, nu, int64_t(cf), float(up - cf), fw);
      }
      continue;
    }
    const TrilinSlice sl(g, buf, b, t, count);
    std::fill(out, out + sl.lo, 0.0f);
    std::fill(out + sl.hi, out + R, 0.0f);
    sl.stretches(
        leap, [&](int i0, int i1) { sl.samples(i0, i1, out); },
        [&](int i0, int i1) {
          if (S > 1 && t > 0)
            for (int j = i0; j <= i1; ++j)
              if (is_live(j, t - 1)) out[j] = sl.sample(j);  // the samples between it and this one need it
          clear_bits(lv + size_t(t) * W, i0, i1);
        });
  }
  if (S == 1) return;
  // Slice t's samples lerp toward slice t+1: expand those whose next slice is here.
  for (int t = t_begin > 0 ? t_begin - 1 : 0; t < (t_end == nm ? nm : t_end - 1); ++t) {
    const float* sl = &slice_tmp[size_t(t) * rs];
    for (int s = 0; s < (t + 1 < nm ? S : 1); ++s) {
      float* out = &plane[(size_t(t) * S + s) * rs];
      const float x = float(s) / float(S);
      for (int ia = 0; ia < R; ++ia)
        if (!lv || is_live(ia, t)) out[ia] = s == 0 ? sl[ia] : sl[ia] + (sl[ia + rs] - sl[ia]) * x;
    }
  }
}

}  // namespace vrw
