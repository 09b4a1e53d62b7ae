#include "reference/hybrid/rpc.h"

#include <algorithm>
#include <cmath>

namespace vrw {

RpcFixed::RpcFixed(Projection p, int AB, int Q, double ert_threshold, uint64_t xs)
    : projection(p), accum_bits(AB), depth_frac_bits(Q), xray_scale(xs) {
  ert = std::llround(ert_threshold * double(int64_t(1) << AB));
  psat = int64_t(AB + 1) << Q;
  mantissa.resize(size_t(1) << Q);
  for (size_t f = 0; f < mantissa.size(); ++f)
    mantissa[f] = std::llround(std::ldexp(std::exp2(-double(f) / double(mantissa.size())), AB));
}

int rpc_leaves_for(int samples) {
  int n = 1;
  while (n < samples) n <<= 1;
  return n;
}
int rpc_levels_for(int samples) {
  int l = 0;
  while ((1 << l) < samples) ++l;
  return l;
}

namespace {

// Leaf terms of the composite "over" for prefix depth O.
inline void composite_terms(const RpcFixed& r, const RpcLeaf& lf, int64_t O, int64_t out[4]) {
  const int AB = r.accum_bits;
  const int64_t one = int64_t(1) << AB, e0 = r.E(O);
  if (!lf.valid || lf.tau == 0 || one - e0 >= r.ert) {
    out[0] = out[1] = out[2] = out[3] = 0;
    return;
  }
  const int64_t w = e0 - r.E(r.sat(O + lf.tau));
  for (int q = 0; q < 3; ++q) out[q] = (w * lf.c[q] + (one >> 1)) >> AB;
  out[3] = w;
}

RpcPixel finish(const RpcFixed& r, int64_t v[4], bool found, uint64_t xsum) {
  RpcPixel px;
  const int64_t one = int64_t(1) << r.accum_bits;
  switch (r.projection) {
    case Projection::kMip:
      if (found) px.rgba[0] = px.rgba[1] = px.rgba[2] = v[0], px.rgba[3] = one;
      break;
    case Projection::kWeightedSum: {
      const int64_t x =
          int64_t(std::min<unsigned __int128>((unsigned __int128)one, ((unsigned __int128)xsum * r.xray_scale) >> 32));
      px.rgba[0] = px.rgba[1] = px.rgba[2] = x;
      px.rgba[3] = one;
      break;
    }
    case Projection::kFirstOpaque:
    case Projection::kLastOpaque:
      if (found) px.rgba[0] = v[0], px.rgba[1] = v[1], px.rgba[2] = v[2], px.rgba[3] = one;
      break;
    case Projection::kComposite:
      for (int q = 0; q < 4; ++q) px.rgba[q] = std::min(one, v[q]);
      break;
  }
  return px;
}

}  // namespace

RpcPixel rpc_tree_fixed(const RpcFixed& r, const RpcLeaf* leaves, int count, RpcScratch& sc) {
  const int N = rpc_leaves_for(count);
  const size_t nodes = size_t(2) * N;
  for (auto& s : sc.s) s.assign(nodes, 0);
  sc.f.assign(nodes, 0);
  auto leaf = [&](int k) -> const RpcLeaf* { return k < count ? &leaves[k] : nullptr; };
  if (r.projection == Projection::kComposite) {
    sc.d.assign(nodes, 0);
    sc.o.assign(nodes, 0);
    for (int k = 0; k < count; ++k) sc.d[size_t(N + k)] = leaves[k].valid ? leaves[k].tau : 0;
    for (int i = N - 1; i >= 1; --i) sc.d[size_t(i)] = r.sat(sc.d[size_t(2 * i)] + sc.d[size_t(2 * i + 1)]);  // up
    sc.o[1] = 0;
    for (int i = 1; i < N; ++i) {  // down: prefix depth of each subtree
      sc.o[size_t(2 * i)] = sc.o[size_t(i)];
      sc.o[size_t(2 * i + 1)] = r.sat(sc.o[size_t(i)] + sc.d[size_t(2 * i)]);
    }
    if (N == 1) sc.o[1] = 0;
    for (int k = 0; k < count; ++k) {  // leaves
      int64_t t[4];
      composite_terms(r, leaves[k], sc.o[size_t(N + k)], t);
      for (int q = 0; q < 4; ++q) sc.s[q][size_t(N + k)] = t[q];
    }
    for (int i = N - 1; i >= 1; --i)  // up: sums
      for (int q = 0; q < 4; ++q) sc.s[q][size_t(i)] = sc.s[q][size_t(2 * i)] + sc.s[q][size_t(2 * i + 1)];
    int64_t v[4] = {sc.s[0][1], sc.s[1][1], sc.s[2][1], sc.s[3][1]};
    RpcPixel px = finish(r, v, true, 0);
    // ERT flag: some valid sample was cut off (depth at the root exceeds the cut).
    const int64_t one = int64_t(1) << r.accum_bits;
    for (int k = 0; k < count && !px.terminated; ++k)
      px.terminated = leaves[k].valid && leaves[k].tau > 0 && one - r.E(sc.o[size_t(N + k)]) >= r.ert;
    return px;
  }
  // Non-composite schemes: one up-sweep of (found, value[3]) or a sum.
  for (int k = 0; k < N; ++k) {
    const RpcLeaf* lf = leaf(k);
    const size_t i = size_t(N + k);
    if (!lf || !lf->valid) continue;
    if (r.projection == Projection::kMip || r.projection == Projection::kWeightedSum) {
      sc.s[0][i] = lf->value;
      sc.f[i] = 1;
    } else if (lf->opaque) {
      for (int q = 0; q < 3; ++q) sc.s[q][i] = lf->c[q];
      sc.f[i] = 1;
    }
  }
  for (int i = N - 1; i >= 1; --i) {
    const size_t a = size_t(2 * i), b = size_t(2 * i + 1), o = size_t(i);
    switch (r.projection) {
      case Projection::kMip:
        sc.s[0][o] = std::max(sc.s[0][a], sc.s[0][b]);
        break;
      case Projection::kWeightedSum:
        sc.s[0][o] = sc.s[0][a] + sc.s[0][b];
        break;
      case Projection::kFirstOpaque:
      case Projection::kLastOpaque: {
        const bool front = r.projection == Projection::kFirstOpaque;
        const size_t pick = front ? (sc.f[a] ? a : b) : (sc.f[b] ? b : a);
        for (int q = 0; q < 3; ++q) sc.s[q][o] = sc.s[q][pick];
        break;
      }
      default:
        break;
    }
    sc.f[o] = sc.f[a] | sc.f[b];
  }
  int64_t v[4] = {sc.s[0][1], sc.s[1][1], sc.s[2][1], 0};
  return finish(r, v, sc.f[1] != 0, uint64_t(sc.s[0][1]));
}

RpcPixel rpc_sequential_fixed(const RpcFixed& r, const RpcLeaf* leaves, int count) {
  int64_t v[4] = {0, 0, 0, 0};
  bool found = false, cut = false;
  uint64_t xsum = 0;
  int64_t O = 0;
  const int64_t one = int64_t(1) << r.accum_bits;
  for (int k = 0; k < count; ++k) {
    const RpcLeaf& lf = leaves[k];
    if (!lf.valid) continue;
    switch (r.projection) {
      case Projection::kComposite: {
        if (one - r.E(O) >= r.ert) {
          for (int j = k; j < count && !cut; ++j) cut = leaves[j].valid && leaves[j].tau > 0;
          k = count;
          break;
        }
        int64_t t[4];
        composite_terms(r, lf, O, t);
        for (int q = 0; q < 4; ++q) v[q] += t[q];
        O = r.sat(O + lf.tau);
        break;
      }
      case Projection::kMip:
        v[0] = std::max(v[0], lf.value);
        found = true;
        break;
      case Projection::kWeightedSum:
        xsum += uint64_t(lf.value);
        break;
      case Projection::kFirstOpaque:
      case Projection::kLastOpaque:
        if (lf.opaque) {
          for (int q = 0; q < 3; ++q) v[q] = lf.c[q];
          found = true;
          if (r.projection == Projection::kFirstOpaque) k = count;
        }
        break;
    }
  }
  RpcPixel px = finish(r, v, r.projection == Projection::kComposite || found, xsum);
  px.terminated = cut;
  return px;
}

RpcFloatPixel RpcFloatAccum::finish(bool terminated) const {
  RpcFloatPixel px;
  if (p == Projection::kWeightedSum) {
    const float x = float(std::min(1.0, xsum * xray_scale));
    px.rgba[0] = px.rgba[1] = px.rgba[2] = x;
    px.rgba[3] = 1;
  } else if (p == Projection::kComposite) {
    for (int q = 0; q < 3; ++q) px.rgba[q] = C[q];
    px.rgba[3] = A;
  } else if (found) {
    for (int q = 0; q < 3; ++q) px.rgba[q] = C[q];
    px.rgba[3] = 1;
  }
  px.terminated = terminated;
  return px;
}

RpcFloatPixel rpc_sequential_float(Projection p, const RpcLeafFloat* leaves, int count, float ert, double xs) {
  RpcFloatAccum acc(p, ert, xs);
  bool cut = false;
  for (int k = 0; k < count; ++k) {
    if (!leaves[k].valid) continue;
    acc.add(leaves[k]);
    if (acc.stop) {
      for (int j = k + 1; j < count && acc.ert_stop && !cut; ++j) cut = leaves[j].valid && leaves[j].alpha > 0;
      break;
    }
  }
  return acc.finish(cut);
}

RpcFloatPixel rpc_tree_float(Projection p, const RpcLeafFloat* leaves, int count, double xs) {
  const int N = rpc_leaves_for(count);
  struct Node {
    double c[3] = {0, 0, 0};
    double t = 1;  // transparency (composite) / value (MIP, sum)
    bool found = false;
  };
  std::vector<Node> nd(size_t(2) * N);
  for (int k = 0; k < count; ++k) {
    const RpcLeafFloat& lf = leaves[k];
    Node& n = nd[size_t(N + k)];
    if (p == Projection::kComposite) {
      const double a = lf.valid ? lf.alpha : 0.0;
      for (int q = 0; q < 3; ++q) n.c[q] = a * lf.c[q];
      n.t = 1 - a;
    } else if (lf.valid && (p == Projection::kMip || p == Projection::kWeightedSum)) {
      n.c[0] = lf.value;
      n.found = true;
    } else if (lf.valid && lf.opaque) {
      for (int q = 0; q < 3; ++q) n.c[q] = lf.c[q];
      n.found = true;
    }
  }
  if (p != Projection::kComposite)
    for (int k = count; k < N; ++k) nd[size_t(N + k)].t = 0;
  for (int i = N - 1; i >= 1; --i) {
    const Node &a = nd[size_t(2 * i)], &b = nd[size_t(2 * i + 1)];
    Node& o = nd[size_t(i)];
    switch (p) {
      case Projection::kComposite:
        for (int q = 0; q < 3; ++q) o.c[q] = a.c[q] + a.t * b.c[q];
        o.t = a.t * b.t;
        break;
      case Projection::kMip:
        o.c[0] = std::max(a.c[0], b.c[0]);
        break;
      case Projection::kWeightedSum:
        o.c[0] = a.c[0] + b.c[0];
        break;
      default: {
        const Node& pick = p == Projection::kFirstOpaque ? (a.found ? a : b) : (b.found ? b : a);
        for (int q = 0; q < 3; ++q) o.c[q] = pick.c[q];
      }
    }
    o.found = a.found || b.found;
  }
  const Node& root = nd[1];
  RpcFloatAccum acc(p, 1.0f, xs);
  for (int q = 0; q < 3; ++q) acc.C[q] = float(root.c[p == Projection::kMip ? 0 : q]);
  acc.A = float(1 - root.t);
  acc.found = root.found;
  acc.xsum = root.c[0];
  return acc.finish(false);
}

}  // namespace vrw
