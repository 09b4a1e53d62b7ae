// Block tests of VOGUE's COLOSSUS cascade and COMET at their ports, against the golden stages
// (reference/image_order_fixed.h stage 8, shading, and stage 9, compositing).
//
// The golden's stages are reached through its one entry point, fixed_datapath_ray:
//  - stage 8 alone: a one-sample ray under first-opaque projection with every LUT entry opaque
//    returns the sample's shaded, depth-cued colour c as its pixel;
//  - stage 9: a whole ray's pixel under each projection scheme.
// The blocks' inputs are what their upstream blocks give, computed with the model's untimed cores
// (rex_reconstruct over the voxels around the point, lut_classify; COLOSSUS cores for COMET's
// input). The blocks are driven at their ports, one sample per clock, and must give the golden's
// integers exactly, at their pipeline latency. One elaboration per TEST.
#include <gtest/gtest.h>

#include <random>

#include "models/vogue/rtl_models/colossus.h"
#include "models/vogue/rtl_models/comet.h"
#include "models/vogue/rtl_models/timing.h"
#include "models/vogue/testbench/bench.h"
#include "models/vogue/tlm/unit_pipeline.h"
#include "reference/generators.h"
#include "reference/image_order_fixed.h"
#include "tests/common/sc_test_kit.h"

using namespace sc_core;
using namespace vrw;
using namespace vrw::rtl::vogue;
using vrw::test::Clocked;

// The kit's fixture (claims the process's one elaboration).
class VogueShading : public vrw::test::ScTest {};

namespace {

RenderParams scene(GradientMode m, int size) {
  RenderParams p;
  p.view.azimuth = 40, p.view.elevation = 25;
  p.view.width = p.view.height = size;
  p.tf = TransferFunction::preset("ml");
  p.gradient = m;
  p.bit_accurate = true;
  p.threads = 1;
  return p;
}

// The sample at position P (index space, pos_frac_bits) as the LUTs hand it to COLOSSUS.
ShadedSample lut_output(const Volume& vol, const VogueParams& vp, const tlmc::vogue::UnitDatapath& dp,
                        const int64_t P[3], int64_t cue, int32_t ray, int32_t pixel, int k, bool last) {
  const int F = vp.widths.pos_frac_bits, W = vp.widths.weight_bits, vshift = 16 - vp.widths.voxel_bits;
  SampleTag t;
  int base[3];
  for (int a = 0; a < 3; ++a) {
    base[a] = int(P[a] >> F);
    t.P[a] = P[a];
    t.w[a] = int32_t((P[a] & ((int64_t(1) << F) - 1)) >> (F - W));
  }
  t.ray = ray, t.pixel = pixel, t.k = k, t.last = last, t.cue = cue;
  int32_t win[64];
  for (int dz = -1; dz <= 2; ++dz)
    for (int dy = -1; dy <= 2; ++dy)
      for (int dx = -1; dx <= 2; ++dx)
        win[window_index(dx, dy, dz)] = int32_t(vol.at_or_zero(base[0] + dx, base[1] + dy, base[2] + dz) >> vshift);
  RexSample r;
  rex_reconstruct(dp.rp, dp.rf, win, t, r);
  return lut_classify(dp.lp, dp.lf, r);
}

// COLOSSUS x U at the ports, perspective, U point lights and depth cue: every output's colour
// equals the golden's stage 8 for the same point, one sample per clock, U*kColossusLatency late.
void colossus_against_golden(int U, bool perspective) {
  const Volume vol = make_marschner_lobb(24);
  RenderParams p = scene(GradientMode::kCentral4, 8);
  p.view.perspective = perspective;
  const Light all[4] = {Light{{-1, -1, -2}, 0.8}, Light{{1, -0.5, -1}, 0.6}, Light{{0.3, 1, -2}, 0.5},
                        Light{{0, 0, 0.4}, 0.3}};
  p.lights.assign(all, all + U);
  p.depth_cue = 0.8;
  bench::vogue::VogueOptions o;
  o.colossus_units = U;
  const VogueParams vp = o.unit_params(vol, p);
  const bench::vogue::VogueSetup setup = bench::vogue::make_vogue_setup(vol, p);
  const tlmc::vogue::UnitDatapath dp = tlmc::vogue::unit_datapath(vp, setup.frame);
  ASSERT_EQ(dp.cps.size(), size_t(U));
  // The golden: first-opaque, every entry opaque, one-sample rays at random points.
  const FrameSetup fs(vol, p);
  FixedFrame ff(vol, p, fs);
  ff.projection = Projection::kFirstOpaque;
  std::fill(ff.opaque.begin(), ff.opaque.end(), uint8_t(1));
  const int F = vp.widths.pos_frac_bits;
  std::mt19937_64 rng(11);
  const int N = 300;
  std::vector<ShadedSample> in;
  std::vector<FixedPixel> want;
  for (int i = 0; i < N; ++i) {
    FixedRay r;
    r.count = 1;
    for (int a = 0; a < 3; ++a) r.p0[a] = int64_t(rng() % (uint64_t(vol.dims[size_t(a)] - 1) << F));
    r.cue0 = int64_t(rng() % (uint64_t(1) << 24));
    RenderStats st;
    want.push_back(fixed_datapath_ray(ff, vol, r, st));
    in.push_back(lut_output(vol, vp, dp, r.p0, r.cue0, i, i, 0, true));
  }
  std::vector<std::unique_ptr<COLOSSUS>> cs;
  std::vector<std::unique_ptr<sc_signal<bool>>> v;
  std::vector<std::unique_ptr<sc_signal<ShadedSample>>> d;
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst");
  for (int u = 0; u <= U; ++u) {
    v.push_back(std::make_unique<sc_signal<bool>>(("v" + std::to_string(u)).c_str()));
    d.push_back(std::make_unique<sc_signal<ShadedSample>>(("d" + std::to_string(u)).c_str()));
  }
  for (int u = 0; u < U; ++u) {
    cs.push_back(std::make_unique<COLOSSUS>(("colossus" + std::to_string(u)).c_str(), dp.cps[size_t(u)]));
    COLOSSUS& c = *cs.back();
    c.configure(dp.cf);
    c.clk(clk), c.rst(rst), c.in_valid(*v[size_t(u)]), c.in(*d[size_t(u)]);
    c.out_valid(*v[size_t(u) + 1]), c.out(*d[size_t(u) + 1]);
  }
  std::vector<ShadedSample> got;
  std::vector<uint64_t> sent_at, got_at;
  uint64_t cyc = 0;
  size_t next = 0;
  Clocked drv("drv", [&] {
    ++cyc;
    if (v[size_t(U)]->read()) got.push_back(d[size_t(U)]->read()), got_at.push_back(cyc);
    bool valid = false;
    if (next < in.size()) d[0]->write(in[next++]), valid = true, sent_at.push_back(cyc);
    v[0]->write(valid);
    if (got.size() == in.size()) sc_stop();
  });
  drv.clk(clk);
  sc_start(sc_time(10.0 * (N + 100), SC_NS));
  ASSERT_EQ(got.size(), in.size());
  int lit = 0;
  for (int i = 0; i < N; ++i) {
    const ShadedSample& s = got[size_t(i)];
    ASSERT_EQ(s.r.tag.ray, i);
    for (int q = 0; q < 3; ++q) ASSERT_EQ(s.c[q], want[size_t(i)].rgba[q]) << "sample " << i << " channel " << q;
    lit += s.diff != 0;
    // Written by the driver at edge e, taken by unit 0 at e+1, kColossusLatency per unit, seen
    // by the driver one edge after the last unit wrote it.
    EXPECT_EQ(got_at[size_t(i)] - sent_at[size_t(i)], uint64_t(U * kColossusLatency + 1));
  }
  EXPECT_GT(lit, N / 4) << "the lights reached most samples";
  for (const auto& c : cs) EXPECT_EQ(c->stats().samples, uint64_t(N));
}

// COMET at its ports on whole rays (their samples from the model's REX, LUT and COLOSSUS cores),
// back to back, one sample per clock: every pixel written equals the golden's pixel, rays that
// stop early are reported on term_valid and their samples still arriving are discarded.
void comet_against_golden(Projection proj, bool expect_stops) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast, 12);
  p.projection = proj;
  p.opaque_threshold = 0.2;
  p.ert_threshold = 0.6;
  p.tf.opacity = PiecewiseLinear({{0, 0}, {0.3, 0.6}, {1, 1}}, "opacity");
  bench::vogue::VogueOptions o;
  const VogueParams vp = o.unit_params(vol, p);
  const bench::vogue::VogueSetup setup = bench::vogue::make_vogue_setup(vol, p);
  const tlmc::vogue::UnitDatapath dp = tlmc::vogue::unit_datapath(vp, setup.frame);
  const std::vector<int64_t> golden = bench::vogue::golden_pixels(vol, p);
  std::vector<ShadedSample> in;
  for (size_t r = 0; r < setup.rays.size(); ++r) {
    const RayEntry& ray = setup.rays[r];
    int64_t P[3] = {ray.p0[0], ray.p0[1], ray.p0[2]}, cue = ray.cue0;
    for (int k = 0; k < ray.count; ++k) {
      ShadedSample s = lut_output(vol, vp, dp, P, cue, int32_t(r), ray.pixel, k, k == ray.count - 1);
      for (const auto& cp : dp.cps) colossus_shade(cp, dp.cf, s);
      in.push_back(s);
      for (int a = 0; a < 3; ++a) P[a] += ray.dp[size_t(a)];
      cue += ray.dcue;
    }
  }
  CometParams cp;
  cp.accum_bits = vp.widths.accum_bits, cp.alpha_bits = vp.widths.alpha_bits;
  COMET comet("comet", cp);
  comet.configure(dp.mf);
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), iv("iv"), pv("pv"), tv("tv");
  sc_signal<ShadedSample> sin("sin");
  sc_signal<PixelWrite> px("px");
  sc_signal<int> tray("tray");
  sc_signal<uint64_t> retired("retired");
  comet.clk(clk), comet.rst(rst), comet.in_valid(iv), comet.in(sin), comet.px_valid(pv), comet.px(px);
  comet.term_valid(tv), comet.term_ray(tray), comet.retired(retired);
  std::vector<PixelWrite> pixels;
  std::vector<int> stopped;
  size_t next = 0;
  Clocked drv("drv", [&] {
    if (pv.read()) pixels.push_back(px.read());
    if (tv.read()) stopped.push_back(tray.read());
    bool valid = false;
    if (next < in.size()) sin.write(in[next++]), valid = true;
    iv.write(valid);
    if (next == in.size() && retired.read() == in.size() && !pv.read()) sc_stop();
  });
  drv.clk(clk);
  sc_start(sc_time(10.0 * double(in.size() + 100), SC_NS));
  ASSERT_EQ(retired.read(), uint64_t(in.size()));
  ASSERT_EQ(pixels.size(), setup.rays.size()) << "one pixel per ray";
  for (size_t r = 0; r < pixels.size(); ++r) {
    ASSERT_EQ(pixels[r].pixel, setup.rays[r].pixel);
    for (int q = 0; q < 4; ++q)
      ASSERT_EQ(int64_t(pixels[r].rgba[q]), golden[size_t(pixels[r].pixel) * 4 + size_t(q)])
          << "ray " << r << " channel " << q;
  }
  const CometStats& st = comet.stats();
  EXPECT_EQ(st.pixels, uint64_t(setup.rays.size()));
  // A ray that stops at its last sample is not reported (there is nothing behind it to drop).
  EXPECT_LE(stopped.size(), size_t(st.early_terminated + st.opaque_stops));
  for (size_t i = 1; i < stopped.size(); ++i) EXPECT_LT(stopped[i - 1], stopped[i]) << "one report per ray, in order";
  if (expect_stops) {
    EXPECT_GT(stopped.size(), 0u);
    EXPECT_GT(st.discarded, 0u) << "samples behind a stop (nothing upstream dropped them here)";
  } else {
    EXPECT_EQ(stopped.size(), 0u);
    EXPECT_EQ(st.discarded, 0u);
  }
}

}  // namespace

TEST_F(VogueShading, OneColossusOrthographicIsTheGoldenStage8) { colossus_against_golden(1, false); }
TEST_F(VogueShading, FourCascadedColossusPerspectiveAreTheGoldenStage8) { colossus_against_golden(4, true); }
TEST_F(VogueShading, CometCompositeWithEarlyTerminationIsTheGoldenStage9) {
  comet_against_golden(Projection::kComposite, true);
}
TEST_F(VogueShading, CometMipIsTheGoldenStage9) { comet_against_golden(Projection::kMip, false); }
TEST_F(VogueShading, CometWeightedSumIsTheGoldenStage9) { comet_against_golden(Projection::kWeightedSum, false); }
TEST_F(VogueShading, CometFirstOpaqueIsTheGoldenStage9) { comet_against_golden(Projection::kFirstOpaque, true); }
TEST_F(VogueShading, CometLastOpaqueIsTheGoldenStage9) { comet_against_golden(Projection::kLastOpaque, false); }
