// RPC: the ray projection cone, a binary tree of N-1 voxel combination units
// (VCUs) that reduces the N samples of one ray to one base-plane pixel
// (Section 5.2), for all five projection schemes. N is the number of samples
// per ray rounded up to a power of two (Cube-3: N = n, one sample per slice);
// missing leaves are identity elements.
//
// Tree order (what the model must build): heap numbering, node i (1..N-1) has
// children 2i (front) and 2i+1 (back); leaf N+k holds sample k, front to back.
// Level l of the tree holds nodes 2^l .. 2^(l+1)-1; the root is level 0.
//
// Every VCU operation is associative exactly, so the tree equals sequential
// front-to-back evaluation bit for bit, for any tree shape:
//   MIP:          max of the valid sample values (V bits).
//   weighted sum: sum of the valid sample values (64-bit), then (sum*XS) >> 32.
//   first opaque: the front child's (found, colour) if found, else the back's.
//   last opaque:  the back child's if found, else the front's.
//   composite:    integer "over" in the optical-depth (log-transparency) domain.
//
// Composite. Transparency is 2^-P for an optical depth P (Q = depth_frac_bits
// fraction, log2 units); each sample has depth tau_k from the shader. The
// transparency table is E(x) = M[x mod 2^Q] >> (x >> Q) for x < PSAT =
// (AB+1)*2^Q, 0 beyond, with M[f] = round(2^AB * 2^(-f/2^Q)), E(0) = 2^AB;
// E is non-increasing. Sample k's weight is w_k = E(P_k) - E(P_k + tau_k),
// P_k = the saturating (at PSAT) prefix sum of tau before k; its colour term is
// (w_k*c_k + 2^(AB-1)) >> AB per channel. Pixel = (sum of colour terms, sum of
// w_k); the weights telescope, so A = 2^AB - E(P_end) exactly. Early ray
// termination: sample k counts only while 2^AB - E(P_k) < ERT (i.e. A before
// it is below the threshold). Saturating addition of non-negative integers
// and plain integer sums are associative, and each term depends only on its
// own prefix, so the result is independent of the evaluation order. The tree
// computes it in three pipelined sweeps over the same N-1 VCUs:
//   up:    D(i) = sat(D(2i) + D(2i+1))              (segment depth, PSAT-saturating)
//   down:  O(1) = 0; O(2i) = O(i); O(2i+1) = sat(O(i) + D(2i))  (prefix depth)
//   leaf:  w_k, colour terms from O(N+k) and tau_k
//   up:    (C, A)(i) = (C, A)(2i) + (C, A)(2i+1)
// Widths: depth sums PSAT-saturating, ceil(log2(PSAT+1)) bits; colour and
// alpha sums AB+1 bits (each term <= w_k, sum of w_k <= 2^AB).
// Sequential: O = 0; for each k while 2^AB - E(O) < ERT: terms from O, tau_k;
// O = sat(O + tau_k). The same integers, so the same pixel.
//
// Float: the classical "over" (C, T) = (C_f + T_f*C_b, T_f*T_b) with leaves
// (a*c, 1-a); sequential front to back with early termination is the float
// caster's path, the tree is exercised by the tests (|tree - seq| bound there).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reference/render_params.h"

namespace vrw {

struct RpcLeaf {
  int64_t tau = 0;           // optical depth (composite)
  int64_t c[3] = {0, 0, 0};  // shaded colour, AB bits
  int64_t value = 0;         // sample value (MIP, weighted sum), V bits
  bool opaque = false;       // first/last opaque
  bool valid = false;        // inside the data box
};
struct RpcPixel {
  int64_t rgba[4] = {0, 0, 0, 0};  // AB bits (MIP: the V-bit value in R, G, B)
  bool terminated = false;         // ERT cut some sample off
};

struct RpcFixed {
  Projection projection = Projection::kComposite;
  int accum_bits = 16, depth_frac_bits = 12;
  int64_t ert = 0;          // AB bits
  uint64_t xray_scale = 0;  // XS
  int64_t psat = 0;
  std::vector<int64_t> mantissa;  // M, 2^Q entries
  RpcFixed(Projection p, int accum_bits, int depth_frac_bits, double ert_threshold, uint64_t xray_scale);
  int64_t E(int64_t x) const {
    return x >= psat ? 0 : mantissa[size_t(x & ((int64_t(1) << depth_frac_bits) - 1))] >> (x >> depth_frac_bits);
  }
  int64_t sat(int64_t x) const { return x < psat ? x : psat; }
};

int rpc_leaves_for(int samples);  // N: power of two >= samples
int rpc_levels_for(int samples);  // log2 N

// The tree (scratch is resized as needed; reuse it across rays).
struct RpcScratch {
  std::vector<int64_t> d, o, s[4];
  std::vector<uint8_t> f;
};
RpcPixel rpc_tree_fixed(const RpcFixed& rpc, const RpcLeaf* leaves, int count, RpcScratch& scratch);
RpcPixel rpc_sequential_fixed(const RpcFixed& rpc, const RpcLeaf* leaves, int count);

struct RpcLeafFloat {
  float alpha = 0;  // step-corrected opacity
  float c[3] = {0, 0, 0};
  float value = 0;
  bool opaque = false, valid = false;
};
struct RpcFloatPixel {
  float rgba[4] = {0, 0, 0, 0};
  bool terminated = false;
};
// Sequential front-to-back evaluation one valid leaf at a time (what
// rpc_sequential_float does over an array), so a caster can stop producing
// leaves once `stop`: no later leaf can change the pixel (early ray
// termination, first opaque found). After an ERT stop the pixel counts as
// terminated when a later valid leaf has alpha > 0 (the caller looks).
struct RpcFloatAccum {
  Projection p = Projection::kComposite;
  float ert = 1;
  double xray_scale = 0;
  float C[3] = {0, 0, 0}, A = 0;
  bool found = false, stop = false, ert_stop = false;
  double xsum = 0;
  RpcFloatAccum() = default;
  RpcFloatAccum(Projection proj, float ert_threshold, double xs) : p(proj), ert(ert_threshold), xray_scale(xs) {}
  void add(const RpcLeafFloat& lf);
  RpcFloatPixel finish(bool terminated) const;
};

inline void RpcFloatAccum::add(const RpcLeafFloat& lf) {
  if (p == Projection::kComposite) {
    if (lf.alpha <= 0) return;
    const float w = (1.0f - A) * lf.alpha;
    for (int q = 0; q < 3; ++q) C[q] += w * lf.c[q];
    A += w;
    if (A >= ert) stop = ert_stop = true;
  } else if (p == Projection::kMip) {
    C[0] = C[1] = C[2] = std::max(C[0], lf.value);
    found = true;
  } else if (p == Projection::kWeightedSum) {
    xsum += lf.value;
  } else if (lf.opaque) {
    for (int q = 0; q < 3; ++q) C[q] = lf.c[q];
    found = true;
    if (p == Projection::kFirstOpaque) stop = true;
  }
}

// xray_scale: the weighted-sum factor (gain * sample length / diagonal).
RpcFloatPixel rpc_sequential_float(Projection p, const RpcLeafFloat* leaves, int count, float ert, double xray_scale);
RpcFloatPixel rpc_tree_float(Projection p, const RpcLeafFloat* leaves, int count, double xray_scale);

}  // namespace vrw
