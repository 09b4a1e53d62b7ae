// The loosely-timed Cube-3 model against the pin-level model's frame cycles on the sizes both
// run (within 1 percent; they are equal today). One elaboration per TEST.
#include <gtest/gtest.h>

#include "models/cube3/testbench/bench.h"
#include "models/cube3/tests/scenes.h"
#include "reference/generators.h"

using namespace vrw;
using namespace vrw::bench::cube3;

namespace {

void rtl_vs_tlm(int n, double az, double el) {
  Cube3Options o;
  o.with_timing_model = true;  // default bus: n/16 voxels per cycle
  const Cube3RtlResult r = run_cube3_rtl(make_marschner_lobb(n), view(az, el), o);
  ASSERT_TRUE(r.have_timing);
  const double rel = double(r.timing.frame_cycles) / double(r.stats.frame_cycles) - 1.0;
  testing::Test::RecordProperty("rtl_cycles", std::to_string(r.stats.frame_cycles));
  testing::Test::RecordProperty("tlm_cycles", std::to_string(r.timing.frame_cycles));
  EXPECT_LT(std::fabs(rel), 0.01) << "RTL " << r.stats.frame_cycles << " cycles, TLM " << r.timing.frame_cycles;
  // Both moved the same beams over the bus: every voxel once.
  EXPECT_EQ(r.timing.beams, uint64_t(n) * n);
  EXPECT_EQ(r.stats.beams, uint64_t(n) * n);
  EXPECT_EQ(r.timing.bus_busy_cycles, r.stats.bus_busy_cycles);
  // Bus bound at the paper's width (n/16 voxels per cycle): the bus is busy nearly all the frame.
  EXPECT_GT(r.stats.bus_utilisation, 0.85);
}

}  // namespace

TEST(Cube3Tlm, CyclesMatchRtlAt16) { rtl_vs_tlm(16, 30, 20); }
TEST(Cube3Tlm, CyclesMatchRtlAt32) { rtl_vs_tlm(32, 150, -35); }
TEST(Cube3Tlm, CyclesMatchRtlAt64) { rtl_vs_tlm(64, 62, 15); }

namespace {

// A 20^3 volume in a 32^3 CFB on a view that flips every traversal axis (the padding lies in
// front of the base plane along m and w): both fetch regions, the TLM cycles equal the RTL's.
Cube3RtlResult padded_frame(vrw::rtl::cube3::FetchRegion fetch) {
  Cube3Options o;
  o.n = 32;
  o.fetch = fetch;
  o.with_timing_model = true;
  const Cube3RtlResult r = run_cube3_rtl(make_marschner_lobb(20), view(-100, -50), o);
  EXPECT_TRUE(r.have_timing);
  EXPECT_EQ(r.timing.frame_cycles, r.stats.frame_cycles);
  EXPECT_EQ(r.timing.beams, r.stats.beams);
  EXPECT_EQ(r.timing.bus_busy_cycles, r.stats.bus_busy_cycles);
  EXPECT_EQ(r.run.options["fetch_region"], to_string(fetch));
  return r;
}

}  // namespace

TEST(Cube3Tlm, WholeCfbFetchMovesEveryBeamOfTheCfb) {
  const Cube3RtlResult r = padded_frame(vrw::rtl::cube3::FetchRegion::kCfb);
  // The paper's frame: all n^2 beams of the CFB, whatever the data's size; a 16-cycle beam each.
  EXPECT_EQ(r.stats.beams, 32u * 32u);
  EXPECT_GE(r.timing.discarded_beams, 32u * 32u - 20u * 20u);  // at least the padding rows and slices
  EXPECT_GE(r.stats.frame_cycles, 16u * 32u * 32u);
}

TEST(Cube3Tlm, DataFetchMovesOnlyTheDataBeams) {
  const Cube3RtlResult r = padded_frame(vrw::rtl::cube3::FetchRegion::kData);
  EXPECT_LE(r.stats.beams, 20u * 20u);  // at most the data's n_w x n_m beams
  EXPECT_GT(r.stats.beams, 20u * 20u * 9 / 10);
  EXPECT_EQ(r.timing.discarded_beams, 0u);
  EXPECT_LT(r.stats.frame_cycles, 16u * 32u * 32u / 2);
}

// The approximately-timed Fast Bus (tlm/fast_bus_at.h): its phases give the RTL's cycles too, on a
// bus-bound frame, a credit-bound one (a beam per cycle) and a perspective one.
namespace {
void at_vs_rtl(const Volume& vol, const vrw::HybridParams& p, Cube3Options o) {
  o.with_timing_model = true;
  o.fast_bus_at = true;
  const Cube3RtlResult r = run_cube3_rtl(vol, p, o);
  ASSERT_TRUE(r.have_timing);
  EXPECT_EQ(r.timing.frame_cycles, r.stats.frame_cycles);
  EXPECT_EQ(r.timing.bus_busy_cycles, r.stats.bus_busy_cycles);
  EXPECT_EQ(r.timing.credit_stall_cycles > 0, r.stats.bus_credit_stalls > 0);
  EXPECT_EQ(r.run.options["tlm_fast_bus"], "approximately timed");
}
}  // namespace

TEST(Cube3TlmAt, PhasesGiveTheRtlCyclesBusBound) { at_vs_rtl(make_marschner_lobb(32), view(150, -35), {}); }

TEST(Cube3TlmAt, PhasesGiveTheRtlCyclesCreditBound) {
  Cube3Options o;
  o.bus_width = 32;
  at_vs_rtl(make_marschner_lobb(32), view(40, 30), o);
}

TEST(Cube3TlmAt, PhasesGiveTheRtlCyclesInPerspective) {
  vrw::HybridParams p = view(62, 15);
  p.render.view.perspective = true;
  p.render.view.distance = 0.9;
  at_vs_rtl(make_marschner_lobb(32), p, {});
}
