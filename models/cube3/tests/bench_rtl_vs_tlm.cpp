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
