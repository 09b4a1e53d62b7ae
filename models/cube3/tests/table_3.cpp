// The paper's Table 3 from the simulated cycles of the loosely-timed Cube-3 model (each row
// within 10 percent), and why the bus width must grow with n. One elaboration per TEST.
#include <gtest/gtest.h>

#include "models/cube3/testbench/bench.h"
#include "models/cube3/tests/scenes.h"
#include "reference/generators.h"

using namespace vrw;
using namespace vrw::bench::cube3;

TEST(Cube3Tlm, Table3FromSimulatedCycles) {
  const auto rows = run_table3(paper_table3(), view(30, 20));
  for (const auto& r : rows) {
    EXPECT_EQ(r.bus_width, r.n / 16);
    EXPECT_EQ(r.stats.beams, uint64_t(r.n) * r.n) << "every beam of the frame was simulated";
    EXPECT_LT(std::fabs(r.error()), 0.10) << r.bus_mhz << " MHz " << r.n << "^3: simulated " << r.stats.frame_rate_hz
                                          << " Hz, paper " << r.paper_hz << " Hz";
  }
  std::printf("%s", format_table3(rows).c_str());
}

TEST(Cube3Tlm, Table3NeedsABusWidthThatGrowsWithN) {
  // One fixed width for every row cannot give both 8 MHz 128^3 and 33 MHz 256^3 at 30 Hz.
  const auto rows = run_table3(paper_table3(), view(30, 20), 16);
  int within = 0;
  for (const auto& r : rows) within += std::fabs(r.error()) < 0.10;
  EXPECT_LT(within, 4);
  EXPECT_GT(rows[0].stats.frame_rate_hz, 50.0);  // 16 voxels/cycle at 8 MHz: 128^3 at ~61 Hz
}
