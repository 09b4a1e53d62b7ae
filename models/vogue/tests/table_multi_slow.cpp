// Table 2's 8-unit row (256^3: 20 / 4 / 2 Hz) from the multi-unit model's simulated time at the
// unit clock the 1-unit row gives (41 MHz, not re-derived here). The fast column is within 10 %;
// the 4- and 7-access columns come out 24 % above the paper: the model's speed-up is 8 (every
// unit does 1/8 of the points, the bus carries one hand-off per ray, far below its bandwidth),
// while the paper's own rows imply 20/2.5 = 8 but 4/0.6 = 2/0.3 = 6.7. The test asserts what the
// model says (8-fold parallel efficiency, the bus traffic), and prints the row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "models/vogue/testbench/table2.h"

using namespace vrw;
using namespace vrw::bench::vogue;

TEST(VogueTable2, EightUnitRowFromSimulatedTime) {
  double clock = kDefaultClockMhz;  // from the 1-unit row (VogueTable2.OneUnitRow... checks it)
  std::vector<Table2Row> rows = paper_table2();
  rows = run_table2(rows, clock, {8});
  std::printf("%s", format_table2(rows, clock).c_str());
  const Table2Row& r = rows[1];
  ASSERT_EQ(r.units, 8);
  ASSERT_TRUE(r.simulated);
  EXPECT_LT(std::fabs(r.error(0)), 0.10) << "fast: " << r.simulated_hz[0] << " Hz";
  const int clocks_per_point[3] = {1, 4, 8};
  for (int m = 0; m < 3; ++m) {
    // The busiest unit sets the frame: its points at the mode's cost, plus ray setup, plus the
    // pipeline and hand-off latency of the two units along z: within 2 % (8-fold speed-up).
    const double busiest = double(r.busiest_unit_points[m]) * clocks_per_point[m];
    EXPECT_GE(double(r.frame_cycles[m]), busiest);
    EXPECT_LT(double(r.frame_cycles[m]), busiest * 1.03) << "mode " << m;
    EXPECT_NEAR(double(r.busiest_unit_points[m]), double(r.points) / 8, double(r.points) * 0.01);
    // Every ray crosses the z = 128 face once; each hand-off is one bus message.
    EXPECT_EQ(r.handoffs[m], r.rays);
    const NetworkTraffic& t = r.traffic[m];
    EXPECT_NEAR(t.total_mb_per_s, double(r.handoffs[m]) * tlmc::vogue::kHandOffBytes * r.simulated_hz[m] / 1e6, 0.01);
    EXPECT_LT(t.total_mb_per_s, 4 * clock) << "below the bus's 4 bytes per unit clock";
  }
}

// The 64-unit row's frame is 512^3 (134 M points per mode, minutes of simulation: `vrw vogue
// --table2 --table2-units 64`). Here the same machine at 256^3, fast mode, on the ring network:
// the frame time is the busiest unit's points plus its rays' setup and the fill of the four
// units along z (within 3 %), every ray is handed on at the three inner z faces, and the links
// carry exactly those messages; what makes the 512^3 row's time (the per-unit work) is the same.
TEST(VogueTable2, SixtyFourUnitsOnTheRingAt256AreBoundByTheBusiestUnit) {
  const int n = 256;
  Volume vol;
  vol.dims = {n, n, n};
  vol.data.assign(vol.voxel_count(), 0);
  vol.name = "empty";
  tlmc::vogue::MultiUnitParams mp;
  mp.units = 64;
  mp.interconnect = tlmc::vogue::Interconnect::kRing;
  mp.link_mbps = kDefaultClockMhz;  // one byte per unit clock
  const VogueMultiResult r = run_vogue_multi(vol, table2_params(n, GradientMode::kFast), VogueOptions{}, mp);
  uint64_t most = 0;
  for (uint64_t q : r.stats.unit_points) most = std::max(most, q);
  std::printf(
      "64 units 256^3 fast: %llu cycles (%.2f Hz at 41 MHz), busiest unit %llu points, %llu hand-offs, "
      "%.1f MB/s in total, %.2f MB/s mean per used link (%zu of %zu)\n",
      (unsigned long long)r.stats.frame_cycles, r.traffic.frame_hz, (unsigned long long)most,
      (unsigned long long)r.stats.handoffs, r.traffic.total_mb_per_s, r.traffic.mean_link_mb_per_s,
      r.traffic.links_used, r.traffic.links);
  EXPECT_GE(r.stats.frame_cycles, most);
  EXPECT_LT(double(r.stats.frame_cycles), double(most) * 1.03 + double(r.stats.rays) / 16 * 1.0 + 2000);
  EXPECT_NEAR(double(most), double(r.stats.points) / 64, double(r.stats.points) * 0.002);
  EXPECT_EQ(r.stats.handoffs, 3 * r.stats.rays) << "a ray along z crosses three inner faces";
  EXPECT_EQ(r.stats.hops, r.stats.handoffs) << "neighbours: one link each";
  EXPECT_EQ(r.traffic.links_used, 48u) << "16 z rings, 3 of their 4 links (the wrap link is not used)";
  EXPECT_EQ(r.traffic.bytes, r.stats.handoffs * tlmc::vogue::kHandOffBytes);
}
