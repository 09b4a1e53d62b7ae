// vrw virim: render a volume through the VIRIM SystemC model (pin-level modules: geometry
// unit, bus, DSP FIFOs, 16 DSPs, master CPU), write the image and stats JSON (and a VCD),
// check it bit for bit against the golden object-order caster; --table1 prints the paper's
// Table 1 from simulated time.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "app/model_cli.h"
#include "app/object_order_params.h"
#include "app/options.h"
#include "app/registry.h"
#include "models/virim/testbench/bench.h"
#include "reference/error.h"
#include "reference/volume_io.h"
#include "testbench/common/child_process.h"

namespace vrw::cli {

namespace {

using namespace vrw::bench::virim;

struct VirimCmd {
  VolumeOptions vo;
  RenderOptions ro;
  ModelOutputOptions out;
  VirimOptions opt;
  std::string filter = "trilinear", shading = "heidelberg", cube = "cells", zgrad = "central";
  double light_angle = 45;
  bool light_right = false, table1 = false, no_cache = false, no_box = false;
  int dsps = 16;
  unsigned fifo = 512, cpe = 15, light_pass = 1, page_words = 512, hit = 1, miss = 4;
  size_t dram_words = size_t(1) << 21;
  double link_mbps = 40;
  std::string data_dir, layout = "brick", model, window;
  uint64_t drop = 0;
};

oo::ObjectOrderParams build(const VirimCmd& s, const Volume& vol) {
  const RenderParams rp = s.ro.build(vol);
  oo::ObjectOrderParams p = object_order_params(rp, s.filter, s.shading, s.cube, s.zgrad, s.light_angle, s.light_right);
  p.bit_accurate = true;  // the model is the bit-accurate datapath
  p.validate();
  return p;
}

VirimOptions options(const VirimCmd& s) {
  VirimOptions o = s.opt;
  o.hw.dsp.dsps = s.dsps;
  o.hw.fifo_depth = s.fifo;
  o.hw.dsp.cycles_per_element = s.cpe;
  o.hw.dsp.light_pass_cycles = s.light_pass;
  o.hw.memory.page_words = s.page_words;
  o.hw.memory.page_hit_cycles = s.hit;
  o.hw.memory.page_miss_cycles = s.miss;
  o.hw.memory.words_per_bank = s.dram_words;
  o.hw.memory.cache = !s.no_cache;
  if (s.layout != "brick" && s.layout != "linear") throw param_error("--dram-layout must be brick or linear");
  o.hw.memory.layout = s.layout == "brick" ? rtl::virim::DramLayout::kBrick : rtl::virim::DramLayout::kLinear;
  o.hw.master.link_mbytes_per_s = s.link_mbps;
  o.hw.inject_bus_drop = s.drop;
  // Defaults: a frame on the pin-level model over the box; Table 1 on the TLM model with per-ray
  // entry and exit (its one rule, bench.h: table1_params).
  const std::string model = !s.model.empty() ? s.model : s.table1 ? "tlm" : "rtl";
  const std::string window = !s.window.empty() ? s.window : s.table1 ? "ray" : "box";
  if (model != "rtl" && model != "tlm") throw param_error("virim: --model must be rtl or tlm, not " + model);
  if (window != "box" && window != "ray") throw param_error("virim: --resample must be box or ray, not " + window);
  o.model = model == "rtl" ? VirimModel::kRtl : VirimModel::kTlm;
  o.ray_clip = window == "ray";
  o.vcd = s.out.vcd_stem();
  o.check = s.out.check;
  return o;
}

int run_table1(const VirimCmd& s) {
  std::string data = s.data_dir;
  if (data.empty()) data = std::getenv("VRW_DATA_DIR") ? std::getenv("VRW_DATA_DIR") : "../shared/data";
  const VirimOptions o = options(s);
  o.validate();
  std::printf(
      "VIRIM Table 1 from simulated time (%s model, %s; view 45/0, image edge = volume diagonal, step 1 "
      "voxel, ramp TF)\n",
      o.model == VirimModel::kTlm ? "TLM" : "pin-level", o.ray_clip ? "per-ray entry and exit" : "whole box");
  std::printf("%-8s %-12s %-26s %12s %14s %9s %7s %7s %s\n", "modules", "dataset", "window (W x planes x K)",
              "elements", "frame cycles", "sim Hz", "paper", "diff", "bounded by");
  int bad = 0;
  for (const Table1Row& row : kTable1) {
    const nlohmann::json j = bench::run_in_child("virim --table1", [&] {
      nlohmann::json out = run_table1_row(row, data, o);
      return out;
    });
    const double hz = j["frame"]["frame_rate_hz"].get<double>();
    const double diff = 100.0 * (hz - row.paper_hz) / row.paper_hz;
    bad += std::fabs(diff) > 10;
    const auto& w = j["details"]["window"];
    char win[64];
    std::snprintf(win, sizeof win, "%d x %d x %d", w["width"].get<int>(), w["planes"].get<int>(),
                  w["slices"].get<int>());
    std::printf("%-8d %-12s %-26s %12lld %14llu %9.2f %7.1f %+6.1f%% %s\n", row.modules, row.dataset, win,
                j["details"]["dsp_elements"].get<long long>(), j["frame"]["frame_cycles"].get<unsigned long long>(), hz,
                row.paper_hz, diff, j["bottleneck"].get<std::string>().c_str());
    const auto& e = j["details"]["explain"];
    std::printf(
        "         resampled/voxel %.2f, GU %.1f M loc/s (%.2f cycles/loc, page misses %.1f%%), DSPs %.1f M/s peak,"
        " light pass %.1f%% of DSP time, FIFO full %llu cycles, image transfer %.1f%% of frame, %.1f M voxels/s,"
        " wall %.0f s\n",
        e["resampled_per_voxel"].get<double>(), e["geometry_unit_locations_per_second"].get<double>() / 1e6,
        e["geometry_unit_cycles_per_location"].get<double>(), 100 * e["page_miss_rate"].get<double>(),
        e["dsp_peak_elements_per_second"].get<double>() / 1e6, 100 * e["light_pass_fraction_of_dsp_busy"].get<double>(),
        e["fifo_full_cycles"].get<unsigned long long>(), 100 * e["image_transfer_fraction"].get<double>(),
        e["voxels_per_second"].get<double>() / 1e6, j["simulation"]["wall_seconds"].get<double>());
  }
  return bad ? 1 : 0;
}

int run(VirimCmd& s) {
  if (s.table1) return run_table1(s);
  s.out.check_writable_outputs({"image"});
  const Volume vol = s.vo.load();
  const oo::ObjectOrderParams p = build(s, vol);
  const VirimOptions o = options(s);
  bench::ModelRun r = run_virim(vol, p, o);
  if (s.out.repeat > 1)
    repeat_frames(r, s.out.repeat, [&] {
      VirimOptions q = o;
      q.vcd.clear(), q.check = false;
      return run_virim(vol, p, q).simulation.wall_seconds;
    });
  return finish(r, s.out);
}

void register_virim(CLI::App& root, std::vector<Command>& cmds) {
  auto s = std::make_shared<VirimCmd>();
  CLI::App* app = root.add_subcommand("virim",
                                      "Render through the VIRIM SystemC model (Mannheim; geometry unit, "
                                      "240 MB/s bus, DSP FIFOs, 16 DSPs) and check it against object order");
  s->vo.add(*app);
  s->ro.add(*app);
  for (const char* name : {"--gradient", "--projection", "--light", "--depth-cue", "--xray-gain", "--opaque-threshold",
                           "--bits", "--gradient-opacity", "--gradient-max", "--bit-accurate"})
    if (auto* opt = app->get_option_no_throw(name)) app->remove_option(opt);
  s->out.add(*app, "virim.png", "golden object-order caster's bit-accurate path", "waveforms/virim.gtkw");
  app->add_option("--filter", s->filter, "Weight-memory filter: trilinear or sinc")->capture_default_str();
  app->add_option("--shading", s->shading, "heidelberg, phong or none")->capture_default_str();
  app->add_option("--data-cube", s->cube, "cells or centres")->capture_default_str();
  app->add_option("--z-gradient", s->zgrad, "central or none")->capture_default_str();
  app->add_option("--light-angle", s->light_angle, "Second light's angle to the view, degrees")->capture_default_str();
  app->add_flag("--light-right", s->light_right, "Second light from the right");
  app->add_option("--model", s->model,
                  "rtl: the pin-level modules; tlm: the loosely-timed modules (same cores and latencies, "
                  "several times faster, no VCD). Default rtl, --table1: tlm");
  app->add_option("--resample", s->window,
                  "What the geometry unit resamples: box (the view-aligned box of the rotated volume) or ray "
                  "(each ray between its entry and exit; both models). Default box, --table1: ray");
  app->add_option("--modules", s->opt.modules, "VIRIM modules (the frame split into bands of planes)")
      ->capture_default_str();
  app->add_option("--dsps", s->dsps, "DSPs per module")->capture_default_str();
  app->add_option("--fifo-depth", s->fifo, "Words per DSP FIFO")->capture_default_str();
  app->add_option("--dsp-cycles", s->cpe, "DSP clocks per volume element")->capture_default_str();
  app->add_option("--light-pass-cycles", s->light_pass, "DSP clocks per column of the light-1 pass")
      ->capture_default_str();
  app->add_option("--page-words", s->page_words, "DRAM page size in words")->capture_default_str();
  app->add_option("--page-hit-cycles", s->hit, "Clocks of a page-mode access")->capture_default_str();
  app->add_option("--page-miss-cycles", s->miss, "Clocks of a page miss")->capture_default_str();
  app->add_option("--dram-words", s->dram_words, "DRAM words per bank (2^21: 4 Mbit parts, 256^3; 2^23: 16 Mbit)")
      ->capture_default_str();
  app->add_flag("--no-cache", s->no_cache, "Disable the memory's 1-entry cache");
  app->add_option("--dram-layout", s->layout, "DRAM pages: brick (8x8x8 words per page) or linear (x rows)")
      ->capture_default_str();
  app->add_option("--clock", s->opt.hw.clock_mhz, "Module clock, MHz")->capture_default_str();
  app->add_option("--host-link", s->link_mbps, "Master CPU to host bandwidth, MB/s")->capture_default_str();
  app->add_option("--trace-bank", s->opt.hw.trace_bank, "Memory bank traced in the VCD")->capture_default_str();
  app->add_option("--trace-dsp", s->opt.hw.trace_dsp, "DSP FIFO traced in the VCD")->capture_default_str();
  app->add_option("--inject-bus-drop", s->drop, "Fault injection: the bus loses every N-th word");
  app->add_flag("--table1", s->table1, "Print Table 1 from simulated time (engine and bonsai datasets)");
  app->add_option("--data-dir", s->data_dir,
                  "--table1: the datasets' directory (default $VRW_DATA_DIR or ../shared/data)");
  cmds.push_back({app, [s]() { return run(*s); }});
}

}  // namespace

VRW_REGISTER_COMMANDS(60, register_virim)

}  // namespace vrw::cli
