#include "models/vogue/testbench/table2.h"

#include <algorithm>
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

nlohmann::json simulate(int n, GradientMode mode, double clock_mhz, int units) {
  const nlohmann::json j = run_in_child("vogue Table 2", [&] {
    Volume vol;
    vol.dims = {n, n, n};
    vol.data.assign(vol.voxel_count(), 0);  // empty: no early termination, the time is the geometry's
    vol.name = "empty";
    VogueOptions o;
    o.clock_mhz = clock_mhz;
    if (units > 1) {
      tlmc::vogue::MultiUnitParams mp;
      mp.units = units;
      mp.interconnect = units == 64 ? tlmc::vogue::Interconnect::kRing : tlmc::vogue::Interconnect::kBus;
      mp.link_mbps = clock_mhz * (units == 64 ? 1 : 4);
      const VogueMultiResult r = run_vogue_multi(vol, table2_params(n, mode), o, mp);
      uint64_t most = 0;
      for (uint64_t q : r.stats.unit_points) most = std::max(most, q);
      return nlohmann::json{{"cycles", r.stats.frame_cycles}, {"points", r.stats.points},     {"rays", r.stats.rays},
                            {"traffic", r.traffic},           {"handoffs", r.stats.handoffs}, {"busiest", most}};
    }
    const VogueTlmResult r = run_vogue_tlm(vol, table2_params(n, mode), o);
    return nlohmann::json{{"cycles", r.stats.frame_cycles}, {"points", r.stats.points}, {"rays", r.stats.rays}};
  });
  return j;
}
}  // namespace

std::vector<Table2Row> run_table2(std::vector<Table2Row> rows, double& clock_mhz, const std::vector<int>& units) {
  auto wanted = [&](int u) { return std::find(units.begin(), units.end(), u) != units.end(); };
  auto sim_row = [&](Table2Row& row, double clock) {
    for (int m = 0; m < 3; ++m) {
      const nlohmann::json j = simulate(row.n, kModes[m], clock, row.units);
      row.frame_cycles[m] = j["cycles"].get<uint64_t>();
      row.points = j["points"].get<uint64_t>();
      row.rays = j["rays"].get<uint64_t>();
      if (row.units > 1) {
        row.traffic[m] = j["traffic"].get<NetworkTraffic>();
        row.handoffs[m] = j["handoffs"].get<uint64_t>();
        row.busiest_unit_points[m] = j["busiest"].get<uint64_t>();
      }
    }
    row.simulated = true;
  };
  // The 1-unit row first: it fixes the clock (its cycles do not depend on the clock).
  for (auto& row : rows)
    if (row.units == 1 && (wanted(1) || clock_mhz <= 0)) sim_row(row, clock_mhz > 0 ? clock_mhz : 41);
  if (clock_mhz <= 0) {
    if (rows.empty() || !rows[0].simulated) throw param_error("vogue Table 2: the clock comes from the 1-unit row");
    clock_mhz = std::round(rows[0].paper_hz[0] * double(rows[0].frame_cycles[0]) / 1e6);
  }
  for (auto& row : rows)
    if (row.units > 1 && wanted(row.units)) sim_row(row, clock_mhz);  // link bandwidth follows the clock
  for (auto& row : rows)
    if (row.simulated)
      for (int m = 0; m < 3; ++m) row.simulated_hz[m] = clock_mhz * 1e6 / double(row.frame_cycles[m]);
  return rows;
}

std::string format_table2(const std::vector<Table2Row>& rows, double clock_mhz) {
  char line[256];
  std::snprintf(line, sizeof line,
                "VOGUE Table 2 from simulated time (TLM unit model = pin-level cycles), unit clock %.0f MHz\n",
                clock_mhz);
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
        std::snprintf(line, sizeof line, "%5d  %3d^3  %-8s  %12s  %13s  %8.1f  (not simulated: --table2-units)\n",
                      r.units, r.n, names[m], "-", "-", r.paper_hz[m]);
      s += line;
    }
  // Network traffic at the simulated frame rate (paper: bus 640 MB/s for 8 units; ring about
  // 27 MB/s per link, about 5.2 GB/s in total).
  for (const auto& r : rows)
    if (r.simulated && r.units > 1)
      for (int m = 0; m < 3; ++m) {
        const NetworkTraffic& t = r.traffic[m];
        std::snprintf(
            line, sizeof line,
            "%5d units %-8s %s: %llu hand-offs, %.1f MB/s in total (paper: %s), per link: mean %.1f MB/s over "
            "%zu used of %zu links, max %.1f, mean over all links %.1f (paper: about 27)\n",
            r.units, names[m], r.units == 64 ? "ring" : "bus", (unsigned long long)r.handoffs[m], t.total_mb_per_s,
            r.units == 64 ? "about 5200" : "640", t.mean_link_mb_per_s, t.links_used, t.links, t.max_link_mb_per_s,
            t.mean_all_links_mb_per_s);
        s += line;
      }
  return s;
}

}  // namespace vrw::bench::vogue
