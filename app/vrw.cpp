// vrw: the volume-rendering workbench's one command-line program.
//   vrw render  [volume] [options]   render with a golden caster
//   vrw compare A B                  PSNR, max error, differing pixels
//   vrw info    [volume] [--json]    dims, type, spacing, value range, histogram, default TF
//   vrw widths  [volume] [options]   what each datapath width costs (PSNR vs float)
// Exit codes: 0 ok, 1 images differ, 2 bad command line or parameter,
// 3 bad input file, 4 output not writable, 5 internal error.
#include <malloc.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "app/options.h"
#include "app/registry.h"
#include "reference/error.h"
#include "reference/histogram.h"
#include "reference/image.h"
#include "reference/image_order.h"

using namespace vrw;
using nlohmann::json;

namespace {

json volume_json(const Volume& v) {
  return {{"name", v.name},
          {"dims", v.dims},
          {"spacing", v.spacing},
          {"source_type", to_string(v.source_type)},
          {"window", {v.window_lo, v.window_hi}},
          {"checksum", v.checksum()},
          {"bytes", v.data.size() * sizeof(uint16_t)}};
}

double psnr_json(double p) { return std::isfinite(p) ? p : 999.0; }  // JSON has no infinity

int cmd_render(const cli::VolumeOptions& vo, const cli::RenderOptions& ro, const std::string& out,
               const std::string& exr, std::string stats_path, bool vs_float, bool quiet, int repeat) {
  cli::check_repeat(repeat);
  const Volume vol = vo.load();
  RenderParams p = ro.build(vol);
  p.progress = !quiet;
  if (stats_path.empty()) stats_path = cli::path_stem(out) + ".json";
  check_writable(out);
  check_writable(stats_path);
  if (!exr.empty()) check_writable(exr);
  p.gradient_cache = repeat > 1;  // it pays from the second frame on (render_params.h)
  RenderStats st;
  VolumeAccel accel;  // kept across --repeat frames, as an interactive viewer would
  Image img = render_image_order(vol, p, &st, &accel);
  // Repeat-and-median timing for benchmarks: the image is the same each time.
  std::vector<double> times;
  p.progress = false;
  st.seconds = cli::repeat_median(
      repeat, st.seconds,
      [&] {
        RenderStats again;
        img = Image();  // release the previous frame first: its memory is the next frame's
        img = render_image_order(vol, p, &again, &accel);
        return again.seconds;
      },
      times);
  json j = {{"caster", "image-order"},
            {"volume", volume_json(vol)},
            {"params", p.to_json()},
            {"stats", st.to_json()},
            {"image", out},
            {"repeat", repeat},
            {"seconds_all", times}};
  if (vs_float && p.bit_accurate) {
    RenderParams pf = p;
    pf.bit_accurate = false;
    const Image ref = render_image_order(vol, pf, nullptr);
    const CompareResult c = compare_images(img, ref);
    j["vs_float"] = {
        {"psnr_db", psnr_json(c.psnr)}, {"max_error", c.max_error}, {"differing_pixels", c.differing_pixels}};
  }
  write_image(img, out);
  if (!exr.empty()) write_image(img, exr);
  write_text_file(stats_path, j.dump(2) + "\n");
  if (!quiet) {
    std::printf("image-order %s: %dx%d, %lld rays, %lld samples in %.3f s (%.1f Msamples/s)\n",
                p.bit_accurate ? "bit-accurate" : "float", img.width, img.height, st.rays, st.samples, st.seconds,
                st.samples_per_second() / 1e6);
    if (j.contains("vs_float"))
      std::printf("bit-accurate vs float: PSNR %.2f dB\n", j["vs_float"]["psnr_db"].get<double>());
    std::printf("wrote %s%s%s and %s\n", out.c_str(), exr.empty() ? "" : ", ", exr.c_str(), stats_path.c_str());
  }
  return kExitOk;
}

int cmd_compare(const std::string& a, const std::string& b, double threshold, double min_psnr, bool as_json) {
  const Image A = read_image(a), B = read_image(b);
  CompareResult c;
  try {
    c = compare_images(A, B, threshold);
  } catch (const Error& e) {
    throw Error(kExitInput, a + " vs " + b + ": " + e.what());
  }
  const bool same = min_psnr > 0 ? c.psnr >= min_psnr : c.differing_pixels == 0;
  if (as_json) {
    std::cout << json{{"psnr_db", psnr_json(c.psnr)}, {"max_error", c.max_error},
                      {"mean_error", c.mean_error},   {"differing_pixels", c.differing_pixels},
                      {"pixels", c.pixels},           {"match", same}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("PSNR %s dB, max error %.6g, %lld of %lld pixels differ (threshold %g): %s\n",
                std::isfinite(c.psnr) ? std::to_string(c.psnr).c_str() : "inf", c.max_error, c.differing_pixels,
                c.pixels, threshold, same ? "match" : "MISMATCH");
  }
  return same ? kExitOk : kExitMismatch;
}

int cmd_info(const cli::VolumeOptions& vo, bool as_json) {
  const Volume v = vo.load();
  const ValueHistogram h(v);
  const TransferFunction tf = cli::transfer_function_for(v, "");
  if (as_json) {
    json j = volume_json(v);
    j["datapath_min"] = h.min();
    j["datapath_max"] = h.max();
    j["values"] = h.to_json();
    j["default_tf"] = tf.to_json();
    j["orientation"] = v.orientation;  // the file's own fields, reported and not applied
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const auto ext = v.extent();
  std::printf("%s\n  %d x %d x %d %s, spacing %g x %g x %g (extent %g x %g x %g), %.1f MiB as 16-bit voxels\n",
              v.name.c_str(), v.dims[0], v.dims[1], v.dims[2], to_string(v.source_type), v.spacing[0], v.spacing[1],
              v.spacing[2], ext[0], ext[1], ext[2], double(v.data.size() * 2) / (1 << 20));
  std::printf("  orientation: world x, y, z are the voxel axes i, j, k; views look along -z with +y up by default\n");
  if (!v.orientation.empty())
    std::printf(
        "  file orientation: %s\n    not applied (their lengths are the spacing); for LPS data "
        "--view-up 0,0,1 shows the front, superior up\n",
        v.orientation.c_str());
  std::printf("  values: %g .. %g (window %g .. %g maps to the datapath 0 .. 65535)\n", h.native(h.min()),
              h.native(h.max()), v.window_lo, v.window_hi);
  std::printf("  percentiles:");
  for (int p : {1, 5, 25, 50, 75, 95, 99}) std::printf(" %d%%=%g", p, h.native(h.percentile(p / 100.0)));
  std::printf("\n  histogram (%d bins over the values, log scale):\n", 16);
  const auto counts = h.binned(16);
  const double span = double(h.max()) - double(h.min()) + 1;
  const double top = std::log1p(double(*std::max_element(counts.begin(), counts.end())));
  for (size_t b = 0; b < counts.size(); ++b) {
    const double lo = h.native(h.min() + span * double(b) / 16), hi = h.native(h.min() + span * double(b + 1) / 16);
    const int bar = top > 0 ? int(std::lround(40 * std::log1p(double(counts[b])) / top)) : 0;
    std::printf("  %10.4g .. %-10.4g %6.2f%% %s\n", lo, hi, 100.0 * double(counts[b]) / double(h.total()),
                std::string(size_t(bar), '#').c_str());
  }
  const auto& op = tf.opacity.points();
  std::printf("  background/material threshold (Otsu): %g\n", h.native(h.otsu()));
  std::printf(
      "  default transfer function (auto): opacity 0 up to %g, rising to %g at %g (--json prints it;\n"
      "    save its \"default_tf\" as a file and pass it with --tf to edit it)\n",
      v.window_lo + op.front().first * (v.window_hi - v.window_lo), op.back().second,
      v.window_lo + op.back().first * (v.window_hi - v.window_lo));
  std::printf("  checksum %016llx\n", static_cast<unsigned long long>(v.checksum()));
  return kExitOk;
}

int cmd_widths(const cli::VolumeOptions& vo, const cli::RenderOptions& ro) {
  const Volume vol = vo.load();
  RenderParams p = ro.build(vol);
  p.bit_accurate = false;
  const Image ref = render_image_order(vol, p, nullptr);
  p.bit_accurate = true;
  const FixedPointConfig base = p.fixed;
  auto run = [&](const FixedPointConfig& cfg) {
    RenderParams q = p;
    q.fixed = cfg;
    return compare_images(render_image_order(vol, q, nullptr), ref).psnr;
  };
  json rows = json::array();
  std::printf("%-14s %5s %10s\n", "width", "bits", "PSNR dB");
  const double d = run(base);
  std::printf("%-14s %5s %10.2f\n", "defaults", "-", d);
  rows.push_back({{"width", "defaults"}, {"psnr_db", psnr_json(d)}});
  struct Sweep {
    const char* name;
    int FixedPointConfig::*field;
    std::vector<int> bits;
  };
  const Sweep sweeps[] = {{"voxel", &FixedPointConfig::voxel_bits, {8, 10, 12, 16}},
                          {"weight", &FixedPointConfig::weight_bits, {4, 6, 8, 12}},
                          {"lut_value", &FixedPointConfig::lut_value_bits, {6, 8, 10, 12}},
                          {"alpha", &FixedPointConfig::alpha_bits, {8, 10, 12, 16}},
                          {"color", &FixedPointConfig::color_bits, {6, 8, 12}},
                          {"normal", &FixedPointConfig::normal_bits, {6, 8, 12, 16}},
                          {"accum", &FixedPointConfig::accum_bits, {12, 16, 20, 24}}};
  for (const auto& s : sweeps)
    for (int b : s.bits) {
      FixedPointConfig cfg = base;
      cfg.*(s.field) = b;
      cfg.grad_bits = std::min(cfg.grad_bits, cfg.voxel_bits + 2);
      cfg.lut_value_bits = std::min(cfg.lut_value_bits, cfg.voxel_bits);
      cfg.accum_bits = std::max({cfg.accum_bits, cfg.alpha_bits, cfg.color_bits, cfg.ks_bits});
      try {
        cfg.validate();
      } catch (const Error&) {
        continue;
      }
      const double v = run(cfg);
      std::printf("%-14s %5d %10.2f\n", s.name, b, v);
      rows.push_back({{"width", s.name}, {"bits", b}, {"psnr_db", psnr_json(v)}});
    }
  std::cout << json{{"volume", vol.name}, {"rows", rows}}.dump() << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // Keep freed memory mapped, as a viewer keeps its buffers: by default glibc gives a large block
  // (a frame's image: 4 MiB at 512^2, 16 MiB at 1024^2) back to the kernel when it is freed, and
  // the next frame faults it in again, 4 KiB at a time (4096 faults, 40-45 ms of a 1024^2 frame
  // on a 2-core VM, in its serial zeroing). Blocks up to 32 MiB (glibc's largest threshold)
  // now come from the heap, which is never trimmed; larger ones are still mapped on their own.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  CLI::App app{
      "vrw - volume-rendering workbench: golden ray casters and hardware models.\n"
      "Start with:  vrw render                     (Marschner-Lobb 64^3 -> render.png, render.json)\n"
      "             vrw render data.nhdr -o a.png --azimuth 30 --elevation 20\n"
      "             vrw compare a.png b.png\n"
      "Exit codes: 0 ok, 1 images differ, 2 bad command line, 3 bad input file, 4 cannot write output, 5 internal."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every subcommand");

  cli::VolumeOptions vo;
  cli::RenderOptions ro;
  std::string out = "render.png", exr, stats_path;
  bool vs_float = false, quiet = false;
  int repeat = 1;
  auto* render = app.add_subcommand("render", "Render a volume with the golden image-order caster");
  vo.add(*render);
  ro.add(*render);
  render->add_option("-o,--output", out, "Output image (.png 8-bit, .exr float)")->capture_default_str();
  render->add_option("--exr", exr, "Also write the float image as EXR");
  render->add_option("--stats", stats_path, "Stats JSON (default: output name with .json)");
  render->add_flag("--vs-float", vs_float, "Bit-accurate: also render the float path and report PSNR");
  render->add_flag("-q,--quiet", quiet, "No progress or summary");
  render->add_option("--repeat", repeat, "Render N times and report the median time (benchmarking)");

  std::string ca, cb;
  double threshold = 0, min_psnr = 0;
  bool as_json = false;
  auto* compare = app.add_subcommand("compare", "Compare two images (PSNR, max error, differing pixels)");
  compare->add_option("a", ca, "First image")->required();
  compare->add_option("b", cb, "Second image")->required();
  compare->add_option("--threshold", threshold, "A pixel differs when a channel differs by more than this (0..1)");
  compare->add_option("--min-psnr", min_psnr, "Pass when PSNR >= this (dB) instead of requiring no differing pixels");
  compare->add_flag("--json", as_json, "Print JSON");

  cli::VolumeOptions vi;
  bool info_json = false;
  auto* info = app.add_subcommand(
      "info", "Describe a volume: dims, type, spacing, value range, percentiles, histogram, default TF, checksum");
  vi.add(*info);
  info->add_flag("--json", info_json, "Print JSON (the histogram and the default transfer function included)");

  cli::VolumeOptions vw;
  cli::RenderOptions rw;
  auto* widths = app.add_subcommand("widths", "Sweep the bit-accurate datapath widths: PSNR of each against float");
  vw.add(*widths);
  rw.add(*widths);

  std::vector<cli::Command> more;
  cli::add_registered_commands(app, more);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "vrw: %s (see vrw --help)\n", e.what());
    return kExitUsage;
  }
  try {
    if (*render) return cmd_render(vo, ro, out, exr, stats_path, vs_float, quiet, repeat);
    if (*compare) return cmd_compare(ca, cb, threshold, min_psnr, as_json);
    if (*info) return cmd_info(vi, info_json);
    if (*widths) return cmd_widths(vw, rw);
    for (auto& c : more)
      if (*c.app) return c.run();
  } catch (const Error& e) {
    std::fprintf(stderr, "vrw: %s\n", e.what());
    return e.code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "vrw: out of memory\n");
    return kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vrw: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitUsage;
}
