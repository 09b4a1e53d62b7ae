// Table 1 row check shared by table_table1.cpp (rows 1 and 2) and table_table1_slow.cpp
// (row 3, 8 modules of 256^3: the longest): the frame rate within 10 % of the paper's, and the
// pieces of the explanation in the stats. One rule for all rows (bench.h: table1_params,
// table1_options: the TLM model, per-ray entry and exit, the default hardware).
#pragma once
#include <gtest/gtest.h>

#include <cmath>

#include "models/virim/testbench/bench.h"

namespace vrw::bench::virim {
inline void check_table1_row(int i) {
  const Table1Row& row = kTable1[i];
  const auto r = run_table1_row(row, VRW_DATA_DIR, table1_options());
  const double hz = r.frame.frame_rate_hz;
  EXPECT_NEAR(hz, row.paper_hz, 0.10 * row.paper_hz)
      << row.modules << " modules, " << row.dataset << ": " << r.bottleneck;
  // The explanation's pieces are in the stats: about one resampled location per voxel (per-ray
  // entry and exit), a geometry unit inside the paper's 26-36 M locations/s and about 12x one
  // DSP, and a frame below the DSPs' peak.
  const auto& e = r.details["explain"];
  EXPECT_GT(e["resampled_per_voxel"].get<double>(), 1.0);
  EXPECT_LT(e["resampled_per_voxel"].get<double>(), 1.3);
  EXPECT_GT(e["geometry_unit_locations_per_second"].get<double>(), 26e6);
  EXPECT_LT(e["geometry_unit_locations_per_second"].get<double>(), 36e6);
  EXPECT_GT(e["geometry_unit_vs_one_dsp"].get<double>(), 8.0);
  EXPECT_LT(e["voxels_per_second"].get<double>(), e["dsp_peak_elements_per_second"].get<double>() * row.modules);
}
}  // namespace vrw::bench::virim
