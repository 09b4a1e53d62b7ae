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

AbcFixedConsts abc_fixed_consts(const HybridGeometry& g, const Volume& vol, int V, int grad_bits) {
  AbcFixedConsts c;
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
  const int B = c.B, S = c.S;
  const int64_t gu = int64_t(abc.at(0, ia + B, k)) - abc.at(0, ia - B, k);
  const int64_t gw = int64_t(abc.at(B, ia, k)) - abc.at(-B, ia, k);
  const int64_t gr = int64_t(abc.at(0, ia, k + S)) - abc.at(0, ia, k - S);
  const int64_t gm = gr - ((c.DU * gu + c.DW * gw + (int64_t(1) << (c.F - 1))) >> c.F);
  const int64_t G[3] = {gu, gw, gm};
  for (int a = 0; a < 3; ++a) {
    const int64_t x = std::min(c.gmax, std::max(-c.gmax, G[a] >> c.gshift));
    g[a] = (x * c.ax[a] + 8192) >> 14;
  }
}

void abc_gradient_fixed_ray(const AbcBuffers<int32_t>& abc, const AbcFixedConsts& c, int ia, int k, int64_t DUr,
                            int64_t DWr, int64_t g[3]) {
  const int B = c.B, S = c.S;
  const int64_t rs = c.rs[size_t(k)];
  const int64_t gu = ((int64_t(abc.at(0, ia + B, k)) - abc.at(0, ia - B, k)) * rs + 8192) >> 14;
  const int64_t gw = ((int64_t(abc.at(B, ia, k)) - abc.at(-B, ia, k)) * rs + 8192) >> 14;
  const int64_t gr = int64_t(abc.at(0, ia, k + S)) - abc.at(0, ia, k - S);
  const int64_t gm = gr - ((DUr * gu + DWr * gw + (int64_t(1) << (c.F - 1))) >> c.F);
  const int64_t G[3] = {gu, gw, gm};
  for (int a = 0; a < 3; ++a) {
    const int64_t x = std::min(c.gmax, std::max(-c.gmax, G[a] >> c.gshift));
    g[a] = (x * c.ax[a] + 8192) >> 14;
  }
}

AbcFloatConsts abc_float_consts(const HybridGeometry& g, const Volume& vol) {
  AbcFloatConsts c;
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
  const int B = c.B, S = c.S;
  const double gu = 0.5 * (double(abc.at(0, ia + B, k)) - abc.at(0, ia - B, k));
  const double gw = 0.5 * (double(abc.at(B, ia, k)) - abc.at(-B, ia, k));
  const double gr = 0.5 * (double(abc.at(0, ia, k + S)) - abc.at(0, ia, k - S));
  const double gm = gr - c.du * gu - c.dw * gw;
  g[0] = gu * c.ax[0];
  g[1] = gw * c.ax[1];
  g[2] = gm * c.ax[2];
}

}  // namespace vrw

namespace vrw {
void abc_gradient_float_ray(const AbcBuffers<float>& abc, const AbcFloatConsts& c, int ia, int k, double du, double dw,
                            double g[3]) {
  const int B = c.B, S = c.S;
  const double is = c.inv_spread[size_t(k)];
  const double gu = 0.5 * (double(abc.at(0, ia + B, k)) - abc.at(0, ia - B, k)) * is;
  const double gw = 0.5 * (double(abc.at(B, ia, k)) - abc.at(-B, ia, k)) * is;
  const double gr = 0.5 * (double(abc.at(0, ia, k + S)) - abc.at(0, ia, k - S));
  const double gm = gr - du * gu - dw * gw;
  g[0] = gu * c.ax[0];
  g[1] = gw * c.ax[1];
  g[2] = gm * c.ax[2];
}
}  // namespace vrw
