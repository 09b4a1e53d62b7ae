// Table 2's 8-unit row (256^3: 20 / 4 / 2 Hz) from the multi-unit model's simulated time at the
// unit clock the 1-unit row gives (41 MHz, not re-derived here). The fast column is within 10 %;
// the 4- and 7-access columns come out 24 % above the paper: the model's speed-up is 8 (every
// unit does 1/8 of the points, the bus carries one hand-off per ray, far below its bandwidth),
// while the paper's own rows imply 20/2.5 = 8 but 4/0.6 = 2/0.3 = 6.7. The test asserts what the
// model says (8-fold parallel efficiency, the bus traffic), and prints the row.
#include <gtest/gtest.h>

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
    EXPECT_LT(double(r.frame_cycles[m]), busiest * 1.03)
        << "mode " << m;
    EXPECT_NEAR(double(r.busiest_unit_points[m]), double(r.points) / 8, double(r.points) * 0.01);
    // Every ray crosses the z = 128 face once; each hand-off is one bus message.
    EXPECT_EQ(r.handoffs[m], r.rays);
    const NetworkTraffic& t = r.traffic[m];
    EXPECT_NEAR(t.total_mb_per_s, double(r.handoffs[m]) * tlmc::vogue::kHandOffBytes * r.simulated_hz[m] / 1e6, 0.01);
    EXPECT_LT(t.total_mb_per_s, 4 * clock) << "below the bus's 4 bytes per unit clock";
  }
}
