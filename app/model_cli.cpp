#include "app/model_cli.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "app/options.h"
#include "reference/error.h"
#include "reference/image.h"
#include "reference/progress.h"
#include "testbench/common/child_process.h"
#include "testbench/common/sc_support.h"

namespace vrw::cli {

void ModelOutputOptions::add(CLI::App& app, const std::string& default_out, const std::string& golden,
                             const std::string& gtkw) {
  out = default_out;
  app.add_option("-o,--output", out,
                 "Final image (.png 8-bit, .exr float); other images beside it as <stem>_<role>.png")
      ->capture_default_str();
  app.add_option("--stats", stats, "Stats JSON (default: <output stem>.json)");
  app.add_option("--vcd", vcd, "Write a VCD waveform to this file (open it with " + gtkw + ")");
  app.add_option("--trace-from", trace_from, "With --vcd: keep the waveform from this clock cycle on");
  app.add_option("--trace-cycles", trace_cycles, "With --vcd: keep this many clock cycles of waveform");
  app.add_flag("--fst", fst, "With --vcd: write GTKWave's compressed FST (<stem>.fst, through vcd2fst) instead");
  app.add_flag("--check", check, "Compare with the " + golden + " bit for bit (exit 1 on a mismatch)");
  app.add_option("--repeat", repeat,
                 "Simulate the frame N times (the extra runs in child processes) and report the median wall time")
      ->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "No summary or progress")->each([](const std::string&) {
    set_progress_enabled(false);  // the simulation's progress has no options of its own
  });
}

std::string ModelOutputOptions::stats_path() const { return stats.empty() ? path_stem(out) + ".json" : stats; }

std::string ModelOutputOptions::image_path(const std::string& role) const {
  return role == "image" ? out : path_stem(out) + "_" + role + ".png";
}

std::string ModelOutputOptions::vcd_stem() const { return vcd.empty() ? "" : path_stem(vcd); }

void ModelOutputOptions::check_writable_outputs(const std::vector<std::string>& roles) const {
  if (repeat < 1 || repeat > 100)
    throw param_error("--repeat " + std::to_string(repeat) + " must be between 1 and 100");
  for (const auto& r : roles) check_writable(image_path(r));
  check_writable(stats_path());
  if (!vcd.empty()) check_writable(vcd_stem() + ".vcd");
  if (trace_from >= 0 || trace_cycles >= 0) {
    if (vcd.empty()) throw param_error("--trace-from/--trace-cycles need --vcd (the waveform to write)");
    if (trace_from < -1 || trace_cycles == 0 || trace_cycles < -1)
      throw param_error("--trace-from must be >= 0 and --trace-cycles > 0");
    sc::set_trace_window(uint64_t(std::max<int64_t>(trace_from, 0)),
                         trace_cycles > 0 ? uint64_t(trace_cycles) : 0);  // 0: to the end
  }
  if (fst) {
    if (vcd.empty()) throw param_error("--fst needs --vcd (the waveform to write)");
    if (std::system("command -v vcd2fst >/dev/null 2>&1") != 0)
      throw param_error("--fst needs vcd2fst, which comes with GTKWave (apt-get install gtkwave)");
    check_writable(vcd_stem() + ".fst");
  }
}

namespace {
// The finished VCD as FST: converted beside it under a temporary name, renamed, VCD removed.
std::string to_fst(const std::string& vcd, const std::string& stem) {
  const std::string tmp = stem + ".fst.partial-" + std::to_string(getpid()), fst = stem + ".fst";
  const std::string cmd = "vcd2fst -v '" + vcd + "' -f '" + tmp + "' >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0 || std::rename(tmp.c_str(), fst.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw output_error(fst, "vcd2fst could not convert " + vcd);
  }
  std::remove(vcd.c_str());
  return fst;
}
uint64_t file_bytes(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? uint64_t(st.st_size) : 0;
}
}  // namespace

void repeat_frames(bench::ModelRun& r, int repeat, const std::function<double()>& frame_wall_seconds) {
  std::vector<double> all{r.simulation.wall_seconds};
  for (int i = 1; i < repeat; ++i)
    all.push_back(bench::run_in_child("--repeat", [&] { return nlohmann::json(frame_wall_seconds()); }).get<double>());
  r.simulation.wall_seconds_all = all;
  std::sort(all.begin(), all.end());
  r.simulation.wall_seconds = all[all.size() / 2];
  if (r.simulation.wall_seconds > 0)
    r.simulation.cycles_per_wall_second = double(r.frame.frame_cycles) / r.simulation.wall_seconds;
}

int finish(const bench::ModelRun& r, const ModelOutputOptions& o) {
  nlohmann::json j = r;
  nlohmann::json files = nlohmann::json::object();
  for (const auto& im : r.images) files[im.role] = o.image_path(im.role);
  j["files"] = files;
  std::string wave = r.vcd;
  if (!wave.empty()) {
    if (o.fst) wave = to_fst(wave, o.vcd_stem());
    // How big the dump is: a 256^3 RTL frame writes gigabytes of VCD; FST is a tenth or less.
    j["waveform"] = {{"path", wave}, {"format", o.fst ? "fst" : "vcd"}, {"bytes", file_bytes(wave)}};
  }
  for (const auto& im : r.images) write_image(im.image, o.image_path(im.role));
  write_text_file(o.stats_path(), j.dump(2) + "\n");
  if (!o.quiet) {
    print_model_run(r, stdout);
    std::string w;
    for (const auto& im : r.images) w += o.image_path(im.role) + ", ";
    std::printf("wrote %s%s", w.c_str(), o.stats_path().c_str());
    if (!wave.empty()) std::printf(", %s (%.1f MB)", wave.c_str(), double(file_bytes(wave)) / 1e6);
    std::printf("\n");
  }
  return r.golden && !r.golden->exact() ? kExitMismatch : kExitOk;
}

namespace {
// "busy_cycles 65536, utilisation 0.993": the block's scalar numbers, in its struct's order.
std::string scalars(const nlohmann::json& j) {
  std::string s;
  char b[96];
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_number_integer() || it->is_number_unsigned()) {
      std::snprintf(b, sizeof b, "%s %lld", it.key().c_str(), it->get<long long>());
    } else if (it->is_number_float()) {
      std::snprintf(b, sizeof b, "%s %.4g", it.key().c_str(), it->get<double>());
    } else {
      continue;
    }
    s += (s.empty() ? "" : ", ") + std::string(b);
  }
  return s;
}
}  // namespace

void print_model_run(const bench::ModelRun& r, std::FILE* f) {
  const auto& t = r.frame;
  std::fprintf(f, "%s: frame %llu cycles at %g MHz = %.3f ms = %.2f Hz\n", r.model.c_str(),
               (unsigned long long)t.frame_cycles, t.clock_mhz, t.frame_seconds * 1e3, t.frame_rate_hz);
  if (!r.bottleneck.empty()) std::fprintf(f, "  bottleneck: %s\n", r.bottleneck.c_str());
  for (auto it = r.blocks.begin(); it != r.blocks.end(); ++it) {
    const std::string s = it->is_object() ? scalars(*it) : "";
    if (!s.empty()) std::fprintf(f, "  %s: %s\n", it.key().c_str(), s.c_str());
  }
  const auto& sim = r.simulation;
  std::fprintf(f, "  simulation: %.3f s wall, %.0f frame cycles per wall second\n", sim.wall_seconds,
               sim.cycles_per_wall_second);
  if (r.golden) std::fprintf(f, "  %s\n", r.golden->summary().c_str());
}

}  // namespace vrw::cli
