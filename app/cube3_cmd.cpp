// vrw cube3: render a volume through the Cube-3 SystemC model (pin level, or
// the loosely-timed timing model), write the final and base-plane images, a
// stats JSON and optionally a VCD; check it against the golden hybrid caster;
// print Table 3 from simulated cycles; measure simulation speed.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "cube3_bench.h"
#include "error.h"
#include "generators.h"
#include "image.h"
#include "options.h"
#include "sc_support.h"

// libsystemc's own main() calls sc_main, so every program that links SystemC
// must define it. vrw has its own main (app/vrw.cpp), which takes precedence;
// this one is never entered.
int sc_main(int, char**) { return vrw::kExitInternal; }

namespace vrw::cli {

namespace {

using namespace vrw::bench::cube3;

std::string stem(const std::string& path) {
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path;
  return path.substr(0, dot);
}

// "name=bits,..." over the hybrid widths the model implements.
void apply_cube3_bits(HybridFixedConfig& c, const std::string& spec) {
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw param_error("--bits: expected name=bits, got '" + item + "'");
    const std::string n = item.substr(0, eq), val = item.substr(eq + 1);
    char* end = nullptr;
    const long v = std::strtol(val.c_str(), &end, 10);
    if (val.empty() || *end) throw param_error("--bits: '" + val + "' is not an integer");
    int* f = n == "voxel" ? &c.voxel_bits : n == "pos" ? &c.pos_frac_bits : n == "weight" ? &c.weight_bits
           : n == "grad" ? &c.grad_bits : n == "lut_value" ? &c.lut_value_bits : n == "lut_grad" ? &c.lut_grad_bits
           : n == "depth" ? &c.depth_frac_bits : n == "tau" ? &c.tau_bits : n == "color" ? &c.color_bits
           : n == "ks" ? &c.ks_bits : n == "normal" ? &c.normal_bits : n == "accum" ? &c.accum_bits
           : n == "warp" ? &c.warp_frac_bits : n == "warp_weight" ? &c.warp_weight_bits : nullptr;
    if (!f) throw param_error("--bits: unknown Cube-3 width '" + n + "'");
    *f = int(v);
  }
  if (spec.find("grad=") == std::string::npos) c.grad_bits = std::min(c.grad_bits, c.voxel_bits + 2);
  if (spec.find("lut_value=") == std::string::npos) c.lut_value_bits = std::min(c.lut_value_bits, c.voxel_bits);
  c.validate();
}

struct Cube3Cmd {
  VolumeOptions vo;
  RenderOptions ro;
  Cube3Options opt;
  std::string mapping = "skewed", model = "rtl", out = "cube3.png", base, stats, vcd;
  bool check = false, table3 = false, quiet = false;
  int table3_width = 0;

  HybridParams params(const Volume& vol) const {
    RenderOptions r = ro;
    r.bits.clear();
    HybridParams p;
    p.render = r.build(vol);
    p.render.bit_accurate = true;  // the model is the bit-accurate datapath
    if (!ro.bits.empty()) apply_cube3_bits(p.fixed, ro.bits);
    p.validate();
    return p;
  }

  int run_table3() const {
    HybridParams p;
    p.render.view.azimuth = ro.azimuth;
    p.render.view.elevation = ro.elevation;
    p.render.bit_accurate = true;
    const auto rows = bench::cube3::run_table3(paper_table3(), p, table3_width);
    std::printf("%s", format_table3(rows).c_str());
    std::printf("bus width: n/16 voxels per cycle unless --bus-width is given (n bits: a 16-bit voxel per 16 "
                "modules per cycle); each frame fetches all n^2 beams once, so frame cycles = 16 n^2 + pipeline "
                "tail, and the rate is bound by the Fast Bus as the paper says\n");
    bool ok = true;
    for (const auto& r : rows) ok &= std::fabs(r.error()) < 0.10;
    return ok ? kExitOk : kExitMismatch;
  }

  int run() {
    vrw::sc::install_report_handler();  // SystemC errors become one-line vrw errors
    if (table3) return run_table3();
    const Volume vol = vo.load();
    const HybridParams p = params(vol);
    opt.mapping = rtl::cube3::cfb_mapping_from_string(mapping);
    opt.vcd = vcd.empty() ? "" : stem(vcd);
    const std::string stats_path = stats.empty() ? stem(out) + ".json" : stats;
    check_writable(stats_path);
    nlohmann::json j;
    if (model == "tlm") {
      const Cube3TlmResult r = run_cube3_tlm(vol, p, opt);
      j = r.to_json();
      j["volume"] = {{"name", vol.name}, {"dims", vol.dims}};
      write_text_file(stats_path, j.dump(2) + "\n");
      if (!quiet)
        std::printf("cube3 TLM: n=%d, bus %d voxels/cycle at %g MHz: %llu cycles per frame = %.3f ms, %.2f Hz; "
                    "bus utilisation %.1f%%; simulated in %.2f s\nwrote %s\n",
                    r.options.n, r.options.bus_width, r.options.bus_mhz, (unsigned long long)r.stats.frame_cycles,
                    r.stats.frame_seconds * 1e3, r.stats.frame_rate_hz, 100 * r.stats.bus_utilisation,
                    r.wall_seconds, stats_path.c_str());
      return kExitOk;
    }
    if (model != "rtl") throw param_error("--model must be rtl or tlm");
    const std::string base_path = base.empty() ? stem(out) + "_base.png" : base;
    check_writable(out);
    check_writable(base_path);
    if (!vcd.empty()) check_writable(stem(vcd) + ".vcd");
    const Cube3RtlResult r = run_cube3_rtl(vol, p, opt);
    j = r.to_json();
    j["volume"] = {{"name", vol.name}, {"dims", vol.dims}, {"checksum", vol.checksum()}};
    j["params"] = p.to_json();
    j["image"] = out;
    j["base_image"] = base_path;
    int code = kExitOk;
    if (check) {
      const GoldenCheck c = check_against_golden(vol, p, r);
      j["golden_check"] = c.to_json();
      if (!c.exact()) code = kExitMismatch;
    }
    write_image(r.final_image, out);
    write_image(r.base_image, base_path);
    write_text_file(stats_path, j.dump(2) + "\n");
    if (!quiet) {
      const auto& s = r.stats;
      std::printf("cube3 RTL: n=%d, %s CFB, Fast Bus %d voxels/cycle at %g MHz\n", r.options.n,
                  rtl::cube3::to_string(r.options.mapping), r.options.bus_width, r.options.bus_mhz);
      std::printf("frame: %llu cycles = %.3f ms at the bus clock = %.2f Hz; bus utilisation %.1f%%, %.0f bytes\n",
                  (unsigned long long)s.frame_cycles, s.frame_seconds * 1e3, s.frame_rate_hz,
                  100 * s.bus_utilisation, s.bus_bytes);
      std::printf("CFB conflicts x/y/z: %llu/%llu/%llu; RPC %llu pixels (%.2f per active clock); base plane %dx%d\n",
                  (unsigned long long)s.cfb_conflicts[0], (unsigned long long)s.cfb_conflicts[1],
                  (unsigned long long)s.cfb_conflicts[2], (unsigned long long)s.pixels, s.rpc_pixels_per_clock,
                  r.setup.geometry.width(), r.setup.geometry.height());
      std::printf("simulation: %.2f s wall, %.0f cycles per wall second\n", r.wall_seconds, r.sim_cycles_per_second);
      if (check)
        std::printf("vs golden hybrid (bit-accurate): %s\n",
                    j["golden_check"]["bit_exact"].get<bool>() ? "bit-exact" : "MISMATCH");
      std::printf("wrote %s, %s, %s%s%s\n", out.c_str(), base_path.c_str(), stats_path.c_str(),
                  r.vcd_path.empty() ? "" : ", ", r.vcd_path.c_str());
    }
    return code;
  }
};

// Speed: each size in a child process (SystemC elaborates once per process).
struct SpeedCmd {
  std::vector<int> rtl_sizes{64, 128, 256}, tlm_sizes{128, 256, 512};
  double azimuth = 30, elevation = 20;
  std::string json_path;

  static nlohmann::json in_child(const std::function<nlohmann::json()>& fn) {
    int fd[2];
    if (pipe(fd) != 0) throw Error(kExitInternal, "cube3-speed: pipe failed");
    const pid_t pid = fork();
    if (pid < 0) throw Error(kExitInternal, "cube3-speed: fork failed");
    if (pid == 0) {
      close(fd[0]);
      std::string s;
      try {
        s = fn().dump();
      } catch (const std::exception& e) {
        s = nlohmann::json{{"error", e.what()}}.dump();
      }
      const char* p = s.c_str();
      size_t left = s.size();
      while (left > 0) {
        const ssize_t w = write(fd[1], p, left);
        if (w <= 0) break;
        p += w, left -= size_t(w);
      }
      close(fd[1]);
      _exit(0);
    }
    close(fd[1]);
    std::string s;
    char buf[4096];
    for (ssize_t r; (r = read(fd[0], buf, sizeof buf)) > 0;) s.append(buf, size_t(r));
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (s.empty()) throw Error(kExitInternal, "cube3-speed: a child run failed");
    auto j = nlohmann::json::parse(s);
    if (j.contains("error")) throw Error(kExitInternal, "cube3-speed: " + j["error"].get<std::string>());
    return j;
  }

  int run() const {
    vrw::sc::install_report_handler();
    HybridParams p;
    p.render.view.azimuth = azimuth;
    p.render.view.elevation = elevation;
    p.render.view.width = p.render.view.height = 256;
    p.render.tf = TransferFunction::preset("ml");
    p.render.bit_accurate = true;
    nlohmann::json rows = nlohmann::json::array();
    std::printf("model  n    bus vox/cyc  frame cycles  modelled Hz  wall s/frame  cycles/wall s\n");
    for (int n : rtl_sizes) {
      const auto j = in_child([&] {
        Cube3Options o;
        o.n = n;
        const Cube3RtlResult r = run_cube3_rtl(make_marschner_lobb(n), p, o);
        return nlohmann::json{{"model", "rtl"}, {"n", n}, {"bus_width", r.options.bus_width},
                              {"frame_cycles", r.stats.frame_cycles}, {"frame_rate_hz", r.stats.frame_rate_hz},
                              {"wall_seconds", r.wall_seconds}, {"cycles_per_second", r.sim_cycles_per_second}};
      });
      rows.push_back(j);
      std::printf("RTL  %4d  %11d  %12llu  %11.2f  %12.3f  %13.0f\n", n, j["bus_width"].get<int>(),
                  j["frame_cycles"].get<unsigned long long>(), j["frame_rate_hz"].get<double>(),
                  j["wall_seconds"].get<double>(), j["cycles_per_second"].get<double>());
      std::fflush(stdout);
    }
    for (int n : tlm_sizes) {
      const auto j = in_child([&] {
        Cube3Options o;
        o.n = n;
        Volume shape;
        shape.dims = {n, n, n};
        shape.data.assign(size_t(n) * n * n, 0);
        const Cube3TlmResult r = run_cube3_tlm(shape, p, o, false);
        return nlohmann::json{{"model", "tlm"}, {"n", n}, {"bus_width", r.options.bus_width},
                              {"frame_cycles", r.stats.frame_cycles}, {"frame_rate_hz", r.stats.frame_rate_hz},
                              {"wall_seconds", r.wall_seconds},
                              {"cycles_per_second", double(r.stats.frame_cycles) / r.wall_seconds}};
      });
      rows.push_back(j);
      std::printf("TLM  %4d  %11d  %12llu  %11.2f  %12.3f  %13.0f\n", n, j["bus_width"].get<int>(),
                  j["frame_cycles"].get<unsigned long long>(), j["frame_rate_hz"].get<double>(),
                  j["wall_seconds"].get<double>(), j["cycles_per_second"].get<double>());
      std::fflush(stdout);
    }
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
      "and warped on the host. Prints the frame time and rate at the bus clock. The CFB holds n^3 voxels: a volume "
      "whose dims are not n^3 is zero-padded at the high end of each axis (n defaults to the smallest power of two "
      "that holds it); a volume larger than --n is rejected. Parallel projection, one sample per slice. "
      "--table3 prints the paper's Table 3 from simulated cycles. The model is the bit-accurate hybrid datapath; "
      "--bits takes the hybrid widths (voxel, pos, weight, grad, lut_value, lut_grad, depth, tau, color, ks, normal, "
      "accum, warp, warp_weight).");
  cmd->vo.add(*app);
  cmd->ro.add(*app);
  app->add_option("--n", cmd->opt.n, "CFB edge n (power of two, 4..512; default: the smallest that holds the volume)");
  app->add_option("--bus-width", cmd->opt.bus_width, "Fast Bus width in voxels per cycle (default n/16, as Table 3 implies)");
  app->add_option("--bus-mhz", cmd->opt.bus_mhz, "Fast Bus clock in MHz (default: Table 3's for this n: 8, 33 or 125)");
  app->add_option("--mapping", cmd->mapping, "CFB mapping: skewed (k=(x+y+z) mod n) or naive (k=z)")->capture_default_str();
  app->add_option("--ray-buffer-slots", cmd->opt.ray_buffer_slots, "PRP slots in the ray buffers")->capture_default_str();
  app->add_option("--model", cmd->model, "rtl (pin level, image + timing) or tlm (loosely timed, timing only)")
      ->capture_default_str();
  app->add_option("-o,--output", cmd->out, "Final image (.png, .exr)")->capture_default_str();
  app->add_option("--base", cmd->base, "Base-plane image (default: <output>_base.png)");
  app->add_option("--stats", cmd->stats, "Stats JSON (default: <output>.json)");
  app->add_option("--vcd", cmd->vcd, "Write a VCD waveform (open with waveforms/cube3.gtkw)");
  app->add_option("--trace-module", cmd->opt.trace_module, "CFB memory module traced in the VCD")->capture_default_str();
  app->add_option("--trace-lane", cmd->opt.trace_lane, "TRILIN/ABC/shader lane traced in the VCD")->capture_default_str();
  app->add_flag("--check", cmd->check, "Compare with the golden hybrid caster bit for bit (exit 1 on a mismatch)");
  app->add_flag("--table3", cmd->table3, "Print Table 3 (bus clock, dataset, frame rate) from simulated cycles");
  app->add_option("--table3-bus-width", cmd->table3_width, "Table 3 with one fixed bus width for every row");
  app->add_flag("-q,--quiet", cmd->quiet, "No summary");
  out.push_back({app, [cmd] { return cmd->run(); }});

  auto sp = std::make_shared<SpeedCmd>();
  CLI::App* speed = root.add_subcommand(
      "cube3-speed", "Simulation speed of the Cube-3 models: cycles per wall second and wall time per frame "
                     "(Marschner-Lobb, one run per size, each in a child process)");
  speed->add_option("--rtl-sizes", sp->rtl_sizes, "n for the pin-level model")->delimiter(',')->capture_default_str();
  speed->add_option("--tlm-sizes", sp->tlm_sizes, "n for the TLM timing model")->delimiter(',')->capture_default_str();
  speed->add_option("--azimuth", sp->azimuth, "View azimuth")->capture_default_str();
  speed->add_option("--elevation", sp->elevation, "View elevation")->capture_default_str();
  speed->add_option("--json", sp->json_path, "Also write the rows as JSON");
  out.push_back({speed, [sp] { return sp->run(); }});
}

}  // namespace vrw::cli
