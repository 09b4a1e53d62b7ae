#include "reference/hybrid/abc.h"

#include <algorithm>
#include <cmath>

namespace vrw {

namespace {
double ref_over_spacing(const HybridGeometry& g, const Volume& vol, int t) {
  const double ref = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  return ref / vol.spacing[size_t(g.vol_axis[size_t(t)])];
}
}  // namespace

namespace {
// The estimators of abc.h over any sample type: s(d, e, r) = plane b+d*B, ray ia+e*B, sample k+r*S.
template <typename T, typename Acc, typename Mean>
void abc_raw(const AbcBuffers<T>& abc, int samples, int B, int S, int ia, int k, Acc d[3], Mean mean4) {
  auto s = [&](int dp, int e, int r) { return Acc(abc.at(dp * B, ia + e * B, k + r * S)); };
  auto Du = [&](int dp, int r) { return s(dp, 1, r) - s(dp, -1, r); };
  auto Dw = [&](int e, int r) { return s(1, e, r) - s(-1, e, r); };
  auto Dr = [&](int dp, int e) { return s(dp, e, 1) - s(dp, e, -1); };
  if (samples == 10) {
    d[0] = mean4(2 * Du(0, 0) + Du(-1, 0) + Du(1, 0));
    d[1] = mean4(2 * Dw(0, 0) + Dw(-1, 0) + Dw(1, 0));
    d[2] = Dr(0, 0);
  } else if (samples == 12) {
    d[0] = mean4(Du(-1, 0) + Du(1, 0) + Du(0, -1) + Du(0, 1));
    d[1] = mean4(Dw(-1, 0) + Dw(1, 0) + Dw(0, -1) + Dw(0, 1));
    d[2] = mean4(Dr(-1, 0) + Dr(1, 0) + Dr(0, -1) + Dr(0, 1));
  } else {
    d[0] = Du(0, 0), d[1] = Dw(0, 0), d[2] = Dr(0, 0);
  }
}
}  // namespace

void abc_raw_fixed(const AbcBuffers<int32_t>& abc, int samples, int B, int S, int ia, int k, int64_t d[3]) {
  abc_raw<int32_t, int64_t>(abc, samples, B, S, ia, k, d, [](int64_t x) { return (x + 2) >> 2; });
}

void abc_raw_float(const AbcBuffers<float>& abc, int samples, int B, int S, int ia, int k, double d[3]) {
  abc_raw<float, double>(abc, samples, B, S, ia, k, d, [](double x) { return 0.25 * x; });
  for (int a = 0; a < 3; ++a) d[a] *= 0.5;
}

AbcFixedConsts abc_fixed_consts(const HybridGeometry& g, const Volume& vol, int V, int grad_bits, int samples) {
  AbcFixedConsts c;
  c.samples = samples;
  c.B = g.B;
  c.S = g.S;
  c.F = g.F;
  c.DU = g.DU;
  c.DW = g.DW;
  c.gshift = V + 2 - grad_bits;
  c.gmax = (int64_t(1) << (grad_bits - 1)) - 1;
  for (int t = 0; t < 3; ++t) c.ax[t] = std::llround(ref_over_spacing(g, vol, t) * 16384.0);
  if (g.perspective) {
    c.rs.resize(size_t(g.K));
    for (int k = 0; k < g.K; ++k) {
      const int64_t spr = (int64_t(1) << g.F) + ((int64_t(k) * g.KAP) >> HybridGeometry::kSpreadExtraBits) / g.S;
      c.rs[size_t(k)] = ((int64_t(1) << (g.F + 14)) + spr / 2) / spr;
    }
  }
  return c;
}

void abc_gradient_fixed(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t g[3]) {
  int64_t d[3];
  abc_raw_fixed(abc, c.samples, c.B, c.S, ia, k, d);
  const int64_t gu = d[0], gw = d[1], gr = d[2];
  const int64_t gm = gr - ((c.DU * gu + c.DW * gw + (int64_t(1) << (c.F - 1))) >> c.F);
  const int64_t G[3] = {gu, gw, gm};
  for (int a = 0; a < 3; ++a) {
    const int64_t x = std::min(c.gmax, std::max(-c.gmax, G[a] >> c.gshift));
    g[a] = (x * c.ax[a] + 8192) >> 14;
  }
}

void abc_gradient_fixed_ray(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t DUr,
                            int64_t DWr, int64_t g[3]) {
  const int64_t rs = c.rs[size_t(k)];
  int64_t d[3];
  abc_raw_fixed(abc, c.samples, c.B, c.S, ia, k, d);
  const int64_t gu = (d[0] * rs + 8192) >> 14;
  const int64_t gw = (d[1] * rs + 8192) >> 14;
  const int64_t gr = d[2];
  const int64_t gm = gr - ((DUr * gu + DWr * gw + (int64_t(1) << (c.F - 1))) >> c.F);
  const int64_t G[3] = {gu, gw, gm};
  for (int a = 0; a < 3; ++a) {
    const int64_t x = std::min(c.gmax, std::max(-c.gmax, G[a] >> c.gshift));
    g[a] = (x * c.ax[a] + 8192) >> 14;
  }
}

AbcFloatConsts abc_float_consts(const HybridGeometry& g, const Volume& vol, int samples) {
  AbcFloatConsts c;
  c.samples = samples;
  c.B = g.B;
  c.S = g.S;
  c.du = g.du;
  c.dw = g.dw;
  for (int t = 0; t < 3; ++t) c.ax[t] = ref_over_spacing(g, vol, t);
  if (g.perspective) {
    c.inv_spread.resize(size_t(g.K));
    for (int k = 0; k < g.K; ++k) c.inv_spread[size_t(k)] = 1.0 / (1.0 + g.kappa * k / g.S);
  }
  return c;
}

void abc_gradient_float(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double g[3]) {
  double d[3];
  abc_raw_float(abc, c.samples, c.B, c.S, ia, k, d);
  const double gu = d[0], gw = d[1], gr = d[2];
  const double gm = gr - c.du * gu - c.dw * gw;
  g[0] = gu * c.ax[0];
  g[1] = gw * c.ax[1];
  g[2] = gm * c.ax[2];
}

}  // namespace vrw

namespace vrw {
void abc_gradient_float_ray(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double du, double dw,
                            double g[3]) {
  const double is = c.inv_spread[size_t(k)];
  double d[3];
  abc_raw_float(abc, c.samples, c.B, c.S, ia, k, d);
  const double gu = d[0] * is, gw = d[1] * is, gr = d[2];
  const double gm = gr - du * gu - dw * gw;
  g[0] = gu * c.ax[0];
  g[1] = gw * c.ax[1];
  g[2] = gm * c.ax[2];
}
}  // namespace vrw
