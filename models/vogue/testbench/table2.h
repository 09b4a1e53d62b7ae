// Table 2 of the paper (VOGUE performance estimation) from simulated time: the loosely-timed
// unit model (tlm/unit_model.h, cycle-equal to the pin-level unit) renders the row's frame in
// each gradient mode, and the frame rate is the simulated cycles at the unit clock.
//
// The paper gives neither the clock nor the image size. Both come from the 1-unit row only:
//  - Image: one ray per voxel column, 256 x 256 for 256^3, looking along an axis with the
//    volume filling the image (orthographic, zoom = D/n, pixel = voxel), one sample per voxel
//    along the ray (step 1): n^2 rays of n points, the "evenly spaced resample locations" at
//    the data's own resolution. The view is along z; the time does not depend on the data
//    (no ray terminates early: the volume is empty, so every point is composited).
//  - Clock: the fast mode takes one point per clock plus one clock of ray setup per ray, so
//    2.5 Hz needs 2.5 x (simulated fast-mode frame cycles) per second. The frame has 64,516
//    rays (254 x 254: the pixel centres on the volume's faces miss it) of 255 points on the
//    global sample lattice (16,451,580 points), 16,516,114 cycles: 41.3 MHz, taken as 41 MHz
//    (kDefaultClockMhz; the test checks the derivation).
// With that clock the 4- and 7-access columns are predictions, not fits: 4 accesses per point
// at one access per clock give about 1/4 of the rate (0.62 Hz); the 7-access mode is bound by
// REX's stencil unit, which evaluates Eq. 2 for one cell corner per clock, 8 clocks per point,
// not by VoluMem's 7 accesses (0.31 Hz): the paper's 2.5 : 0.6 : 0.3 is close to 1 : 4 : 8,
// not 1 : 4 : 7 (a memory-bound 7-access mode, --stencil-corners 2, gives 0.36 Hz, 19 % above).
#pragma once
#include <string>
#include <vector>

#include "models/vogue/testbench/bench.h"
#include "models/vogue/testbench/multi_bench.h"

namespace vrw::bench::vogue {

struct Table2Row {
  int units = 1, n = 256;
  double paper_hz[3] = {0, 0, 0};  // fast, 4-access, 7-access
  uint64_t frame_cycles[3] = {0, 0, 0};
  uint64_t points = 0, rays = 0;  // of the simulated frame (the same in every mode)
  double simulated_hz[3] = {0, 0, 0};
  bool simulated = false;
  // Several units (tlm/multi_unit.h, default links: bus 4 bytes, ring link 1 byte per unit clock,
  // 50 ns): the units' split and network traffic per mode.
  NetworkTraffic traffic[3];
  uint64_t handoffs[3] = {0, 0, 0}, busiest_unit_points[3] = {0, 0, 0};
  double error(int mode) const { return simulated_hz[mode] / paper_hz[mode] - 1.0; }
};

std::vector<Table2Row> paper_table2();
// The Table 2 scene for an n^3 volume: image n x n along z, pixel = voxel, step 1.
RenderParams table2_params(int n, GradientMode mode);
// Simulates the rows whose unit count is in `units` (each mode in a child process: one
// elaboration per process); the others stay unsimulated. clock_mhz <= 0: derive it from the
// fast-mode cycles of the 1-unit row (2.5 Hz), rounded to 1 MHz (the 1-unit row must then be
// simulated); the several-unit rows use that clock, they do not re-derive it.
std::vector<Table2Row> run_table2(std::vector<Table2Row> rows, double& clock_mhz,
                                  const std::vector<int>& units = {1, 8, 64});
std::string format_table2(const std::vector<Table2Row>& rows, double clock_mhz);

}  // namespace vrw::bench::vogue
