#include "app/model_cli.h"

#include <algorithm>
#include <cstdio>

#include "app/options.h"
#include "reference/error.h"
#include "reference/image.h"
#include "testbench/common/child_process.h"

namespace vrw::cli {

void ModelOutputOptions::add(CLI::App& app, const std::string& default_out, const std::string& golden,
                             const std::string& gtkw) {
  out = default_out;
  app.add_option("-o,--output", out,
                 "Final image (.png 8-bit, .exr float); other images beside it as <stem>_<role>.png")
      ->capture_default_str();
  app.add_option("--stats", stats, "Stats JSON (default: <output stem>.json)");
  app.add_option("--vcd", vcd, "Write a VCD waveform to this file (open it with " + gtkw + ")");
  app.add_flag("--check", check, "Compare with the " + golden + " bit for bit (exit 1 on a mismatch)");
  app.add_option("--repeat", repeat,
                 "Simulate the frame N times (the extra runs in child processes) and report the median wall time")
      ->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "No summary");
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
}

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
  for (const auto& im : r.images) write_image(im.image, o.image_path(im.role));
  write_text_file(o.stats_path(), j.dump(2) + "\n");
  if (!o.quiet) {
    print_model_run(r, stdout);
    std::string w;
    for (const auto& im : r.images) w += o.image_path(im.role) + ", ";
    std::printf("wrote %s%s%s%s\n", w.c_str(), o.stats_path().c_str(), r.vcd.empty() ? "" : ", ", r.vcd.c_str());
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
