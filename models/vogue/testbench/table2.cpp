#include "models/vogue/testbench/table2.h"

#include <cmath>
#include <cstdio>

#include "reference/error.h"
#include "testbench/common/child_process.h"

namespace vrw::bench::vogue {

std::vector<Table2Row> paper_table2() {
  std::vector<Table2Row> t(3);
  t[0].units = 1, t[0].n = 256, t[0].paper_hz[0] = 2.5, t[0].paper_hz[1] = 0.6, t[0].paper_hz[2] = 0.3;
  t[1].units = 8, t[1].n = 256, t[1].paper_hz[0] = 20, t[1].paper_hz[1] = 4, t[1].paper_hz[2] = 2;
  t[2].units = 64, t[2].n = 512, t[2].paper_hz[0] = 20, t[2].paper_hz[1] = 4, t[2].paper_hz[2] = 2;
  return t;
}

RenderParams table2_params(int n, GradientMode mode) {
  RenderParams p;
  p.view.azimuth = 0, p.view.elevation = 0;
  p.view.width = p.view.height = n;
  // Orthographic: the image spans D/zoom, D the volume's diagonal ((n-1)*sqrt(3)); a pixel per voxel.
  p.view.zoom = double(n - 1) * std::sqrt(3.0) / double(n);
  p.step = 1.0;
  p.gradient = mode;
  p.bit_accurate = true;
  p.threads = 1;
  return p;
}

namespace {
const GradientMode kModes[3] = {GradientMode::kFast, GradientMode::kCentral4, GradientMode::kStencil7};

nlohmann::json simulate(int n, GradientMode mode, double clock_mhz) {
  const nlohmann::json j = run_in_child("vogue Table 2", [&] {
    Volume vol;
    vol.dims = {n, n, n};
    vol.data.assign(vol.voxel_count(), 0);  // empty: no early termination, the time is the geometry's
    vol.name = "empty";
    VogueOptions o;
    o.clock_mhz = clock_mhz;
    const VogueTlmResult r = run_vogue_tlm(vol, table2_params(n, mode), o);
    return nlohmann::json{{"cycles", r.stats.frame_cycles}, {"points", r.stats.points}, {"rays", r.stats.rays}};
  });
  return j;
}
}  // namespace

std::vector<Table2Row> run_table2(std::vector<Table2Row> rows, double& clock_mhz) {
  for (auto& row : rows) {
    if (row.units != 1) continue;  // several units: not modelled yet
    for (int m = 0; m < 3; ++m) {
      const nlohmann::json j = simulate(row.n, kModes[m], clock_mhz > 0 ? clock_mhz : 1);
      row.frame_cycles[m] = j["cycles"].get<uint64_t>();
      row.points = j["points"].get<uint64_t>();
      row.rays = j["rays"].get<uint64_t>();
    }
    row.simulated = true;
  }
  if (clock_mhz <= 0) {
    if (rows.empty() || !rows[0].simulated) throw param_error("vogue Table 2: the clock comes from the 1-unit row");
    clock_mhz = std::round(rows[0].paper_hz[0] * double(rows[0].frame_cycles[0]) / 1e6);
  }
  for (auto& row : rows)
    if (row.simulated)
      for (int m = 0; m < 3; ++m) row.simulated_hz[m] = clock_mhz * 1e6 / double(row.frame_cycles[m]);
  return rows;
}

std::string format_table2(const std::vector<Table2Row>& rows, double clock_mhz) {
  char line[256];
  std::snprintf(line, sizeof line,
                "VOGUE Table 2 from simulated time (TLM unit model = pin-level cycles), unit clock %.0f MHz\n", clock_mhz);
  std::string s = line;
  if (!rows.empty() && rows[0].simulated)
    s += "frame: " + std::to_string(rows[0].rays) + " rays, " + std::to_string(rows[0].points) + " points\n";
  s += "units  size   mode      frame cycles   simulated Hz  paper Hz  error\n";
  const char* names[3] = {"fast", "4-access", "7-access"};
  for (const auto& r : rows)
    for (int m = 0; m < 3; ++m) {
      if (r.simulated)
        std::snprintf(line, sizeof line, "%5d  %3d^3  %-8s  %12llu  %13.3f  %8.1f  %+5.1f%%\n", r.units, r.n, names[m],
                      (unsigned long long)r.frame_cycles[m], r.simulated_hz[m], r.paper_hz[m], 100 * r.error(m));
      else
        std::snprintf(line, sizeof line, "%5d  %3d^3  %-8s  %12s  %13s  %8.1f  (several units: not modelled yet)\n",
                      r.units, r.n, names[m], "-", "-", r.paper_hz[m]);
      s += line;
    }
  return s;
}

}  // namespace vrw::bench::vogue
