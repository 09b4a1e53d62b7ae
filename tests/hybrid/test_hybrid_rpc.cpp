// The ray projection cone: the VCU tree equals sequential front-to-back
// evaluation bit for bit (bit-accurate) and within a stated bound (float),
// and the integer "over" is a faithful "over".
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference/generators.h"
#include "reference/hybrid/hybrid.h"
#include "reference/hybrid/rpc.h"

namespace vrw {
namespace {

const Projection kAll[] = {Projection::kComposite, Projection::kMip, Projection::kFirstOpaque, Projection::kLastOpaque,
                           Projection::kWeightedSum};

std::vector<RpcLeaf> random_leaves(std::mt19937& rng, int n, const RpcFixed& r) {
  std::vector<RpcLeaf> v(static_cast<size_t>(n));
  std::uniform_int_distribution<int> pct(0, 99);
  for (auto& l : v) {
    l.valid = pct(rng) < 85;
    const int kind = pct(rng);
    // Mostly thin samples, some empty, some saturating (opaque).
    l.tau = kind < 30 ? 0 : kind < 90 ? std::uniform_int_distribution<int64_t>(1, 600)(rng) : r.psat;
    for (auto& c : l.c) c = std::uniform_int_distribution<int64_t>(0, int64_t(1) << r.accum_bits)(rng);
    l.value = std::uniform_int_distribution<int64_t>(0, 65535)(rng);
    l.opaque = pct(rng) < 10;
  }
  return v;
}

bool same(const RpcPixel& a, const RpcPixel& b) {
  return a.rgba[0] == b.rgba[0] && a.rgba[1] == b.rgba[1] && a.rgba[2] == b.rgba[2] && a.rgba[3] == b.rgba[3] &&
         a.terminated == b.terminated;
}

TEST(HybridRpc, TransparencyTableIsMonotone) {
  const RpcFixed r(Projection::kComposite, 16, 12, 0.99, 0);
  EXPECT_EQ(r.E(0), 1 << 16);
  EXPECT_EQ(r.E(r.psat), 0);
  for (int64_t x = 1; x <= r.psat; ++x) ASSERT_LE(r.E(x), r.E(x - 1)) << x;
  // One unit of depth (2^Q) halves the transparency.
  EXPECT_EQ(r.E(4096), 1 << 15);
}

TEST(HybridRpc, TreeEqualsSequentialExactly) {
  std::mt19937 rng(7);
  long long checked = 0, cut = 0;
  for (Projection p : kAll)
    for (double ert : {1.0, 0.99, 0.6})
      for (int n : {1, 2, 3, 7, 64, 100, 255, 256, 511}) {
        const RpcFixed r(p, 16, 12, ert, uint64_t(1) << 20);
        RpcScratch sc;
        for (int rep = 0; rep < 20; ++rep) {
          const auto leaves = random_leaves(rng, n, r);
          const RpcPixel t = rpc_tree_fixed(r, leaves.data(), n, sc), s = rpc_sequential_fixed(r, leaves.data(), n);
          ASSERT_TRUE(same(t, s)) << to_string(p) << " n=" << n << " ert=" << ert << " rep=" << rep << ": tree "
                                  << t.rgba[0] << "," << t.rgba[3] << " seq " << s.rgba[0] << "," << s.rgba[3];
          ++checked;
          cut += t.terminated;
        }
      }
  EXPECT_GT(cut, 50);  // early termination was exercised
  EXPECT_EQ(checked, 5 * 3 * 9 * 20);
}

// The property the tree rests on: compositing a ray equals compositing its
// front part and then its back part from the front part's depth, for every
// split point (so any bracketing of the VCUs gives the same pixel).
TEST(HybridRpc, IntegerOverIsAssociativeAtEverySplit) {
  std::mt19937 rng(11);
  const RpcFixed r(Projection::kComposite, 16, 12, 0.97, 0);
  for (int rep = 0; rep < 30; ++rep) {
    const int n = 90;
    auto leaves = random_leaves(rng, n, r);
    const RpcPixel whole = rpc_sequential_fixed(r, leaves.data(), n);
    for (int m = 0; m <= n; ++m) {
      // Front segment, then the back segment with the front's depth prepended
      // as one already-composited "virtual" leaf of colour 0.
      int64_t depth = 0;
      for (int k = 0; k < m; ++k) depth = r.sat(depth + (leaves[size_t(k)].valid ? leaves[size_t(k)].tau : 0));
      const RpcPixel front = rpc_sequential_fixed(r, leaves.data(), m);
      std::vector<RpcLeaf> back(leaves.begin() + m, leaves.end());
      RpcLeaf pre;
      pre.valid = true;
      pre.tau = depth;
      back.insert(back.begin(), pre);
      const RpcPixel tail = rpc_sequential_fixed(r, back.data(), int(back.size()));
      // The virtual leaf adds exactly the front's alpha when not cut by ERT.
      if (!front.terminated && (int64_t(1) << 16) - r.E(depth) < r.ert) {
        for (int q = 0; q < 3; ++q) ASSERT_EQ(front.rgba[q] + tail.rgba[q], whole.rgba[q]) << m;
        ASSERT_EQ(tail.rgba[3], whole.rgba[3]) << m;
      }
    }
  }
}

TEST(HybridRpc, IntegerOverMatchesFloatOver) {
  // The log-domain integer over against the classical float over on the same
  // opacities: within 2^-9 in colour and alpha at Q = 12, AB = 16.
  std::mt19937 rng(3);
  const RpcFixed r(Projection::kComposite, 16, 12, 1.0, 0);
  double worst = 0;
  for (int rep = 0; rep < 200; ++rep) {
    const int n = 256;
    std::vector<RpcLeaf> L(static_cast<size_t>(n));
    std::vector<RpcLeafFloat> F(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double a = std::uniform_real_distribution<double>(0, 0.05)(rng);
      const double c = std::uniform_real_distribution<double>(0, 1)(rng);
      L[size_t(k)].valid = F[size_t(k)].valid = true;
      L[size_t(k)].tau = std::llround(-std::log2(1 - a) * 4096);
      F[size_t(k)].alpha = float(1 - std::exp2(-double(L[size_t(k)].tau) / 4096));  // same quantised opacity
      for (int q = 0; q < 3; ++q) {
        L[size_t(k)].c[q] = std::llround(c * 65536);
        F[size_t(k)].c[q] = float(double(L[size_t(k)].c[q]) / 65536);
      }
    }
    const RpcPixel i = rpc_sequential_fixed(r, L.data(), n);
    const RpcFloatPixel f = rpc_sequential_float(Projection::kComposite, F.data(), n, 2.0f, 0);
    for (int q = 0; q < 4; ++q) worst = std::max(worst, std::fabs(double(i.rgba[q]) / 65536 - f.rgba[q]));
  }
  EXPECT_LT(worst, 1.0 / 512);
}

TEST(HybridRpc, FloatTreeWithinBoundOfSequential) {
  // Float "over" is associative up to rounding: |tree - sequential| <= 1e-5
  // for rays of up to 1024 samples (float32 sequential accumulation, double
  // tree; the bound is ~ n * 2^-24 with margin).
  std::mt19937 rng(5);
  double worst = 0;
  for (Projection p : kAll)
    for (int n : {5, 64, 300, 1024}) {
      std::vector<RpcLeafFloat> F(static_cast<size_t>(n));
      std::uniform_real_distribution<float> u(0, 1);
      for (auto& l : F) {
        l.valid = u(rng) < 0.9f;
        l.alpha = u(rng) < 0.3f ? 0.0f : 0.08f * u(rng);
        for (auto& c : l.c) c = u(rng);
        l.value = u(rng);
        l.opaque = u(rng) < 0.1f;
      }
      const RpcFloatPixel t = rpc_tree_float(p, F.data(), n, 0.01),
                          s = rpc_sequential_float(p, F.data(), n, 2.0f, 0.01);
      for (int q = 0; q < 4; ++q) worst = std::max(worst, double(std::fabs(t.rgba[q] - s.rgba[q])));
    }
  EXPECT_LT(worst, 1e-5);
}

TEST(HybridRpc, WholeImageTreeEqualsSequentialForEveryScheme) {
  const Volume v = make_marschner_lobb(32);
  for (Projection p : kAll) {
    HybridParams hp;
    hp.render.tf = TransferFunction::preset("ml");
    hp.render.view.width = hp.render.view.height = 48;
    hp.render.view.azimuth = 25;
    hp.render.view.elevation = 15;
    hp.render.projection = p;
    hp.render.ert_threshold = 0.9;
    hp.render.bit_accurate = true;
    hp.slice_samples = 2;
    hp.rpc_order = RpcOrder::kTree;
    const HybridResult t = render_hybrid(v, hp);
    hp.rpc_order = RpcOrder::kSequential;
    const HybridResult s = render_hybrid(v, hp);
    EXPECT_EQ(t.base_fixed.rgba, s.base_fixed.rgba) << to_string(p);
    EXPECT_EQ(t.stats.render.early_terminated, s.stats.render.early_terminated);
    long long lit = 0;
    for (size_t i = 3; i < t.base_fixed.rgba.size(); i += 4) lit += t.base_fixed.rgba[i] > 0;
    EXPECT_GT(lit, 100) << to_string(p);
  }
}

}  // namespace
}  // namespace vrw
