// vrw vogue: render a volume through the VOGUE SystemC model (one unit at pin level): the host
// loads the volume into VoluMem, the LUTs and registers and the ray table over TLM, the rays
// run through ASQ, VoluMem, REX, the LUTs, COLOSSUS and COMET, and the frame buffer is read
// back. Prints the frame time and rate at the unit clock and the bottleneck; --check compares
// with the golden image-order caster's bit-accurate path bit for bit.
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/model_cli.h"
#include "app/options.h"
#include "app/registry.h"
#include "models/vogue/testbench/bench.h"
#include "models/vogue/testbench/multi_bench.h"
#include "models/vogue/testbench/table2.h"
#include "reference/error.h"
#include "rtl_models/common/params.h"
#include "testbench/common/sc_support.h"

namespace vrw::cli {

namespace {

using namespace vrw::bench::vogue;

struct VogueCmd {
  VolumeOptions vo;
  RenderOptions ro;
  ModelOutputOptions out;
  VogueOptions opt;
  std::string mapping = "parity", model = "rtl";
  bool help_map = false, table2 = false;
  double table2_clock = 0;
  int units = 1;
  std::vector<int> table2_units{1, 8};  // the 64-unit 512^3 row takes minutes: opt in
  std::string interconnect;
  double link_mbps = 0, link_latency_ns = 50;
  bool link_mbps_given = false, model_given = false;

  // --units 8 / 64: the multi-unit TLM model (tlm/multi_unit.h). Defaults: the bus for 8 units,
  // the ring network for 64; a bus link of 4 bytes and a ring link of 1 byte per unit clock.
  tlmc::vogue::MultiUnitParams multi_params() const {
    // The unit clock first: the default link bandwidth is derived from it.
    rtl::check_range<double>("vogue", "clock MHz", opt.clock_mhz, 1e-3, 1e5);
    tlmc::vogue::MultiUnitParams mp;
    mp.units = units;
    mp.interconnect = interconnect.empty()
                          ? (units == 64 ? tlmc::vogue::Interconnect::kRing : tlmc::vogue::Interconnect::kBus)
                          : tlmc::vogue::interconnect_from_string(interconnect);
    mp.link_mbps =
        link_mbps_given ? link_mbps : opt.clock_mhz * (mp.interconnect == tlmc::vogue::Interconnect::kBus ? 4 : 1);
    mp.link_latency_ns = link_latency_ns;
    mp.validate("vogue");
    return mp;
  }

  int run_table2() const {
    for (int u : table2_units)
      if (u != 1 && u != 8 && u != 64)
        throw param_error("vogue: --table2-units " + std::to_string(u) + " must be 1, 8 or 64 (Table 2's rows)");
    double clock = table2_clock;
    const auto rows = bench::vogue::run_table2(paper_table2(), clock, table2_units);
    std::printf("%s", format_table2(rows, clock).c_str());
    std::printf(
        "image n x n along z, pixel = voxel, one sample per voxel; clock %s; 7-access mode bound by REX's "
        "stencil unit (one cell corner per clock: 8 clocks per point)\n",
        table2_clock > 0 ? "as given" : "derived from the 1-unit fast-mode row (2.5 Hz)");
    bool ok = true;
    for (const auto& r : rows)
      if (r.simulated)
        for (int m = 0; m < 3; ++m) ok &= std::fabs(r.error(m)) < 0.10;
    return ok ? kExitOk : kExitMismatch;
  }

  int run() {
    vrw::sc::install_report_handler();  // SystemC errors become one-line vrw errors
    if (table2) return run_table2();
    if (model != "rtl" && model != "tlm") throw param_error("vogue: --model " + model + " must be rtl or tlm");
    const tlmc::vogue::MultiUnitParams mp = multi_params();  // checked before the volume is read
    if (units > 1 && model_given && model == "rtl")
      throw param_error("vogue: --units " + std::to_string(units) + " is the TLM multi-unit model (--model tlm)");
    if (units > 1 && !out.vcd.empty()) throw param_error("vogue: --vcd needs one unit at pin level (--units 1)");
    const Volume vol = vo.load();
    RenderParams p = ro.build(vol);
    p.bit_accurate = true;  // the model is the bit-accurate datapath
    p.validate();
    opt.mapping = rtl::vogue::bank_mapping_from_string(mapping);
    opt.unit_params(vol, p);  // every parameter checked before anything is simulated or written
    if (help_map) {
      const auto up = opt.unit_params(vol, p);
      const int pixels = up.width * up.height;
      const size_t regs = rtl::vogue::frame_layout(up.widths, pixels).words();
      const size_t rays = rtl::vogue::ray_layout(pixels, up.max_count).words() * size_t(pixels);
      std::printf("%s", tlmc::vogue::address_map(up, regs, rays).describe().c_str());
      return kExitOk;
    }
    out.check_writable_outputs({"image"});
    if (units > 1) {
      VogueMultiResult r = run_vogue_multi(vol, p, opt, mp);
      if (out.check) r.run.golden = check_against_golden(vol, p, r.pixels);
      repeat_frames(r.run, out.repeat, [&] { return run_vogue_multi(vol, p, opt, mp).run.simulation.wall_seconds; });
      return finish(r.run, out);
    }
    if (model == "tlm") {
      if (!out.vcd.empty()) throw param_error("vogue: --vcd needs --model rtl (the TLM model has no pins)");
      VogueTlmResult r = run_vogue_tlm(vol, p, opt);
      if (out.check) r.run.golden = check_against_golden(vol, p, r.pixels);
      repeat_frames(r.run, out.repeat, [&] { return run_vogue_tlm(vol, p, opt).run.simulation.wall_seconds; });
      return finish(r.run, out);
    }
    VogueOptions o = opt;
    o.vcd = out.vcd_stem();
    VogueRtlResult r = run_vogue_rtl(vol, p, o);
    if (out.check) r.run.golden = check_against_golden(vol, p, r.pixels);
    repeat_frames(r.run, out.repeat, [&] {
      VogueOptions q = opt;
      q.vcd.clear();
      return run_vogue_rtl(vol, p, q).run.simulation.wall_seconds;
    });
    return finish(r.run, out);
  }
};

}  // namespace

void register_vogue(CLI::App& root, std::vector<Command>& cmds) {
  auto cmd = std::make_shared<VogueCmd>();
  CLI::App* app = root.add_subcommand(
      "vogue",
      "Render through the VOGUE SystemC model (Tuebingen; one unit, pin level): the host writes the volume into "
      "VoluMem (eight banks by parity of x, y, z), the LUTs, registers and one ray per pixel over TLM; the ASQ "
      "generates the ray points and their 1, 4 or 7 eight-voxel accesses (--gradient fast, central4, stencil7), "
      "REX reconstructs the sample and gradient, the LUTs classify, cascaded COLOSSUS units shade (one per light, "
      "Phong, point lights, depth cue) and COMET composites front to back with early ray termination into the "
      "frame buffer, which the host reads back. Prints the frame time and rate at the unit clock and the "
      "bottleneck. The model is the bit-accurate image-order datapath; --bits takes its widths.");
  cmd->vo.add(*app);
  cmd->ro.add(*app);
  app->add_option("--mapping", cmd->mapping,
                  "VoluMem bank mapping: parity (the paper's) or naive (linear address mod 8)")
      ->capture_default_str();
  app->add_option("--bank-cycle", cmd->opt.bank_cycle, "VoluMem bank cycle time in unit clocks")->capture_default_str();
  app->add_option("--capacity", cmd->opt.capacity_bytes, "VoluMem capacity in bytes (the paper's 256 MB)")
      ->capture_default_str();
  app->add_option("--colossus-units", cmd->opt.colossus_units, "Cascaded COLOSSUS units (lights supported, 1..4)")
      ->capture_default_str();
  app->add_option("--rex-windows", cmd->opt.rex_windows, "REX window FIFO depth (ASQ credits)")->capture_default_str();
  app->add_option("--stencil-corners", cmd->opt.stencil_corners_per_clock,
                  "Cell corners the REX stencil unit evaluates per clock (stencil7 mode)")
      ->capture_default_str();
  app->add_option("--clock-mhz", cmd->opt.clock_mhz, "Unit clock in MHz (default: what Table 2's 1-unit row implies)")
      ->capture_default_str();
  app->add_option("--trace-bank", cmd->opt.trace_bank, "VoluMem bank traced in the VCD")->capture_default_str();
  app->add_option("--model", cmd->model, "rtl (pin level) or tlm (loosely timed, the same cycles and image)")
      ->capture_default_str()
      ->each([cmd](const std::string&) { cmd->model_given = true; });
  app->add_option("--units", cmd->units,
                  "VOGUE units: 1, 8 (2x2x2 subvolumes) or 64 (4x4x4); several units are the TLM multi-unit model")
      ->capture_default_str();
  app->add_option("--interconnect", cmd->interconnect,
                  "bus (multi-master bus, up to 8 units; default for 8) or ring (4x4x4 ring-connected cubic "
                  "network; default for 64)");
  app->add_option("--link-mbps", cmd->link_mbps,
                  "Bus / ring link bandwidth in MB/s (default: bus 4 bytes, ring link 1 byte per unit clock)")
      ->each([cmd](const std::string&) { cmd->link_mbps_given = true; });
  app->add_option("--link-latency", cmd->link_latency_ns, "Latency per bus message / ring hop in ns")
      ->capture_default_str();
  app->add_flag("--timing-model", cmd->opt.with_timing_model,
                "RTL: also run the TLM unit model on the frame and report its cycles beside the RTL's");
  app->add_flag("--help-map", cmd->help_map, "Print the host interface's address map and exit");
  app->add_flag("--table2", cmd->table2,
                "Print the paper's Table 2 (1, 8 and 64 units, three gradient modes) from "
                "simulated time and exit (1 when a row is off by 10 % or more)");
  app->add_option(
         "--table2-units", cmd->table2_units,
         "Table 2 rows to simulate by unit count (1, 8, 64; default 1,8: the 64-unit 512^3 row takes about 10 minutes)")
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--table2-clock", cmd->table2_clock, "Table 2 at this unit clock in MHz (default: derived)")
      ->check(CLI::Range(0.001, 100000.0));
  cmd->out.add(*app, "vogue.png", "golden image-order caster's bit-accurate path", "waveforms/vogue.gtkw");
  cmds.push_back({app, [cmd] { return cmd->run(); }});
}

VRW_REGISTER_COMMANDS(60, register_vogue)

}  // namespace vrw::cli
