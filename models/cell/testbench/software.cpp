#include "models/cell/testbench/software.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "reference/camera.h"
#include "reference/error.h"
#include "reference/vec.h"
#include "reference/vfray/vfray.h"

namespace vrw::bench::cell {

using namespace vrw::cellbe;
using i64 = int64_t;
constexpr i64 kSub = i64(1) << kSubBits;
constexpr i64 kHalf = kSub / 2;

namespace {

// The layouts in main memory (16 or 32 bytes: one or two 128-bit vectors).
struct PVm {
  int32_t X, Y;
  float z, s;
};
struct VisRec {
  uint32_t code;
  int32_t va, vb, vc;
};
struct SegRecM {
  double depth;
  uint32_t vis, pixel;
  float rgba[4];
};
struct BinM {
  float node[4], slope[4];
};
static_assert(sizeof(PVm) == 16 && sizeof(VisRec) == 16 && sizeof(SegRecM) == 32 && sizeof(BinM) == 32);

constexpr int kFaceVerts[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// FindNextFace's exit table (the golden's decision, vfray.cpp): bits 0-2 side < 0, 3-5 side > 0.
std::array<int8_t, 64> exit_table() {
  std::array<int8_t, 64> t{};
  for (int code = 0; code < 64; ++code) {
    int found = -1, count = 0;
    for (int i = 0; i < 3; ++i) {
      const int i1 = (i + 1) % 3;
      if ((code >> i & 1) && (code >> (3 + i1) & 1)) found = i, ++count;
    }
    const bool contradictory = (code & 7) & (code >> 3);
    t[size_t(code)] = int8_t(count == 1 && !contradictory ? found : -1);
  }
  return t;
}

// The lighting table, filled by the host as the golden fills it (Tables<float> in
// vfray.cpp: cumulative integrals of tau and colour*tau per bin, 5-point Gauss-Legendre
// on each smooth piece). Host software: the TF's table, not a datapath stage.
std::vector<BinM> lighting_table(const TransferFunction& tf, float* zero_below) {
  const int n = kTableBins;
  constexpr double kMaxAlpha = 1.0 - 1e-6;
  auto tau = [&](double s) { return -std::log1p(-std::min(tf.opacity(s), kMaxAlpha)); };
  std::vector<double> cuts;
  for (const auto& p : tf.opacity.points()) cuts.push_back(p.first);
  for (const auto& c : tf.color)
    for (const auto& p : c.points()) cuts.push_back(p.first);
  std::sort(cuts.begin(), cuts.end());
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  std::vector<double> cum(4 * size_t(n + 1), 0.0);
  std::vector<double> edges;
  for (int i = 0; i < n; ++i) {
    const double a = double(i) / n, b = double(i + 1) / n;
    edges.assign(1, a);
    for (double c : cuts)
      if (c > a && c < b) edges.push_back(c);
    edges.push_back(b);
    double acc[4] = {0, 0, 0, 0};
    for (size_t e = 0; e + 1 < edges.size(); ++e) {
      const double lo = edges[e], hi = edges[e + 1], h = (hi - lo) / 2, m = (hi + lo) / 2;
      for (int q = 0; q < 5; ++q) {
        const double s = m + h * gx[q], t = tau(s), w = gw[q] * h;
        acc[0] += w * t;
        for (int c = 0; c < 3; ++c) acc[c + 1] += w * t * tf.color[size_t(c)](s);
      }
    }
    for (int c = 0; c < 4; ++c) cum[4 * size_t(i + 1) + size_t(c)] = cum[4 * size_t(i) + size_t(c)] + acc[c];
  }
  std::vector<BinM> bin(size_t(n) + 1);
  for (int i = 0; i <= n; ++i)
    for (int c = 0; c < 4; ++c) {
      const size_t k = 4 * size_t(i) + size_t(c);
      bin[size_t(i)].node[c] = float(cum[k]);
      bin[size_t(i)].slope[c] = i < n ? float((cum[k + 4] - cum[k]) * n) : bin[size_t(i) - 1].slope[c];
    }
  int z = 0;
  auto zero = [&](int i) {
    for (int c = 0; c < 4; ++c)
      if (bin[size_t(i)].node[c] != 0 || bin[size_t(i)].slope[c] != 0) return false;
    return true;
  };
  while (z < n && zero(z) && zero(z + 1)) ++z;
  *zero_below = float(z) / float(n);
  return bin;
}

// ---------------------------------------------------------------------------------------
// The ray walk, written once on the cost layer for both cores. `Mem` is how the core
// reaches the mesh: the SPE from its local store (filled by DMA), the PPE through its caches.

struct PVr {
  PVm v;
  uint64_t t;  // ready
};
struct CellR {
  int32_t v[4], n[4];
  uint64_t t;
};
struct Coef {
  int32_t X0, Y0;
  F4 c0, cx, cy;  // lanes: 0 depth, 1 scalar
};

// side() of the golden for three edges K->P[i] at once (lanes 0..2): exact 64-bit orientation
// and the (eps, eps^2) tie-break, branch-free (compare + select). Returns the 6-bit code.
inline I1 side3(Ops& o, const PVr& K, const PVr* P, i64 px, i64 py) {
  I4 ax = splat<int64_t, 4>(K.v.X, K.t), ay = splat<int64_t, 4>(K.v.Y, K.t);
  I4 bx, by;
  for (int i = 0; i < 3; ++i) bx.v[i] = P[i].v.X, by.v[i] = P[i].v.Y;
  bx.v[3] = by.v[3] = 0;
  bx.t = by.t = std::max({P[0].t, P[1].t, P[2].t});
  bx = o.shuffle(bx);  // gather the three X and the three Y into lanes
  by = o.shuffle(by);
  const I4 PX = splat<int64_t, 4>(px), PY = splat<int64_t, 4>(py);
  const I4 ex = o.isub(bx, ax), ey = o.isub(by, ay), qy = o.isub(PY, ay), qx = o.isub(PX, ax);
  const I4 m1 = o.imul64(ex, qy), m2 = o.imul64(ey, qx);
  const I4 orient = o.isub64(m1, m2);
  I4 s;
  for (int i = 0; i < 4; ++i) {
    const i64 ob = orient.v[i];
    int r;
    if (ob != 0)
      r = ob > 0 ? 1 : -1;
    else if (by.v[i] != ay.v[i])
      r = ay.v[i] > by.v[i] ? 1 : -1;
    else
      r = (bx.v[i] > ax.v[i]) - (bx.v[i] < ax.v[i]);
    s.v[i] = r;
  }
  // sign of orient: cgt, cgt, sf; tie path: ceq, cgt, cgt, sf, selb, selb (all even, lane-wise)
  s.t = orient.t;
  for (int k = 0; k < 3; ++k) s = o.select(s);
  for (int k = 0; k < 6; ++k) s = o.select(s, ey.t);
  // code: lanes < 0 and > 0 gathered into bits (cgt x2, gb x2: odd, shl, or)
  I1 code;
  code.v[0] =
      (s.v[0] < 0) | (s.v[1] < 0) << 1 | (s.v[2] < 0) << 2 | (s.v[0] > 0) << 3 | (s.v[1] > 0) << 4 | (s.v[2] > 0) << 5;
  uint64_t t = o.c.issue(Pipe::kEven, o.p.fx, s.t);
  t = o.c.issue(Pipe::kEven, o.p.fx, s.t);
  t = o.c.issue(Pipe::kOdd, o.p.shuf, t);
  t = o.c.issue(Pipe::kOdd, o.p.shuf, t);
  t = o.c.issue(Pipe::kEven, o.p.fx_word, t);
  code.t = o.c.issue(Pipe::kEven, o.p.fx, t);
  return code;
}

// The golden's face_coef: planes of depth and scalar over the screen about the face's
// lowest-numbered vertex; both planes in one vector (lanes 0 and 1).
inline Coef face_coef(Ops& o, int32_t ia, const PVr& a, int32_t ib, const PVr& b, int32_t ic, const PVr& c) {
  const PVr* v[3] = {&a, &b, &c};
  int32_t id[3] = {ia, ib, ic};
  if (id[0] > id[1]) std::swap(id[0], id[1]), std::swap(v[0], v[1]);
  if (id[1] > id[2]) std::swap(id[1], id[2]), std::swap(v[1], v[2]);
  if (id[0] > id[1]) std::swap(id[0], id[1]), std::swap(v[0], v[1]);
  uint64_t ready = std::max({a.t, b.t, c.t});
  for (int k = 0; k < 3; ++k) {  // sort network, branch-free: cgt, then selb on the ids and on the vertices
    ready = o.c.issue(Pipe::kEven, o.p.fx, ready);
    for (int q = 0; q < 3; ++q) o.c.issue(Pipe::kEven, o.p.fx, ready);
    ready += uint64_t(o.p.fx);
  }
  I4 dxy;
  dxy.v[0] = i64(v[1]->v.X) - v[0]->v.X;
  dxy.v[1] = i64(v[1]->v.Y) - v[0]->v.Y;
  dxy.v[2] = i64(v[2]->v.X) - v[0]->v.X;
  dxy.v[3] = i64(v[2]->v.Y) - v[0]->v.Y;
  dxy.t = ready;
  dxy = o.shuffle(dxy);
  dxy = o.select(dxy);       // the four differences in one subtract
  const F4 d = o.itof(dxy);  // dx1, dy1, dx2, dy2
  const float dx1 = d.v[0], dy1 = d.v[1], dx2 = d.v[2], dy2 = d.v[3];
  // det = dx1 * dy2 - dy1 * dx2
  F4 det;
  if (o.spe()) {  // fm, then fnms: dx1 * dy2 - dy1 * dx2 with the second product unrounded
    F4 b = o.shuffle(d), c = o.shuffle(d), e = o.shuffle(d);
    b.v[0] = dy2, c.v[0] = dy1, e.v[0] = dx2;
    det = o.nmsub(c, e, o.fm(d, b));
  } else {
    F4 pa = o.shuffle(d), pb = o.shuffle(d);
    pa.v[0] = dx1, pa.v[1] = dy1, pb.v[0] = dy2, pb.v[1] = dx2;
    F4 pr = o.fm(pa, pb);
    F4 pr2 = o.shuffle(pr);
    pr2.v[0] = pr.v[1];
    det = o.fs(pr, pr2);
  }
  F4 inv = o.frecip(det);
  inv.v[0] = det.v[0] != 0 ? inv.v[0] : 0.0f;
  inv = o.select(inv, o.c.issue(Pipe::kEven, o.p.fx, det.t));  // fceq + selb
  const F4 INV = o.shuffle(splat<float, 4>(inv.v[0], inv.t));
  const F4 DX1 = o.shuffle(splat<float, 4>(dx1, d.t)), DY1 = o.shuffle(splat<float, 4>(dy1, d.t));
  const F4 DX2 = o.shuffle(splat<float, 4>(dx2, d.t)), DY2 = o.shuffle(splat<float, 4>(dy2, d.t));
  // f0, f1, f2: (z, s) of the three vertices
  F4 f0 = splat<float, 4>(0, v[0]->t), f1 = splat<float, 4>(0, v[1]->t), f2 = splat<float, 4>(0, v[2]->t);
  f0.v[0] = v[0]->v.z, f0.v[1] = v[0]->v.s;
  f1.v[0] = v[1]->v.z, f1.v[1] = v[1]->v.s;
  f2.v[0] = v[2]->v.z, f2.v[1] = v[2]->v.s;
  f0 = o.shuffle(f0), f1 = o.shuffle(f1), f2 = o.shuffle(f2);
  const F4 d1 = o.fs(f1, f0), d2 = o.fs(f2, f0);
  Coef r;
  r.X0 = v[0]->v.X;
  r.Y0 = v[0]->v.Y;
  r.c0 = f0;
  if (o.spe()) {
    r.cx = o.fm(o.nmsub(d2, DY1, o.fm(d1, DY2)), INV);
    r.cy = o.fm(o.nmsub(d1, DX2, o.fm(d2, DX1)), INV);
  } else {
    r.cx = o.fm(o.fs(o.fm(d1, DY2), o.fm(d2, DY1)), INV);
    r.cy = o.fm(o.fs(o.fm(d2, DX1), o.fm(d1, DX2)), INV);
  }
  return r;
}

// The golden's eval: depth and scalar of the face at the ray, clamped to the vertices' range.
inline F4 eval(Ops& o, const Coef& f, const PVr& a, const PVr& b, const PVr& c, i64 px, i64 py) {
  I4 dd;
  dd.v[0] = px - f.X0;
  dd.v[1] = py - f.Y0;
  dd.v[2] = dd.v[3] = 0;
  dd.t = f.c0.t;
  dd = o.select(dd);
  const F4 dxy = o.itof(dd);
  const F4 DX = o.shuffle(splat<float, 4>(dxy.v[0], dxy.t)), DY = o.shuffle(splat<float, 4>(dxy.v[1], dxy.t));
  F4 r = o.spe() ? o.madd(f.cy, DY, o.madd(f.cx, DX, f.c0)) : o.fa(o.fa(f.c0, o.fm(f.cx, DX)), o.fm(f.cy, DY));
  F4 A = splat<float, 4>(0, a.t), B = splat<float, 4>(0, b.t), C = splat<float, 4>(0, c.t);
  A.v[0] = a.v.z, A.v[1] = a.v.s, B.v[0] = b.v.z, B.v[1] = b.v.s, C.v[0] = c.v.z, C.v[1] = c.v.s;
  A = o.shuffle(A), B = o.shuffle(B), C = o.shuffle(C);
  const F4 mn = o.fmin(o.fmin(A, B), C), mx = o.fmax(o.fmax(A, B), C);
  return o.fmin(o.fmax(r, mn), mx);
}

struct Light {
  F1 alpha;
  F4 e;  // lanes 1..3: emitted colour
};

// The golden's integrate_cell (float), with T, G_r, G_g, G_b in one vector.
template <typename Mem>
inline Light integrate(Ops& o, Mem& mem, F1 s0, F1 s1, F1 len_units) {
  constexpr float kN = float(kTableBins);
  F4 ss = splat<float, 4>(0, std::max(s0.t, s1.t));
  ss.v[0] = s0.v[0], ss.v[1] = s1.v[0];
  ss = o.shuffle(ss);
  const F4 sc = o.fm(ss, splat<float, 4>(kN));
  I4 ii = o.ftoi(sc);
  for (int k = 0; k < 2; ++k) ii.v[k] = std::min<int64_t>(kTableBins - 1, ii.v[k]);
  ii = o.select(o.select(ii));  // cgt + selb: min(4095, i)
  const int i0 = int(ii.v[0]), i1 = int(ii.v[1]);
  const bool same = i0 == i1;
  o.c.branch(same, true, 1, o.c.issue(Pipe::kEven, o.p.fx, ii.t));
  F4 d;
  if (same) {
    const BinM* b = mem.bin(i0, ii.t, &d.t);
    for (int c = 0; c < 4; ++c) d.v[c] = b->slope[c];
  } else {
    const float a0 = s0.v[0], a1 = s1.v[0];
    const bool up = a0 < a1;
    const float slo = up ? a0 : a1, shi = up ? a1 : a0;
    const int ilo = up ? i0 : i1, ihi = up ? i1 : i0;
    uint64_t t = o.c.issue(Pipe::kEven, o.p.fx, ss.t);  // fcgt, then four selb
    for (int k = 0; k < 4; ++k) o.c.issue(Pipe::kEven, o.p.fx, t);
    t += uint64_t(o.p.fx);
    uint64_t tl, tn, th;
    const BinM* bl = mem.bin(ilo, t, &tl);
    const BinM* bn = mem.bin(ilo + 1, t, &tn);
    const BinM* bh = mem.bin(ihi, t, &th);
    // wlo = (ilo + 1) / kN - slo, whi = shi - ihi / kN, inv = 1 / (shi - slo): lanes 0, 1, 2
    I4 il = splat<int64_t, 4>(0, t);
    il.v[0] = ilo + 1, il.v[1] = ihi;
    il = o.select(il);
    F4 fl = o.fm(o.itof(il), splat<float, 4>(1.0f / kN));
    fl.v[0] = float(ilo + 1) / kN, fl.v[1] = float(ihi) / kN;  // exact: a power-of-two scale
    F4 lo = splat<float, 4>(0, t), hi = splat<float, 4>(0, t);
    lo.v[0] = fl.v[0], hi.v[0] = slo;
    lo.v[1] = shi, hi.v[1] = fl.v[1];
    lo.v[2] = shi, hi.v[2] = slo;
    lo = o.shuffle(lo, fl.t), hi = o.shuffle(hi);
    const F4 w = o.fs(lo, hi);
    const F4 inv = o.frecip(splat<float, 4>(w.v[2], w.t));
    const F4 WLO = o.shuffle(splat<float, 4>(w.v[0], w.t)), WHI = o.shuffle(splat<float, 4>(w.v[1], w.t));
    const F4 INV = o.shuffle(splat<float, 4>(inv.v[0], inv.t));
    F4 bls, bhn, bnn, bhs;
    for (int c = 0; c < 4; ++c)
      bls.v[c] = bl->slope[c], bhn.v[c] = bh->node[c], bnn.v[c] = bn->node[c], bhs.v[c] = bh->slope[c];
    bls.t = tl, bnn.t = tn, bhn.t = th, bhs.t = th;
    if (o.spe())
      d = o.fm(o.madd(bhs, WHI, o.madd(bls, WLO, o.fs(bhn, bnn))), INV);
    else
      d = o.fm(o.fa(o.fa(o.fm(bls, WLO), o.fs(bhn, bnn)), o.fm(bhs, WHI)), INV);
  }
  Light L;
  const F1 kappa = o.fm(len_units, F1{{d.v[0]}, d.t});
  F1 alpha, phi;
  const bool series = kappa.v[0] < float(1.0 / 64);
  o.c.branch(!series, false, 2, o.c.issue(Pipe::kEven, o.p.fx, kappa.t));
  if (series) {
    const F1 k = kappa;
    if (o.spe()) {  // Horner with fnms
      const F1 t2 = o.nmsub(k, F1{{float(1.0 / 24)}, 0}, F1{{float(1.0 / 6)}, 0});
      const F1 t4 = o.nmsub(k, t2, F1{{0.5f}, 0});
      phi = o.nmsub(k, t4, F1{{1.0f}, 0});
    } else {
      F1 t1 = o.fm(k, F1{{float(1.0 / 24)}, 0});
      F1 t2 = o.fs(F1{{float(1.0 / 6)}, 0}, t1);
      F1 t3 = o.fm(k, t2);
      F1 t4 = o.fs(F1{{0.5f}, 0}, t3);
      F1 t5 = o.fm(k, t4);
      phi = o.fs(F1{{1.0f}, 0}, t5);
    }
    alpha = o.fm(kappa, phi);
  } else {
    // 1 - exp(-kappa): the SDK's expf4 (range reduction, polynomial, exponent insert: ~14
    // even, 4 odd instructions), then phi = alpha / kappa (reciprocal + Newton + correction).
    const F1 nk = o.select(kappa);
    F1 ex;
    ex.v[0] = o.exp_value(-kappa.v[0]);
    ex.t = o.c.sequence(14, 4, 3, nk.t);
    alpha = o.fs(F1{{1.0f}, 0}, ex);
    phi.v[0] = o.div_value(alpha.v[0], kappa.v[0]);
    phi.t = o.c.sequence(5, 1, o.p.fp, std::max(alpha.t, kappa.t));
  }
  L.alpha = alpha;
  const F4 LEN = o.shuffle(splat<float, 4>(len_units.v[0], len_units.t));
  const F4 PHI = o.shuffle(splat<float, 4>(phi.v[0], phi.t));
  L.e = o.fm(o.fm(LEN, d), PHI);
  return L;
}

struct WalkResult {
  float rgba[4] = {0, 0, 0, 0};
  double depth = 0;
  uint64_t cells = 0;
  bool failed = false;
};

// Algorithm 3, lines 2-10 (and Algorithm 1, lines 3-11 on the PPE): one ray from its entry
// face to where it leaves the mesh or becomes opaque.
template <typename Mem>
WalkResult walk(Ops& o, Mem& mem, const Layout& L, const VisRec& vr, int x, int y) {
  WalkResult res;
  const i64 px = i64(x) * kSub + kHalf, py = i64(y) * kSub + kHalf;
  const uint32_t code = vr.code;
  int32_t t = int32_t((code & 0x7fffffffu) >> 2);
  int j = int(code & 3u);
  CellR cell = mem.entry_cell(t);
  int32_t g[3] = {vr.va, vr.vb, vr.vc};
  int l[3] = {0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int q = 0; q < 3; ++q)
      if (cell.v[i] == g[q]) l[q] = i;
  uint64_t tl = cell.t;                                                     // the local indices are ready at tl
  for (int k = 0; k < 6; ++k) tl = o.c.issue(Pipe::kEven, o.p.fx, cell.t);  // 3 ceq, 3 and+sum
  PVr P[3] = {mem.entry_point(0, g[0]), mem.entry_point(1, g[1]), mem.entry_point(2, g[2])};
  (void)tl;
  F4 zs;
  {
    const Coef f = face_coef(o, g[0], P[0], g[1], P[1], g[2], P[2]);
    zs = eval(o, f, P[0], P[1], P[2], px, py);
  }
  F1 z_in{{zs.v[0]}, zs.t}, s_in{{zs.v[1]}, zs.t};
  res.depth = double(z_in.v[0]);
  F4 Cc = splat<float, 4>(0.0f);
  F1 Aa{{0.0f}, 0};
  const float ert = L.ert, zb = L.zero_below;
  const F1 inv_unit{{L.inv_unit}, 0};
  const uint64_t max_cells = L.nc;
  PVr K = mem.entry_k(cell.v[j]);
  for (;;) {
    const int32_t gk = cell.v[j];
    // FindNextFace: the three faces at K at once (vector side tests), exit from the table.
    const I1 sc = side3(o, K, P, px, py);
    uint64_t ti;
    const int i = mem.exit_of(int(sc.v[0]), sc.t, &ti);
    o.c.branch(i < 0, false, 3, ti);
    if (i < 0) {
      res.failed = true;
      break;
    }
    const int i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
    const int lopp = l[i2];
    for (int k = 0; k < 4; ++k) ti = o.c.issue(k & 1 ? Pipe::kOdd : Pipe::kEven, o.p.fx, ti);  // i1, i2, lopp, rotate
    const int32_t gx = g[i], gy = g[i1];
    const PVr X = P[i], Y = P[i1];
    const Coef f = face_coef(o, gk, K, gx, X, gy, Y);
    const F4 zo = eval(o, f, K, X, Y, px, py);
    const F1 z_out{{zo.v[0]}, zo.t}, s_out{{zo.v[1]}, zo.t};
    F1 len = o.fs(z_out, z_in);
    len = o.fmax(len, F1{{0.0f}, 0});
    const int32_t next = cell.n[lopp];
    const uint64_t tn =
        o.c.issue(Pipe::kOdd, o.p.shuf, std::max(ti, cell.t));  // rotate n[lopp] into the preferred slot
    ++res.cells;
    // Algorithm 3 line 7: request the next cell now; the lighting integral runs while it moves.
    o.c.branch(next < 0, false, 4, tn);
    if (next >= 0) mem.request(next);
    const bool skip = s_in.v[0] < zb && s_out.v[0] < zb;
    o.c.branch(skip, false, 5, o.c.issue(Pipe::kEven, o.p.fx, o.c.issue(Pipe::kEven, o.p.fx, zo.t)));
    if (!skip) {
      const Light Lc = integrate(o, mem, s_in, s_out, o.fm(len, inv_unit));
      const F1 w = o.fs(F1{{1.0f}, 0}, Aa);
      const F4 W = o.shuffle(splat<float, 4>(w.v[0], w.t));
      if (o.spe()) {  // fma: the product is not rounded
        Cc = o.madd(W, Lc.e, Cc);
        Aa = o.madd(w, Lc.alpha, Aa);
      } else {
        Cc = o.fa(Cc, o.fm(W, Lc.e));
        Aa = o.fa(Aa, o.fm(w, Lc.alpha));
      }
    }
    if (next < 0) break;  // left the mesh
    const bool opaque = Aa.v[0] >= ert;
    o.c.branch(opaque, false, 6, o.c.issue(Pipe::kEven, o.p.fx, Aa.t));
    if (opaque) break;
    if (res.cells > max_cells) {
      res.failed = true;
      break;
    }
    // Enter the neighbour through face (k, x, y).
    t = next;
    cell = mem.next_cell(t);
    int nk = 0, nx = 0, ny = 0, hits = 0;
    for (int q = 0; q < 4; ++q) {
      const int32_t w = cell.v[q];
      const int ek = w == gk, ex = w == gx, ey = w == gy;
      nk += q * ek, nx += q * ex, ny += q * ey, hits += ek + ex + ey;
    }
    uint64_t th = cell.t;
    for (int k = 0; k < 10; ++k) th = o.c.issue(k % 3 == 2 ? Pipe::kOdd : Pipe::kEven, o.p.fx, k < 3 ? cell.t : th);
    o.c.branch(hits != 3, false, 7, th);
    if (hits != 3) {
      res.failed = true;
      break;
    }
    g[0] = gk, P[0] = K, l[0] = nk;
    g[1] = gx, P[1] = X, l[1] = nx;
    g[2] = gy, P[2] = Y, l[2] = ny;
    j = 6 - nk - nx - ny;
    K = mem.next_point(cell.v[j], th);
    z_in = z_out;
    s_in = s_out;
    o.c.branch(true, true, 8, th);  // loop back edge (hinted)
  }
  mem.end_ray();
  res.rgba[0] = Cc.v[1], res.rgba[1] = Cc.v[2], res.rgba[2] = Cc.v[3], res.rgba[3] = Aa.v[0];
  return res;
}

// ---- the SPE's view of memory: local-store buffers filled by modelled DMA -----------------

constexpr int kTagEntry = 0, kTagCell = 1, kTagPoint = 3, kTagOut = 4, kTagInit = 5;

struct SpeMem {
  Spe& s;
  const Layout& L;
  Faults f;
  uint32_t tables = 0, exit = 0, vis = 0, list = 0, entry_cell_buf = 0, entry_pts = 0, cellbuf[2] = {0, 0},
           kbuf[2] = {0, 0}, out[2] = {0, 0};
  int cur = 0, kcur = 0;
  bool in_flight = false;
  int32_t in_flight_cell = -1;
  uint32_t cached_vis = 0xffffffffu;
  VisRec vr{};

  SpeMem(Spe& spe, const Layout& lay, const Faults& faults) : s(spe), L(lay), f(faults) {}

  template <typename T>
  T ld(uint32_t lsa, uint64_t ready, uint64_t* t) {
    T v;
    std::memcpy(&v, s.load(lsa, sizeof(T), ready, t), sizeof(T));
    return v;
  }
  // The visible face's record, its entry cell and its three vertices (kept while the PPE
  // sends rays of the same visible face). The cell and the vertices lie apart in main memory
  // but together in the local store: one DMA list (getl) fetches the four pieces.
  void begin(uint32_t vis_index) {
    if (vis_index == cached_vis) return;
    s.mfc_get(vis, L.vis + uint64_t(vis_index) * 16, 16, kTagEntry);
    s.tag_wait(1u << kTagEntry);
    uint64_t t;
    vr = ld<VisRec>(vis, s.spu().cycle(), &t);
    const uint32_t c = (vr.code & 0x7fffffffu) >> 2;
    const int32_t gv[3] = {vr.va, vr.vb, vr.vc};
    if (s.params().sw.dma_lists) {
      const MfcListElement el[4] = {
          MfcListElement::make(32, L.lc + uint64_t(c) * 32), MfcListElement::make(16, L.pv + uint64_t(gv[0]) * 16),
          MfcListElement::make(16, L.pv + uint64_t(gv[1]) * 16), MfcListElement::make(16, L.pv + uint64_t(gv[2]) * 16)};
      s.store_list(list, el, 4, t);
      s.mfc_getl(entry_cell_buf, L.lc, list, 4 * 8, kTagEntry);
    } else {
      s.spu().advance_to(t);
      s.mfc_get(entry_cell_buf, L.lc + uint64_t(c) * 32, 32, kTagEntry);
      for (int q = 0; q < 3; ++q) s.mfc_get(entry_pts + 16 * uint32_t(q), L.pv + uint64_t(gv[q]) * 16, 16, kTagEntry);
    }
    s.tag_wait(1u << kTagEntry);
    const CellR cr = entry_cell(int32_t(c));
    const int j = int(vr.code & 3u);
    s.mfc_get(entry_pts + 48, L.pv + uint64_t(cr.v[j]) * 16, 16, kTagEntry);
    s.tag_wait(1u << kTagEntry);
    cached_vis = vis_index;
  }
  CellR entry_cell(int32_t) {
    CellR c;
    uint64_t t0, t1;
    std::memcpy(c.v, s.load(entry_cell_buf, 16, s.spu().cycle(), &t0), 16);
    std::memcpy(c.n, s.load(entry_cell_buf + 16, 16, s.spu().cycle(), &t1), 16);
    c.t = std::max(t0, t1);
    return c;
  }
  PVr entry_point(int q, int32_t) {
    PVr p;
    p.v = ld<PVm>(entry_pts + 16 * uint32_t(q), s.spu().cycle(), &p.t);
    return p;
  }
  PVr entry_k(int32_t) {
    PVr p;
    p.v = ld<PVm>(entry_pts + 48, s.spu().cycle(), &p.t);
    return p;
  }
  const BinM* bin(int i, uint64_t ready, uint64_t* t) {
    return reinterpret_cast<const BinM*>(
        s.load(tables + uint32_t(i) * 32, 32, ready + 2, t));  // shl + a for the address
  }
  int exit_of(int code, uint64_t ready, uint64_t* t) {
    const uint8_t* p = s.load(exit + uint32_t(code), 1, ready, t);
    return int(int8_t(*p));
  }
  void request(int32_t next) {
    // Double buffering: the next cell goes into the other buffer, with its own tag.
    const int nb = cur ^ 1;
    // Fault injection: the neighbouring record (a wrong effective address, still inside L_c).
    const uint32_t wrong = (uint32_t(next) ^ 1u) < L.nc ? uint32_t(next) ^ 1u : uint32_t(next);
    const uint64_t ea = L.lc + uint64_t(f.wrong_address ? wrong : uint32_t(next)) * 32;
    s.mfc_get(cellbuf[nb], ea, 32, kTagCell + nb);
    in_flight = true;
    in_flight_cell = next;
  }
  CellR next_cell(int32_t) {
    const int nb = cur ^ 1;
    if (!f.skip_tag_wait) s.tag_wait(1u << (kTagCell + nb));
    in_flight = false;
    cur = nb;
    CellR c;
    uint64_t t0, t1;
    std::memcpy(c.v, s.load(cellbuf[cur], 16, s.spu().cycle(), &t0), 16);
    std::memcpy(c.n, s.load(cellbuf[cur] + 16, 16, s.spu().cycle(), &t1), 16);
    c.t = std::max(t0, t1);
    return c;
  }
  PVr next_point(int32_t gv, uint64_t ready) {
    // The new vertex K is known only once the cell is in: its fetch cannot overlap.
    s.spu().advance_to(ready);
    kcur ^= 1;
    s.mfc_get(kbuf[kcur], L.pv + uint64_t(gv) * 16, 16, kTagPoint);
    if (!f.skip_tag_wait) s.tag_wait(1u << kTagPoint);
    PVr p;
    p.v = ld<PVm>(kbuf[kcur], s.spu().cycle(), &p.t);
    return p;
  }
  void end_ray() {
    // A ray that ended on opacity may leave a prefetch in flight: wait before the buffer is reused.
    if (in_flight) s.tag_wait(1u << (kTagCell + (cur ^ 1)));
    in_flight = false;
  }
};

// ---- the PPE's view: loads through L1/L2 from main memory ---------------------------------

struct PpeMem {
  Ppe& p;
  const Layout& L;
  const VisRec* vr = nullptr;
  template <typename T>
  T ld(uint64_t ea, uint64_t ready, uint64_t* t) {
    T v;
    std::memcpy(&v, p.load(ea, sizeof(T), ready, t), sizeof(T));
    return v;
  }
  CellR entry_cell(int32_t c) { return next_cell(c); }
  PVr entry_point(int q, int32_t g) {
    (void)q;
    PVr r;
    r.v = ld<PVm>(L.pv + uint64_t(g) * 16, p.core().cycle(), &r.t);
    return r;
  }
  PVr entry_k(int32_t g) { return entry_point(0, g); }
  const BinM* bin(int i, uint64_t ready, uint64_t* t) {
    return reinterpret_cast<const BinM*>(p.load(L.tables + uint64_t(i) * 32, 32, ready + 2, t));
  }
  int exit_of(int code, uint64_t ready, uint64_t* t) {
    return int(int8_t(*p.load(L.exit_table + uint64_t(code), 1, ready, t)));
  }
  void request(int32_t) {}
  CellR next_cell(int32_t c) {
    CellR r;
    uint64_t t0, t1;
    std::memcpy(r.v, p.load(L.lc + uint64_t(c) * 32, 16, p.core().cycle(), &t0), 16);
    std::memcpy(r.n, p.load(L.lc + uint64_t(c) * 32 + 16, 16, p.core().cycle(), &t1), 16);
    r.t = std::max(t0, t1);
    return r;
  }
  PVr next_point(int32_t g, uint64_t ready) {
    PVr r;
    r.v = ld<PVm>(L.pv + uint64_t(g) * 16, ready, &r.t);
    return r;
  }
  void end_ray() {}
};

// ---- PPE stages shared by Algorithm 2 and the baseline ------------------------------------

// Algorithm 2, line 1: rotate L_v into the camera frame (the golden's project(), in double
// on the PPE's FPU), snap to 1/4096 pixel, store the rotated L_v.
void rotate(Ppe& ppe, const Layout& L) {
  Core& c = ppe.core();
  const Vec3 eye{L.eye[0], L.eye[1], L.eye[2]}, r{L.right[0], L.right[1], L.right[2]},
      d{L.down[0], L.down[1], L.down[2]}, f{L.fwd[0], L.fwd[1], L.fwd[2]}, o{L.origin[0], L.origin[1], L.origin[2]};
  const double kMaxCoord = double(i64(1) << 30);
  const uint64_t t0 = c.cycle();
  for (uint32_t i = 0; i < L.nv; ++i) {
    uint64_t t;
    vfray::Vertex q;
    std::memcpy(&q, ppe.load(L.lv + uint64_t(i) * 16, 16, c.cycle(), &t), 16);
    const Vec3 cv = Vec3(q.x, q.y, q.z) - o - eye;
    const double xr = dot(cv, r), yd = dot(cv, d), zf = dot(cv, f);
    const double xp = xr / L.ps + L.width / 2.0, yp = yd / L.ps + L.height / 2.0;
    PVm out;
    out.z = float(zf - L.zc0);
    const double X = std::nearbyint(xp * double(kSub)), Y = std::nearbyint(yp * double(kSub));
    const bool ok = std::fabs(X) < kMaxCoord && std::fabs(Y) < kMaxCoord;
    if (!ok) throw param_error("cell: view too close: projected vertices lie more than 262144 pixels off centre");
    out.X = int32_t(X);
    out.Y = int32_t(Y);
    out.s = q.s;
    // Cost: the sequence on the PPE's FPU (VMX for the three dot products): 6 subtracts, 3 dot
    // products (3 mul + 2 add), 2 divides (~30 cycles, unpipelined), 2 adds, a subtract, 2
    // multiplies, 2 rounds, 2 converts, 2 range compares, a branch; 4 stores.
    uint64_t v = c.issue(Pipe::kEven, c.params().dp, t);
    for (int k = 0; k < 5; ++k) v = c.issue(Pipe::kEven, c.params().dp, k % 2 ? v : t);
    for (int k = 0; k < 9; ++k) c.issue(Pipe::kEven, c.params().dp, v);
    v += uint64_t(3 * c.params().dp);
    v = c.sequence(2, 0, 30, v);
    for (int k = 0; k < 9; ++k) v = c.issue(Pipe::kEven, c.params().dp, v);
    c.branch(!ok, false, 100, v);
    std::memcpy(ppe.store(L.pv + uint64_t(i) * 16, 16, v), &out, 16);
  }
  ppe.phase(0) += c.cycle() - t0;
}

struct VisBox {
  int32_t u0, v0, u1, v1;
};

// Algorithm 2, line 2: the visible faces (external faces whose outward projection winds
// negatively), exact integer test as the golden; their records go to main memory.
std::vector<VisBox> visible_faces(Ppe& ppe, const Layout& L) {
  Core& c = ppe.core();
  const uint64_t t0 = c.cycle();
  std::vector<VisBox> boxes;
  uint32_t nvis = 0;
  for (uint32_t e = 0; e < L.next; ++e) {
    uint64_t t, tc, ta, tb, tcc;
    uint32_t code;
    std::memcpy(&code, ppe.load(L.lext + uint64_t(e) * 4, 4, c.cycle(), &t), 4);
    const uint32_t cell = (code & 0x7fffffffu) >> 2;
    const int face = int(code & 3u);
    int32_t cv[4];
    std::memcpy(cv, ppe.load(L.lc + uint64_t(cell) * 32, 16, t + 2, &tc), 16);
    const int* lv = kFaceVerts[face];
    int32_t va = cv[lv[0]], vb = cv[lv[1]], vc = cv[lv[2]];
    if (code >> 31) std::swap(vb, vc);
    PVm A, B, C;
    std::memcpy(&A, ppe.load(L.pv + uint64_t(va) * 16, 16, tc + 2, &ta), 16);
    std::memcpy(&B, ppe.load(L.pv + uint64_t(vb) * 16, 16, tc + 2, &tb), 16);
    std::memcpy(&C, ppe.load(L.pv + uint64_t(vc) * 16, 16, tc + 2, &tcc), 16);
    const i64 area = (i64(B.X) - A.X) * (i64(C.Y) - A.Y) - (i64(B.Y) - A.Y) * (i64(C.X) - A.X);
    uint64_t v = std::max({ta, tb, tcc});
    for (int k = 0; k < 4; ++k) c.issue(Pipe::kEven, c.params().fx, v);
    v = c.issue(Pipe::kEven, c.params().conv, v + uint64_t(c.params().fx));
    v = c.issue(Pipe::kEven, c.params().conv, v);
    v = c.issue(Pipe::kEven, c.params().fx, v);
    c.branch(area >= 0, false, 101, v);
    if (area >= 0) continue;
    const i64 xmin = std::min({A.X, B.X, C.X}), xmax = std::max({A.X, B.X, C.X});
    const i64 ymin = std::min({A.Y, B.Y, C.Y}), ymax = std::max({A.Y, B.Y, C.Y});
    auto first = [](i64 lo) { return lo - kHalf >= 0 ? (lo - kHalf + kSub - 1) / kSub : -((kHalf - lo) / kSub); };
    auto last = [](i64 hi) { return hi - kHalf >= 0 ? (hi - kHalf) / kSub : -((kHalf - hi + kSub - 1) / kSub); };
    const i64 u0 = std::max<i64>(0, first(xmin)), u1 = std::min<i64>(L.width - 1, last(xmax));
    const i64 v0 = std::max<i64>(0, first(ymin)), v1 = std::min<i64>(L.height - 1, last(ymax));
    for (int k = 0; k < 20; ++k) v = c.issue(k % 2 ? Pipe::kOdd : Pipe::kEven, c.params().fx, k < 8 ? v : v + 2);
    c.branch(u0 > u1 || v0 > v1, false, 102, v);
    if (u0 > u1 || v0 > v1) continue;
    const VisRec rec{code, va, vb, vc};
    std::memcpy(ppe.store(L.vis + uint64_t(nvis) * 16, 16, v), &rec, 16);
    boxes.push_back({int32_t(u0), int32_t(v0), int32_t(u1), int32_t(v1)});
    ++nvis;
  }
  ppe.phase(1) += c.cycle() - t0;
  return boxes;
}

inline int side1(i64 ax, i64 ay, i64 bx, i64 by, i64 px, i64 py) {
  const i64 o = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
  if (o != 0) return o > 0 ? 1 : -1;
  if (by != ay) return ay > by ? 1 : -1;
  return (bx > ax) - (bx < ax);
}

// Algorithm 2, lines 3-6: project each visible face and hand each ray of its visible set to a
// consumer (an idle SPE, or the PPE's own walk in the baseline).
template <typename Fn>
void for_each_ray(Ppe& ppe, const Layout& L, const std::vector<VisBox>& boxes, Fn&& ray) {
  Core& c = ppe.core();
  for (uint32_t b = 0; b < boxes.size(); ++b) {
    uint64_t t;
    VisRec vr;
    std::memcpy(&vr, ppe.load(L.vis + uint64_t(b) * 16, 16, c.cycle(), &t), 16);
    PVm A, B, C;
    uint64_t ta, tb, tc;
    std::memcpy(&A, ppe.load(L.pv + uint64_t(vr.va) * 16, 16, t, &ta), 16);
    std::memcpy(&B, ppe.load(L.pv + uint64_t(vr.vb) * 16, 16, t, &tb), 16);
    std::memcpy(&C, ppe.load(L.pv + uint64_t(vr.vc) * 16, 16, t, &tc), 16);
    const uint64_t tv = std::max({ta, tb, tc});
    const VisBox& bx = boxes[b];
    for (int y = bx.v0; y <= bx.v1; ++y)
      for (int x = bx.u0; x <= bx.u1; ++x) {
        const i64 px = i64(x) * kSub + kHalf, py = i64(y) * kSub + kHalf;
        const bool in = side1(A.X, A.Y, B.X, B.Y, px, py) < 0 && side1(B.X, B.Y, C.X, C.Y, px, py) < 0 &&
                        side1(C.X, C.Y, A.X, A.Y, px, py) < 0;
        // covers(): three orientation tests (2 mulld + 3 sub + compare each), the pixel step.
        uint64_t v = tv;
        for (int k = 0; k < 3; ++k) {
          const uint64_t m = c.issue(Pipe::kEven, c.params().conv, v);
          c.issue(Pipe::kEven, c.params().conv, v);
          v = c.issue(Pipe::kEven, c.params().fx, m);
          v = c.issue(Pipe::kEven, c.params().fx, v);
        }
        c.issue(Pipe::kEven, c.params().fx, v);
        c.branch(in, false, 103, v);
        if (in) ray(b, vr, x, y);
      }
  }
}

// The per-pixel compositing of the golden's finish_pixel (segments in depth order, "over"),
// run by the PPE over the segment records; writes the image into main memory.
void composite(Ppe& ppe, const Layout& L, uint64_t nsegs, FrameCounters* fc) {
  Core& c = ppe.core();
  const uint64_t t0 = c.cycle();
  const size_t npix = size_t(L.width) * size_t(L.height);
  std::vector<uint32_t> count(npix + 1, 0);
  std::vector<SegRecM> segs(nsegs);
  for (uint64_t i = 0; i < nsegs; ++i) {
    uint64_t t;
    std::memcpy(&segs[i], ppe.load(L.segs + i * 32, 32, c.cycle(), &t), 32);
    c.issue(Pipe::kEven, c.params().fx, t);  // count[pixel]++ (load, add, store)
    c.issue(Pipe::kOdd, c.params().load, t);
    ++count[segs[i].pixel + 1];
  }
  for (size_t p = 0; p < npix; ++p) count[p + 1] += count[p];
  std::vector<uint32_t> order(nsegs), fill(count.begin(), count.end() - 1);
  for (uint64_t i = 0; i < nsegs; ++i) order[fill[segs[i].pixel]++] = uint32_t(i);
  c.advance_to(c.cycle() + npix + 2 * nsegs);  // the prefix sum and scatter: ~1 cycle per element
  const float ert = L.ert;
  std::vector<SegRecM> buf;
  for (size_t p = 0; p < npix; ++p) {
    const uint32_t n = count[p + 1] - count[p];
    float out[4] = {0, 0, 0, 0};
    if (n > 0) {
      buf.clear();
      for (uint32_t k = count[p]; k < count[p + 1]; ++k) buf.push_back(segs[order[k]]);
      if (n > 1) {
        ++fc->multi_segment_pixels;
        std::sort(buf.begin(), buf.end(), [](const SegRecM& a, const SegRecM& b) {
          return a.depth != b.depth ? a.depth < b.depth : a.vis < b.vis;
        });
        c.advance_to(c.cycle() + uint64_t(n) * 30);  // the insertion sort of a few records
      }
      float C[3] = {0, 0, 0}, A = 0;
      F1 ready{{0}, c.cycle()};
      for (uint32_t i = 0; i < n && A < ert; ++i) {
        const float w = 1.0f - A;
        for (int ch = 0; ch < 3; ++ch) C[ch] += w * buf[i].rgba[ch];
        A += w * buf[i].rgba[3];
        ready.t = c.issue(Pipe::kEven, c.params().fp, ready.t);
        for (int k = 0; k < 4; ++k) c.issue(Pipe::kEven, c.params().fp, ready.t);
        ready.t = c.issue(Pipe::kEven, c.params().fp, ready.t + uint64_t(c.params().fp));
      }
      for (int ch = 0; ch < 3; ++ch) out[ch] = C[ch];
      out[3] = A;
      std::memcpy(ppe.store(L.image + p * 16, 16, ready.t), out, 16);
    }
  }
  ppe.phase(3) += c.cycle() - t0;
}

void put_segment(Spe& s, SpeMem& m, int& slot_buf, uint32_t slot, const SegRecM& rec) {
  // Double-buffered results: wait for the put that last used this buffer, fill, put.
  const uint32_t lsa = m.out[slot_buf];
  s.tag_wait(1u << (kTagOut + slot_buf));
  std::memcpy(s.store(lsa, 16, s.spu().cycle()), &rec, 16);
  std::memcpy(s.store(lsa + 16, 16, s.spu().cycle()), reinterpret_cast<const uint8_t*>(&rec) + 16, 16);
  s.mfc_put(lsa, m.L.segs + uint64_t(slot) * 32, 32, kTagOut + slot_buf);
  slot_buf ^= 1;
}

}  // namespace

std::vector<std::pair<const char*, uint32_t>> spe_ls_budget(const CellParams& p) {
  return {{"code", uint32_t(p.sw.code_bytes)},
          {"stack", uint32_t(p.sw.stack_bytes)},
          {"lighting table", uint32_t((kTableBins + 1) * sizeof(BinM))},
          {"exit table", 64},
          {"visible-face record", 16},
          {"DMA list", 16 * 8},
          {"entry cell and vertices", 32 + 64},
          {"cell double buffer", 2 * 32},
          {"vertex double buffer", 2 * 16},
          {"segment double buffer", 2 * 32}};
}

Layout load_frame(CellMachine& m, const vfray::TetMesh& mesh, const RenderParams& p) {
  if (p.view.perspective) throw param_error("cell: the model renders orthographic views (no --perspective)");
  if (p.projection != Projection::kComposite)
    throw param_error("cell: the model renders the composite projection only");
  if (p.shading) throw param_error("cell: VF-Ray renders emission and absorption only: turn shading off");
  if (p.bit_accurate) throw param_error("cell: the Cell runs VF-Ray's float path (no bit-accurate datapath)");
  if (p.tf.gradient_opacity.points().size() != 1 || p.tf.gradient_opacity.points()[0].second != 1.0)
    throw param_error("cell: VF-Ray does not support gradient opacity");
  if (p.depth_cue > 0) throw param_error("cell: VF-Ray does not support depth cueing");
  CellBus& bus = m.bus();
  Layout L;
  L.width = p.view.width;
  L.height = p.view.height;
  L.nv = uint32_t(mesh.lv.size());
  L.nc = uint32_t(mesh.lc.size());
  L.next = uint32_t(mesh.lext.size());
  L.lv = bus.allocate("L_v", uint64_t(L.nv) * 16, "points: x, y, z, scalar");
  L.lc = bus.allocate("L_c", uint64_t(L.nc) * 32, "cells: 4 vertices, 4 neighbours");
  L.lext = bus.allocate("L_ext", uint64_t(L.next) * 4, "external faces");
  L.pv = bus.allocate("rotated L_v", uint64_t(L.nv) * 16, "screen X, Y (1/4096 px), depth, scalar");
  L.vis = bus.allocate("visible faces", uint64_t(L.next) * 16, "L_ext code, outward vertices");
  L.tables = bus.allocate("lighting table", uint64_t(kTableBins + 1) * 32, "node[4], slope[4] per bin");
  L.exit_table = bus.allocate("exit table", 64, "FindNextFace decision");
  L.seg_slots = 2 * uint64_t(L.width) * uint64_t(L.height) + 1024;
  L.segs = bus.allocate("segments", L.seg_slots * 32, "one record per ray");
  L.image = bus.allocate("image", uint64_t(L.width) * uint64_t(L.height) * 16, "float RGBA");
  uint8_t* mem = bus.memory();
  std::memcpy(mem + L.lv, mesh.lv.data(), size_t(L.nv) * 16);
  std::memcpy(mem + L.lc, mesh.lc.data(), size_t(L.nc) * 32);
  std::memcpy(mem + L.lext, mesh.lext.data(), size_t(L.next) * 4);
  const std::vector<BinM> bins = lighting_table(p.tf, &L.zero_below);
  std::memcpy(mem + L.tables, bins.data(), bins.size() * 32);
  const auto et = exit_table();
  std::memcpy(mem + L.exit_table, et.data(), 64);
  // The view: the golden's camera convention about the mesh centre (host software).
  const Volume frame = vfray::frame_volume(mesh);
  const Camera cam(frame, p.view);
  const Vec3 e = cam.eye(), r = cam.right(), d = cam.down(), f = cam.forward();
  for (int a = 0; a < 3; ++a) {
    L.eye[a] = a == 0 ? e.x : a == 1 ? e.y : e.z;
    L.right[a] = a == 0 ? r.x : a == 1 ? r.y : r.z;
    L.down[a] = a == 0 ? d.x : a == 1 ? d.y : d.z;
    L.fwd[a] = a == 0 ? f.x : a == 1 ? f.y : f.z;
    L.origin[a] = mesh.bbox_min[size_t(a)];
  }
  L.ps = cam.pixel_size();
  L.zc0 = dot(cam.centre() - e, f);
  L.inv_unit = float(1.0 / mesh.unit_length);
  L.ert = float(p.ert_threshold);
  return L;
}

void spe_program(Spe& s, const Layout& L, const Faults& f) {
  SpeMem m(s, L, f);
  LocalStore& ls = s.ls();
  const auto budget = spe_ls_budget(s.params());
  ls.allocate(budget[0].first, budget[0].second);
  ls.allocate(budget[1].first, budget[1].second);
  m.tables = ls.allocate(budget[2].first, budget[2].second);
  m.exit = ls.allocate(budget[3].first, budget[3].second);
  m.vis = ls.allocate(budget[4].first, budget[4].second);
  m.list = ls.allocate(budget[5].first, budget[5].second);
  // The entry cell and its four vertices side by side: the DMA list's local-store area.
  m.entry_cell_buf = ls.allocate(budget[6].first, budget[6].second);
  m.entry_pts = m.entry_cell_buf + 32;
  m.cellbuf[0] = ls.allocate("cell buffer 0", 32);
  m.cellbuf[1] = ls.allocate("cell buffer 1", 32);
  m.kbuf[0] = ls.allocate("vertex buffer 0", 16);
  m.kbuf[1] = ls.allocate("vertex buffer 1", 16);
  m.out[0] = ls.allocate("segment buffer 0", 32);
  m.out[1] = ls.allocate("segment buffer 1", 32);
  // The lighting table (128 KB) and the exit table into the local store, 16 KB per DMA.
  const uint32_t tb = uint32_t((kTableBins + 1) * 32), chunk = uint32_t(s.params().mfc.max_dma_bytes);
  if (s.params().sw.dma_lists) {
    std::vector<MfcListElement> el;
    for (uint32_t off = 0; off < tb; off += chunk)
      el.push_back(MfcListElement::make(std::min(chunk, tb - off), L.tables + off));
    s.store_list(m.list, el.data(), int(el.size()), s.spu().cycle());
    s.mfc_getl(m.tables, L.tables, m.list, uint32_t(el.size()) * 8, kTagInit);
  } else {
    for (uint32_t off = 0; off < tb; off += chunk)
      s.mfc_get(m.tables + off, L.tables + off, std::min(chunk, tb - off), kTagInit);
  }
  s.mfc_get(m.exit, L.exit_table, 64, kTagInit);
  s.tag_wait(1u << kTagInit);
  Ops o(s.spu());
  int out_buf = 0;
  for (;;) {
    // Algorithm 3, line 1: ask the PPE for a ray.
    s.write_mailbox(kRequest);
    const uint32_t vis = s.read_mailbox(), pixel = s.read_mailbox(), slot = s.read_mailbox();
    if (vis == kStop) break;
    m.begin(vis);
    const int x = int(pixel % uint32_t(L.width)), y = int(pixel / uint32_t(L.width));
    const WalkResult w = walk(o, m, L, m.vr, x, y);
    s.count_ray(w.cells);
    SegRecM rec{w.depth, vis, pixel, {w.rgba[0], w.rgba[1], w.rgba[2], w.rgba[3]}};
    put_segment(s, m, out_buf, slot, rec);
  }
  s.tag_wait(0xffffffffu);
  s.write_mailbox(kDone);
}

void ppe_cell_program(Ppe& ppe, const Layout& L, int spes, FrameCounters* fc) {
  rotate(ppe, L);
  const std::vector<VisBox> boxes = visible_faces(ppe, L);
  fc->visible_faces = boxes.size();
  Core& c = ppe.core();
  const uint64_t t0 = c.cycle();
  uint64_t slot = 0;
  int next = 0;
  // Send r to an idle SPE: poll the SPEs' outbound mailboxes round robin for a request.
  auto idle_spe = [&]() {
    for (;;) {
      const int k = next;
      next = (next + 1) % spes;
      const uint64_t before = c.cycle();
      if (ppe.mbox_status(k) > 0) {
        const uint32_t w = ppe.mbox_read(k);
        if (w != kRequest) throw Error(kExitInternal, "cell.PPE: unexpected mailbox word from SPE" + std::to_string(k));
        return k;
      }
      ppe.stats_ref().poll_cycles += c.cycle() - before;
    }
  };
  for_each_ray(ppe, L, boxes, [&](uint32_t b, const VisRec&, int x, int y) {
    if (slot >= L.seg_slots) throw param_error("cell: more ray segments than the segment region holds");
    const int k = idle_spe();
    const uint32_t words[3] = {b, uint32_t(y) * uint32_t(L.width) + uint32_t(x), uint32_t(slot)};
    ppe.mbox_write(k, words, 3);
    ++slot;
    ++ppe.stats_ref().rays_sent;
  });
  // Every SPE's next request gets kStop; then wait for each SPE's kDone (its last put has landed).
  std::vector<int> state(size_t(spes), 0);  // 0 running, 1 stopped, 2 done
  int done = 0;
  while (done < spes) {
    for (int k = 0; k < spes; ++k) {
      if (state[size_t(k)] == 2 || ppe.mbox_status(k) == 0) continue;
      const uint32_t w = ppe.mbox_read(k);
      if (w == kRequest && state[size_t(k)] == 0) {
        const uint32_t stop[3] = {kStop, kStop, kStop};
        ppe.mbox_write(k, stop, 3);
        state[size_t(k)] = 1;
      } else if (w == kDone && state[size_t(k)] == 1) {
        state[size_t(k)] = 2;
        ++done;
      } else {
        throw Error(kExitInternal, "cell.PPE: unexpected mailbox word from SPE" + std::to_string(k));
      }
    }
  }
  ppe.phase(2) += c.cycle() - t0;
  fc->rays = slot;
  composite(ppe, L, slot, fc);
}

void ppe_only_program(Ppe& ppe, const Layout& L, FrameCounters* fc) {
  rotate(ppe, L);
  const std::vector<VisBox> boxes = visible_faces(ppe, L);
  fc->visible_faces = boxes.size();
  Core& c = ppe.core();
  const uint64_t t0 = c.cycle();
  Ops o(c);
  PpeMem mem{ppe, L};
  uint64_t slot = 0;
  for_each_ray(ppe, L, boxes, [&](uint32_t b, const VisRec& vr, int x, int y) {
    if (slot >= L.seg_slots) throw param_error("cell: more ray segments than the segment region holds");
    const WalkResult w = walk(o, mem, L, vr, x, y);
    fc->cells += w.cells;
    fc->walk_failures += w.failed;
    SegRecM rec{
        w.depth, b, uint32_t(y) * uint32_t(L.width) + uint32_t(x), {w.rgba[0], w.rgba[1], w.rgba[2], w.rgba[3]}};
    std::memcpy(ppe.store(L.segs + slot * 32, 32, c.cycle()), &rec, 32);
    ++slot;
  });
  ppe.phase(2) += c.cycle() - t0;
  fc->rays = slot;
  composite(ppe, L, slot, fc);
}

}  // namespace vrw::bench::cell
