// The paper's Tables II and III from simulated time, at small images so the test takes
// seconds (the full tables: vrw cell --table2 / --table3). Each point is one elaboration in a
// child process.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/cell/testbench/bench.h"

using namespace vrw;
using namespace vrw::bench::cell;

namespace {
const std::string kBluntFin = std::string(VRW_DATA_DIR) + "/tetra/bluntfin_q0density.off";
}

TEST(CellTable, Table2SpeedupsFromSimulatedTime) {
  const vfray::TetMesh m = load_mesh(kBluntFin);
  const RenderParams p = table_params(m, 64);
  CellOptions o;
  const auto rows = run_table2({kBluntFin}, p, o, 6);
  ASSERT_EQ(rows.size(), 1u);
  const Table2Row& r = rows[0];
  std::printf("%s", format_table2(rows).c_str());
  // The calibrated point (Blunt Fin, 1 SPE) within 15 %.
  EXPECT_NEAR(r.speedup[0], 1.56, 1.56 * 0.15);
  // More SPEs are faster, and less than linearly so (the PPE's dispatch and the frame's
  // serial phases bound the scaling).
  for (size_t i = 1; i < r.speedup.size(); ++i) EXPECT_GT(r.speedup[i], r.speedup[i - 1]);
  EXPECT_LT(r.speedup[5], 6 * r.speedup[0]);
}

TEST(CellTable, Table3TimeIsLinearInPixels) {
  const vfray::TetMesh m = load_mesh(kBluntFin);
  CellOptions o;
  o.machine.spes = 6;
  const Table3Row r = run_table3(kBluntFin, table_params(m, 32), o, {32, 48, 64, 96});
  std::printf("%s", format_table3({r}).c_str());
  EXPECT_GE(r.r2, 0.99);
  EXPECT_GT(r.slope, 0);
}
