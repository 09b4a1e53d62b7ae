// The loosely-timed VOGUE unit model against the pin-level unit on the frames both run (the
// same cycle count and the same frame buffer), and the paper's Table 2 (1-unit row) from
// simulated time, each column within 10 percent. One elaboration per TEST.
#include <gtest/gtest.h>

#include <cmath>

#include "models/vogue/testbench/bench.h"
#include "models/vogue/testbench/table2.h"
#include "reference/generators.h"

using namespace vrw;
using namespace vrw::bench::vogue;

namespace {

RenderParams scene(GradientMode mode, double az, double el) {
  RenderParams p;
  p.view.azimuth = az, p.view.elevation = el;
  p.view.width = p.view.height = 20;
  p.tf = TransferFunction::preset("ml");
  p.gradient = mode;
  p.bit_accurate = true;
  p.threads = 1;
  return p;
}

void rtl_vs_tlm(const Volume& vol, const RenderParams& p, VogueOptions o = {}) {
  o.with_timing_model = true;
  const VogueRtlResult r = run_vogue_rtl(vol, p, o);
  ASSERT_TRUE(r.have_timing);
  const double rel = double(r.timing.frame_cycles) / double(r.stats.frame_cycles) - 1.0;
  testing::Test::RecordProperty("rtl_cycles", std::to_string(r.stats.frame_cycles));
  testing::Test::RecordProperty("tlm_cycles", std::to_string(r.timing.frame_cycles));
  EXPECT_LT(std::fabs(rel), 0.01) << "RTL " << r.stats.frame_cycles << " cycles, TLM " << r.timing.frame_cycles;
  EXPECT_TRUE(r.timing_pixels == r.pixels) << "the TLM unit model's frame buffer differs from the RTL's";
  EXPECT_EQ(r.timing.points, r.stats.asq.points);
  EXPECT_EQ(r.timing.terminated_rays, r.stats.asq.terminated_rays);
}

}  // namespace

TEST(VogueTlm, FastOrthographicMatchesRtl) { rtl_vs_tlm(make_marschner_lobb(16), scene(GradientMode::kFast, 30, 20)); }

TEST(VogueTlm, Central4PerspectiveWithEarlyTerminationMatchesRtl) {
  RenderParams p = scene(GradientMode::kCentral4, 50, -30);
  p.view.perspective = true;
  p.tf.opacity = PiecewiseLinear({{0, 0}, {0.3, 0.9}, {1, 1}}, "opacity");
  p.ert_threshold = 0.9;
  rtl_vs_tlm(make_marschner_lobb(24), p);
}

TEST(VogueTlm, Stencil7NaiveMappingMatchesRtl) {
  VogueOptions o;
  o.mapping = rtl::vogue::BankMapping::kNaive;
  o.bank_cycle = 2;
  rtl_vs_tlm(make_marschner_lobb(16), scene(GradientMode::kStencil7, 120, 40), o);
}

TEST(VogueTable2, OneUnitRowFromSimulatedTimeWithinTenPercent) {
  double clock = 0;  // derived from the fast column of the 1-unit row
  std::vector<Table2Row> rows = paper_table2();
  rows.resize(1);
  rows = run_table2(rows, clock);
  std::printf("%s", format_table2(rows, clock).c_str());
  EXPECT_EQ(clock, kDefaultClockMhz) << "the CLI's default clock is the one Table 2 implies";
  const auto& r = rows[0];
  for (int m = 0; m < 3; ++m)
    EXPECT_LT(std::fabs(r.error(m)), 0.10)
        << "mode " << m << ": simulated " << r.simulated_hz[m] << " Hz, paper " << r.paper_hz[m] << " Hz";
  // About 255 x 255 rays of 253 points (the global sample lattice): one point per clock plus a
  // setup clock per ray in the fast mode, and a pipeline tail.
  EXPECT_GT(r.rays, 250u * 250u);
  EXPECT_GT(r.points, r.rays * 250);
  EXPECT_GE(r.frame_cycles[0], r.points + r.rays);
  EXPECT_LT(r.frame_cycles[0], r.points + r.rays + 50);
  // Four clocks per point with four accesses; eight, not seven, in the 7-access mode (REX).
  EXPECT_GE(r.frame_cycles[1], 4 * r.points);
  EXPECT_LT(r.frame_cycles[1], 4 * r.points + r.rays + 50);
  EXPECT_GE(r.frame_cycles[2], 8 * r.points);
  EXPECT_LT(r.frame_cycles[2], 8 * r.points + r.rays + 50);
}
