#include "models/cell/testbench/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "reference/error.h"
#include "reference/vfray/mesh_io.h"
#include "reference/vfray/vfray.h"
#include "testbench/common/child_process.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::cell {

using namespace vrw::cellbe;
using nlohmann::json;

CellResult run_cell(const vfray::TetMesh& mesh, const RenderParams& p, const CellOptions& o) {
  o.validate();
  p.validate();
  sc::SimulationOptions so;
  so.vcd = o.vcd;
  sc::Simulation sim("Cell BE VF-Ray bench", so);
  CellParams mp = o.machine;
  CellMachine m("cell", mp);
  const Layout L = load_frame(m, mesh, p);
  FrameCounters fc;
  if (o.ppe_only) {
    m.ppe().set_program([&](Ppe& ppe) { ppe_only_program(ppe, L, &fc); });
  } else {
    m.ppe().set_program([&](Ppe& ppe) { ppe_cell_program(ppe, L, m.spes(), &fc); });
    for (int i = 0; i < m.spes(); ++i) {
      m.spe(i).set_hazards_fatal(o.hazards_fatal);
      m.spe(i).set_program([&L, &o](Spe& s) { spe_program(s, L, o.faults); });
    }
  }
  m.trace(sim.vcd());
  sim.run();
  CellResult r;
  r.wall_seconds = sim.wall_seconds();
  r.vcd = sim.vcd_path();
  r.frame_cycles = m.ppe().done_cycle();
  r.frame_seconds = double(r.frame_cycles) / (mp.core_mhz * 1e6);
  r.counters = fc;
  r.ppe = m.ppe().stats();
  if (!o.ppe_only)
    for (int i = 0; i < m.spes(); ++i) {
      SpeStats s = m.spe(i).stats();
      // After its last ray an SPE is idle until the frame ends.
      if (r.frame_cycles > s.total_cycles)
        s.idle_cycles += r.frame_cycles - s.total_cycles, s.total_cycles = r.frame_cycles;
      r.counters.cells += s.cells;
      r.spes.push_back(s);
      for (const auto& h : m.spe(i).hazards()) r.hazards.push_back(h);
      if (i == 0) r.ls_allocations = m.spe(i).ls().allocations();
    }
  r.eib = m.bus().eib().stats();
  r.mic = m.bus().mic_stats(r.frame_cycles);
  r.image = Image(L.width, L.height);
  std::memcpy(r.image.rgba.data(), m.bus().memory() + L.image, r.image.rgba.size() * sizeof(float));
  // What bounds the frame, from the stats.
  if (o.ppe_only) {
    r.bottleneck = "PPE (the baseline runs everything on the PPE)";
  } else {
    double busy = 0, dma = 0, idle = 0, tot = 0;
    for (const auto& s : r.spes)
      busy += double(s.busy_cycles), dma += double(s.dma_wait_cycles), idle += double(s.idle_cycles),
          tot += double(s.total_cycles);
    char b[512];
    const double serial =
        double(r.ppe.phase_rotate + r.ppe.phase_visible + r.ppe.phase_composite) / double(r.frame_cycles);
    std::snprintf(b, sizeof b,
                  "SPEs %.0f%% computing, %.0f%% waiting on DMA, %.0f%% idle (waiting for a ray from the PPE or for "
                  "the frame to end); PPE serial phases (rotate, visible faces, composite) %.1f%% of the frame, "
                  "PPE mailbox system calls %.1f%%; MIC %.1f%% busy; EIB %.2f GB/s",
                  100 * busy / tot, 100 * dma / tot, 100 * idle / tot, 100 * serial,
                  100 * double(r.ppe.syscall_cycles) / double(r.frame_cycles), 100 * r.mic.utilisation,
                  r.eib.gbytes_per_s);
    r.bottleneck = b;
  }
  return r;
}

json CellResult::stats_json() const {
  json j;
  j["frame_cycles"] = frame_cycles;
  j["frame_seconds"] = frame_seconds;
  j["rays"] = counters.rays;
  j["cells"] = counters.cells;
  j["visible_faces"] = counters.visible_faces;
  j["multi_segment_pixels"] = counters.multi_segment_pixels;
  j["spes"] = spes;
  j["ppe"] = ppe;
  j["eib"] = eib;
  j["mic"] = mic;
  json ls = json::array();
  for (const auto& a : ls_allocations) ls.push_back({{"name", a.name}, {"base", a.base}, {"bytes", a.size}});
  j["spe_local_store"] = ls;
  j["hazards"] = hazards.size();
  if (!hazards.empty()) j["first_hazard"] = hazards.front().what;
  j["bottleneck"] = bottleneck;
  return j;
}

vfray::FloatMode golden_float_mode(const CellOptions& o) {
  return !o.ppe_only && o.machine.spu.float_mode == FloatMode::kSpe ? vfray::FloatMode::kSpe : vfray::FloatMode::kIeee;
}

GoldenCheck check_against_golden(const vfray::TetMesh& mesh, const RenderParams& p, const Image& img,
                                 vfray::FloatMode mode) {
  vfray::VfrayParams vp;
  vp.precision = vfray::Precision::kFloat;
  vp.float_mode = mode;
  RenderParams gp = p;
  const Image g = vfray::render_vfray(mesh, gp, vp);
  GoldenCheck c;
  c.golden = std::string("vfray float (") + vfray::to_string(mode) + ")";
  std::vector<int64_t> mb, gb, mq, gq;
  const size_t n = std::min(img.rgba.size(), g.rgba.size());
  for (size_t i = 0; i < n; ++i) {
    uint32_t a, b;
    std::memcpy(&a, &img.rgba[i], 4);
    std::memcpy(&b, &g.rgba[i], 4);
    mb.push_back(int64_t(a));
    gb.push_back(int64_t(b));
    auto q = [](float x) { return int64_t(std::lround(std::clamp(double(x), 0.0, 1.0) * 65535.0)); };
    mq.push_back(q(img.rgba[i]));
    gq.push_back(q(g.rgba[i]));
  }
  if (img.width != g.width || img.height != g.height) mb.push_back(0);  // a size mismatch is a mismatch
  c.images.push_back(compare_integer_images("image float bits", mb, gb, img.width, img.height, 4, 4294967295.0));
  c.images.push_back(compare_integer_images("image 16-bit", mq, gq, img.width, img.height, 4, 65535.0));
  return c;
}

ModelRun to_model_run(const CellResult& r, const CellOptions& o, const vfray::TetMesh& mesh, const RenderParams& p) {
  ModelRun run;
  run.model = o.ppe_only ? "cell-ppe-only" : "cell";
  run.options = {{"spes", o.machine.spes},
                 {"core_mhz", o.machine.core_mhz},
                 {"ppe_only", o.ppe_only},
                 {"spu_float_mode", to_string(o.machine.spu.float_mode)},
                 {"dma_lists", o.machine.sw.dma_lists}};
  run.volume = {{"mesh", mesh.name}, {"cells", mesh.lc.size()}, {"vertices", mesh.lv.size()}};
  run.params = p.to_json();
  run.frame.set(r.frame_cycles, o.machine.core_mhz);
  for (size_t i = 0; i < r.spes.size(); ++i) run.add_block("spe" + std::to_string(i), r.spes[i]);
  run.add_block("ppe", r.ppe);
  run.add_block("eib", r.eib);
  run.add_block("mic", r.mic);
  run.details = r.stats_json();
  run.bottleneck = r.bottleneck;
  run.simulation.wall_seconds = r.wall_seconds;
  run.simulation.simulated_cycles = r.frame_cycles;
  run.simulation.cycles_per_wall_second = r.wall_seconds > 0 ? double(r.frame_cycles) / r.wall_seconds : 0;
  run.images.push_back({"image", r.image});
  run.vcd = r.vcd;
  return run;
}

// ---- paper tables ----------------------------------------------------------------------

const std::vector<double>& paper_table2(const std::string& d) {
  static const std::vector<double> bf = {1.56, 2.99, 4.21, 5.37, 6.47, 7.36},
                                   post = {1.85, 3.54, 5.14, 6.70, 7.96, 9.07}, none;
  return d == "bluntfin" ? bf : d == "post" ? post : none;
}
const std::vector<double>& paper_table3(const std::string& d) {
  static const std::vector<double> bf = {0.4, 1.8, 7.2, 28.8, 116.6}, post = {0.7, 3.0, 12.1, 48.4, 195.0}, none;
  return d == "bluntfin" ? bf : d == "post" ? post : none;
}

std::string dataset_key(const std::string& path) {
  if (path.find("bluntfin") != std::string::npos) return "bluntfin";
  if (path.find("post") != std::string::npos) return "post";
  return path;
}

vfray::TetMesh load_mesh(const std::string& path) { return vfray::read_mesh(path); }

RenderParams table_params(const vfray::TetMesh&, int size) {
  // CHOICE: the paper gives no view or TF; the golden's default ramp TF, unshaded, a view
  // from azimuth 30, elevation 20 (so rays cross the mesh obliquely).
  RenderParams p;
  p.shading = false;
  p.view.width = p.view.height = size;
  p.view.azimuth = 30;
  p.view.elevation = 20;
  p.threads = 1;
  return p;
}

json run_point(const std::string& mesh_path, const RenderParams& p, const CellOptions& o) {
  return run_in_child("cell", [&]() -> json {
    const vfray::TetMesh mesh = load_mesh(mesh_path);
    const CellResult r = run_cell(mesh, p, o);
    double busy = 0, dma = 0, idle = 0, tot = 0;
    for (const auto& s : r.spes)
      busy += double(s.busy_cycles), dma += double(s.dma_wait_cycles), idle += double(s.idle_cycles),
          tot += double(s.total_cycles);
    json b = {{"spe_busy", tot > 0 ? busy / tot : 0},
              {"spe_dma_wait", tot > 0 ? dma / tot : 0},
              {"spe_idle", tot > 0 ? idle / tot : 0},
              {"mic_utilisation", r.mic.utilisation},
              {"ppe_syscall_share", double(r.ppe.syscall_cycles) / double(r.frame_cycles)},
              {"ppe_serial_share",
               double(r.ppe.phase_rotate + r.ppe.phase_visible + r.ppe.phase_composite) / double(r.frame_cycles)}};
    return {{"seconds", r.frame_seconds},
            {"cycles", r.frame_cycles},
            {"rays", r.counters.rays},
            {"cells", r.counters.cells},
            {"bounds", b},
            {"wall", r.wall_seconds}};
  });
}

std::vector<Table2Row> run_table2(const std::vector<std::string>& meshes, const RenderParams& p, const CellOptions& o,
                                  int max_spes) {
  std::vector<Table2Row> rows;
  for (const auto& path : meshes) {
    Table2Row row;
    row.dataset = dataset_key(path);
    CellOptions base = o;
    base.ppe_only = true;
    base.machine.spes = 1;
    row.baseline_seconds = run_point(path, p, base)["seconds"].get<double>();
    for (int n = 1; n <= max_spes; ++n) {
      CellOptions c = o;
      c.ppe_only = false;
      c.machine.spes = n;
      const json j = run_point(path, p, c);
      const double s = j["seconds"].get<double>();
      row.seconds.push_back(s);
      row.speedup.push_back(row.baseline_seconds / s);
      row.bounds.push_back(j["bounds"]);
    }
    row.paper = paper_table2(row.dataset);
    rows.push_back(row);
  }
  return rows;
}

Table3Row run_table3(const std::string& path, const RenderParams& p0, const CellOptions& o,
                     const std::vector<int>& sizes) {
  Table3Row row;
  row.dataset = dataset_key(path);
  row.sizes = sizes;
  CellOptions c = o;
  c.ppe_only = false;
  for (int s : sizes) {
    RenderParams p = p0;
    p.view.width = p.view.height = s;
    row.seconds.push_back(run_point(path, p, c)["seconds"].get<double>());
  }
  // Least squares in pixels.
  const size_t n = sizes.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = double(sizes[i]) * sizes[i], y = row.seconds[i];
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double den = double(n) * sxx - sx * sx;
  row.slope = den != 0 ? (double(n) * sxy - sx * sy) / den : 0;
  row.intercept = (sy - row.slope * sx) / double(n);
  double ss_res = 0, ss_tot = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = double(sizes[i]) * sizes[i], f = row.intercept + row.slope * x;
    ss_res += (row.seconds[i] - f) * (row.seconds[i] - f);
    ss_tot += (row.seconds[i] - sy / double(n)) * (row.seconds[i] - sy / double(n));
  }
  row.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 1;
  row.extrapolated_2k = row.intercept + row.slope * 2048.0 * 2048.0;
  row.extrapolated_4k = row.intercept + row.slope * 4096.0 * 4096.0;
  row.paper = paper_table3(row.dataset);
  return row;
}

std::string format_table2(const std::vector<Table2Row>& rows) {
  std::string s = "Table II: speed-up over the PPE-only baseline (simulated / paper)\n";
  char b[256];
  for (const auto& r : rows) {
    std::snprintf(b, sizeof b, "%-9s baseline %.4f s:", r.dataset.c_str(), r.baseline_seconds);
    s += b;
    for (size_t i = 0; i < r.speedup.size(); ++i) {
      std::snprintf(b, sizeof b, "  %zu SPE %.2f/%.2f", i + 1, r.speedup[i], i < r.paper.size() ? r.paper[i] : 0.0);
      s += b;
    }
    s += "\n";
    if (!r.bounds.empty()) {
      const json& last = r.bounds.back();
      std::snprintf(
          b, sizeof b,
          "          at %zu SPEs: SPEs busy %.0f%%, DMA wait %.0f%%, idle %.0f%%; PPE syscalls %.0f%%, serial "
          "phases %.1f%%; MIC %.1f%% busy\n",
          r.bounds.size(), 100 * last["spe_busy"].get<double>(), 100 * last["spe_dma_wait"].get<double>(),
          100 * last["spe_idle"].get<double>(), 100 * last["ppe_syscall_share"].get<double>(),
          100 * last["ppe_serial_share"].get<double>(), 100 * last["mic_utilisation"].get<double>());
      s += b;
    }
  }
  return s;
}

std::string format_table3(const std::vector<Table3Row>& rows) {
  std::string s = "Table III: seconds for 6 SPEs against image size (simulated; paper)\n";
  char b[256];
  for (const auto& r : rows) {
    s += r.dataset + ":";
    for (size_t i = 0; i < r.sizes.size(); ++i) {
      std::snprintf(b, sizeof b, "  %d^2 %.3f s", r.sizes[i], r.seconds[i]);
      s += b;
    }
    std::snprintf(b, sizeof b, "\n  fit: %.4g s + %.4g s/pixel, R^2 = %.5f; 2K^2 %.2f s, 4K^2 %.2f s", r.intercept,
                  r.slope, r.r2, r.extrapolated_2k, r.extrapolated_4k);
    s += b;
    if (!r.paper.empty()) {
      std::snprintf(b, sizeof b, "  (paper: 256^2 %.1f, 512^2 %.1f, 1K^2 %.1f, 2K^2 %.1f, 4K^2 %.1f s)", r.paper[0],
                    r.paper[1], r.paper[2], r.paper[3], r.paper[4]);
      s += b;
    }
    s += "\n";
  }
  return s;
}

}  // namespace vrw::bench::cell
