// vrw cube3: render a volume through the Cube-3 SystemC model (pin level, or the loosely-timed
// timing model), check it against the golden hybrid caster, print Table 3 from simulated
// cycles; vrw cube3-speed: the simulation-speed table. This file only maps flags onto the
// model's configuration; output, stats, summary and child processes are the kit's (app/).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/hybrid_bits.h"
#include "app/model_cli.h"
#include "app/options.h"
#include "app/registry.h"
#include "models/cube3/testbench/bench.h"
#include "reference/error.h"
#include "reference/generators.h"
#include "testbench/common/child_process.h"

namespace vrw::cli {

namespace {

using namespace vrw::bench::cube3;

struct Cube3Cmd {
  VolumeOptions vo;
  RenderOptions ro;
  ModelOutputOptions out;
  Cube3Options opt;
  std::string mapping = "skewed", model = "rtl", fetch = "cfb", shading = "phong", frames, fast_bus = "lt";
  bool table3 = false;
  int table3_width = -1, abc_samples = 6;

  HybridParams params(const Volume& vol) const {
    RenderOptions r = ro;
    r.bits.clear();
    HybridParams p;
    p.render = r.build(vol);
    p.render.bit_accurate = true;  // the model is the bit-accurate datapath
    p.shading_model = hybrid_shading_from_string(shading);
    p.abc_samples = abc_samples;
    if (!ro.bits.empty()) apply_hybrid_bits(p.fixed, ro.bits);
    p.validate();
    return p;
  }

  int run_table3() const {
    HybridParams p;
    p.render.view.azimuth = ro.azimuth;
    p.render.view.elevation = ro.elevation;
    p.render.bit_accurate = true;
    // --table3-bus-width, else --bus-width, else n/16 per row.
    const int width = table3_width != -1 ? table3_width : opt.bus_width;
    const auto rows = bench::cube3::run_table3(paper_table3(), p, width);
    std::printf("%s", format_table3(rows).c_str());
    if (width == -1)
      std::printf(
          "bus width: n/16 voxels per cycle (n bits: a 16-bit voxel per 16 modules per cycle); each frame "
          "fetches all n^2 beams once, so frame cycles = 16 n^2 + pipeline tail, and the rate is bound by "
          "the Fast Bus as the paper says\n");
    else
      std::printf("bus width: %d voxels per cycle for every row\n", width);
    bool ok = true;
    for (const auto& r : rows) ok &= std::fabs(r.error()) < 0.10;
    return ok ? kExitOk : kExitMismatch;
  }

  // 4D: --frames a,b,c (volume specs) or a folder of .nrrd/.nhdr files (in name order).
  std::vector<Volume> load_frames() const {
    std::vector<std::string> specs;
    std::error_code ec;
    if (std::filesystem::is_directory(frames, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(frames)) {
        const std::string x = e.path().extension().string();
        if (x == ".nrrd" || x == ".nhdr") specs.push_back(e.path().string());
      }
      std::sort(specs.begin(), specs.end());
      if (specs.empty()) throw param_error("--frames: no .nrrd or .nhdr file in '" + frames + "'");
    } else {
      std::stringstream ss(frames);
      for (std::string s; std::getline(ss, s, ',');)
        if (!s.empty()) specs.push_back(s);
    }
    std::vector<Volume> vols;
    for (const auto& s : specs) {
      VolumeOptions o = vo;
      o.spec = s;
      vols.push_back(o.load());
    }
    return vols;
  }

  int run_sequence() {
    if (model != "rtl") throw param_error("--frames needs --model rtl (the 4D frames are rendered and checked)");
    const std::vector<Volume> vols = load_frames();
    const HybridParams p = params(vols.front());
    opt.mapping = rtl::cube3::cfb_mapping_from_string(mapping);
    opt.fetch = rtl::cube3::fetch_region_from_string(fetch);
    opt.vcd = out.vcd_stem();
    std::vector<std::string> roles{"image", "base"};
    for (size_t k = 1; k < vols.size(); ++k)
      roles.push_back("f" + std::to_string(k)), roles.push_back("f" + std::to_string(k) + "_base");
    out.check_writable_outputs(roles);
    Cube3SequenceResult s = run_cube3_rtl_sequence(vols, p, opt);
    nlohmann::json names = nlohmann::json::array();
    for (const auto& v : vols) names.push_back(v.name);
    s.run.volume = {{"frames", names}, {"dims", vols.front().dims}};
    if (out.check) {
      bench::GoldenCheck all;
      for (size_t k = 0; k < vols.size(); ++k) {
        bench::GoldenCheck c = check_against_golden(vols[k], p, s.frames[k]);
        all.golden = c.golden;
        for (auto& im : c.images) {
          im.name = "frame " + std::to_string(k) + " " + im.name;
          all.images.push_back(im);
        }
      }
      s.run.golden = all;
    }
    return finish(s.run, out);
  }

  int run() {
    if (table3) return run_table3();
    if (!frames.empty()) return run_sequence();
    const Volume vol = vo.load();
    const HybridParams p = params(vol);
    opt.mapping = rtl::cube3::cfb_mapping_from_string(mapping);
    opt.fetch = rtl::cube3::fetch_region_from_string(fetch);
    opt.vcd = out.vcd_stem();
    if (fast_bus != "lt" && fast_bus != "at") throw param_error("--fast-bus must be lt or at, not '" + fast_bus + "'");
    opt.fast_bus_at = fast_bus == "at";
    if (model == "tlm") {
      if (out.check) throw param_error("--check needs --model rtl (the TLM timing model computes no image)");
      out.check_writable_outputs({});
      Cube3TlmResult r = run_cube3_tlm(vol, p, opt);
      r.run.volume = {{"name", vol.name}, {"dims", vol.dims}};
      repeat_frames(r.run, out.repeat, [&] { return run_cube3_tlm(vol, p, opt).wall_seconds; });
      return finish(r.run, out);
    }
    if (model != "rtl") throw param_error("--model must be rtl or tlm, not '" + model + "'");
    out.check_writable_outputs({"image", "base"});
    Cube3RtlResult r = run_cube3_rtl(vol, p, opt);
    r.run.volume = {{"name", vol.name}, {"dims", vol.dims}, {"checksum", vol.checksum()}};
    if (out.check) r.run.golden = check_against_golden(vol, p, r);
    Cube3Options again = opt;
    again.vcd.clear();
    repeat_frames(r.run, out.repeat, [&] { return run_cube3_rtl(vol, p, again).wall_seconds; });
    return finish(r.run, out);
  }
};

// Speed: each size in a child process (SystemC elaborates once per process).
struct SpeedCmd {
  std::vector<int> rtl_sizes{64, 128, 256}, tlm_sizes{128, 256, 512};
  double azimuth = 30, elevation = 20;
  std::string json_path;

  static nlohmann::json row(const std::string& model, int n, const bench::ModelRun& r) {
    return {{"model", model},
            {"n", n},
            {"bus_width", r.options["bus_width_voxels"]},
            {"frame_cycles", r.frame.frame_cycles},
            {"frame_rate_hz", r.frame.frame_rate_hz},
            {"wall_seconds", r.simulation.wall_seconds},
            {"cycles_per_second", r.simulation.cycles_per_wall_second}};
  }

  int run() const {
    HybridParams p;
    p.render.view.azimuth = azimuth;
    p.render.view.elevation = elevation;
    p.render.view.width = p.render.view.height = 256;
    p.render.tf = TransferFunction::preset("ml");
    p.render.bit_accurate = true;
    nlohmann::json rows = nlohmann::json::array();
    std::printf("model  n    bus vox/cyc  frame cycles  modelled Hz  wall s/frame  cycles/wall s\n");
    auto print = [&](const nlohmann::json& j) {
      rows.push_back(j);
      std::printf("%-4s %4d  %11d  %12llu  %11.2f  %12.3f  %13.0f\n", j["model"].get<std::string>().c_str(),
                  j["n"].get<int>(), j["bus_width"].get<int>(), j["frame_cycles"].get<unsigned long long>(),
                  j["frame_rate_hz"].get<double>(), j["wall_seconds"].get<double>(),
                  j["cycles_per_second"].get<double>());
      std::fflush(stdout);
    };
    for (int n : rtl_sizes)
      print(bench::run_in_child("cube3-speed", [&] {
        Cube3Options o;
        o.n = n;
        return row("RTL", n, run_cube3_rtl(make_marschner_lobb(n), p, o).run);
      }));
    for (int n : tlm_sizes)
      print(bench::run_in_child("cube3-speed", [&] {
        Cube3Options o;
        o.n = n;
        Volume shape;
        shape.dims = {n, n, n};
        shape.data.assign(size_t(n) * n * n, 0);
        return row("TLM", n, run_cube3_tlm(shape, p, o, false).run);
      }));
    if (!json_path.empty()) write_text_file(json_path, nlohmann::json{{"rows", rows}}.dump(2) + "\n");
    return kExitOk;
  }
};

}  // namespace

void register_cube3(CLI::App& root, std::vector<Command>& out) {
  auto cmd = std::make_shared<Cube3Cmd>();
  CLI::App* app = root.add_subcommand(
      "cube3",
      "Render through the Cube-3 SystemC model: the volume is written into the CFB over TLM, the frame runs through "
      "the Fast Bus, ray buffers, TRILINs, ABC buffers, shaders and the RPC, the base plane is read back over TLM "
      "and warped on the host. Prints the frame time and rate at the bus clock and the block that bounds it. The "
      "CFB holds n^3 voxels: a volume whose dims are not n^3 is zero-padded at the high end of each axis (n "
      "defaults to the smallest power of two that holds it); a volume larger than --n is rejected. Parallel "
      "or perspective projection (--perspective, --distance: per-ray templates, spread-corrected gradients, "
      "per-ray shading, projective warp on the host), one sample per slice. --table3 prints the paper's Table 3 from "
      "simulated cycles. The model is "
      "the bit-accurate hybrid datapath; --bits takes the hybrid widths (voxel, pos, weight, grad, lut_value, "
      "lut_grad, depth, tau, color, ks, normal, accum, warp, warp_weight).");
  cmd->vo.add(*app);
  cmd->ro.add(*app);
  // The shared render options name every caster's features; the model takes only Cube-3's, so the
  // rest are not offered (the hybrid's parameter checks would refuse them anyway).
  for (const char* name : {"--step", "--gradient", "--depth-cue", "--threads", "--bit-accurate"})
    app->remove_option(app->get_option(name));
  app->get_option("--light")->description(
      "The light (Cube-3 has one, parallel): direction x,y,z[,intensity] from the centre in the camera frame "
      "(right, down, forward). Default -1,-1,-2");
  app->get_option("--bits")->description(
      "Hybrid datapath widths name=bits,... (voxel, pos, weight, grad, lut_value, lut_grad, depth, tau, color, ks, "
      "normal, accum, warp, warp_weight)");
  cmd->out.add(*app, "cube3.png", "golden hybrid caster (base plane and final image)", "waveforms/cube3.gtkw");
  app->add_option("--n", cmd->opt.n, "CFB edge n (power of two, 4..512; default: the smallest that holds the volume)")
      ->check(CLI::Range(1, 512));
  app->add_option("--bus-width", cmd->opt.bus_width,
                  "Fast Bus width in voxels per cycle (default n/16, as Table 3 implies)")
      ->check(CLI::Range(1, 512));
  app->add_option("--bus-mhz", cmd->opt.bus_mhz, "Fast Bus clock in MHz (default: Table 3's for this n: 8, 33 or 125)")
      ->check(CLI::Range(0.001, 100000.0));
  app->add_option("--mapping", cmd->mapping, "CFB mapping: skewed (k=(x+y+z) mod n) or naive (k=z)")
      ->capture_default_str();
  app->add_option("--shading-model", cmd->shading,
                  "phong or gouraud (the golden hybrid's Gouraud: light at the slice-plane samples, interpolated "
                  "along the ray; with Cube-3's one sample per slice it gives Phong's integers)")
      ->capture_default_str();
  app->add_option("--abc-samples", cmd->abc_samples,
                  "ABC gradient estimator (Table 4): 6 (central differences), 10 (slice-plane Sobel) or 12 (edge "
                  "stencil) samples from the neighbouring rays; reference/hybrid/abc.h defines them")
      ->capture_default_str();
  app->add_option("--frames", cmd->frames,
                  "4D: render a sequence of volumes of one size (comma-separated volume specs, or a folder of "
                  ".nrrd/.nhdr files in name order) through one machine; each is streamed into the CFB over the host "
                  "link between frames. The stats give each frame's host-link load time against its frame time "
                  "(details.sequence) and which bounds the 4D rate; the frames' images are <stem>_f<k>.png");
  app->add_option("--fast-bus", cmd->fast_bus,
                  "The TLM model's Fast Bus: lt (loosely timed, b_transport with cycle stamps: fast, for tables and "
                  "sweeps) or at (approximately timed: BEGIN_REQ/END_REQ/BEGIN_RESP in simulated time; the same "
                  "cycles, slower); with --model rtl it is the TLM twin's (--check runs none)")
      ->capture_default_str();
  app->add_option("--fetch", cmd->fetch,
                  "Fetch region: cfb (every beam of the n^3 CFB crosses the Fast Bus each frame, as in the paper's "
                  "machine and Table 3) or data (only the beams of the data box the base plane's PRPs use); the image "
                  "is the same, the frame time is not. The stats JSON names it (options.fetch_region)")
      ->capture_default_str();
  app->add_option("--ray-buffer-slots", cmd->opt.ray_buffer_slots, "PRP slots in the ray buffers")
      ->capture_default_str();
  app->add_option("--model", cmd->model,
                  "rtl (pin level, image + timing) or tlm (transaction level, timing only; its Fast Bus: --fast-bus)")
      ->capture_default_str();
  app->add_option("--trace-module", cmd->opt.trace_module, "CFB memory module traced in the VCD")
      ->capture_default_str();
  app->add_option("--trace-lane", cmd->opt.trace_lane, "TRILIN/ABC/shader lane traced in the VCD")
      ->capture_default_str();
  app->add_flag("--table3", cmd->table3,
                "Print Table 3 (bus clock, dataset, frame rate) from simulated cycles, at --bus-width if given");
  app->add_option("--table3-bus-width", cmd->table3_width, "Table 3 with this bus width for every row")
      ->check(CLI::Range(1, 512));
  out.push_back({app, [cmd] { return cmd->run(); }});

  auto sp = std::make_shared<SpeedCmd>();
  CLI::App* speed =
      root.add_subcommand("cube3-speed",
                          "Simulation speed of the Cube-3 models: cycles per wall second and wall time per frame "
                          "(Marschner-Lobb, one run per size, each in a child process)");
  speed->add_option("--rtl-sizes", sp->rtl_sizes, "n for the pin-level model")->delimiter(',')->capture_default_str();
  speed->add_option("--tlm-sizes", sp->tlm_sizes, "n for the TLM timing model")->delimiter(',')->capture_default_str();
  speed->add_option("--azimuth", sp->azimuth, "View azimuth")->capture_default_str();
  speed->add_option("--elevation", sp->elevation, "View elevation")->capture_default_str();
  speed->add_option("--json", sp->json_path, "Also write the rows as JSON");
  out.push_back({speed, [sp] { return sp->run(); }});
}

VRW_REGISTER_COMMANDS(50, register_cube3)

}  // namespace vrw::cli
