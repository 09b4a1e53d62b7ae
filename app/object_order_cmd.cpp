// vrw object-order: render with the golden object-order caster (VIRIM,
// Heidelberg ray-tracing model), optionally against its float path, a sweep of
// weight-memory widths, or the image-order caster in a comparable model.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/object_order_params.h"
#include "app/options.h"
#include "app/registry.h"
#include "reference/error.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/object_order/object_order.h"

namespace vrw::cli {

namespace {

using nlohmann::json;

double psnr_json(double p) { return std::isfinite(p) ? p : 999.0; }  // JSON has no infinity

// "name=bits,..." over ObjectOrderFixedConfig fields.
void apply_oo_bits(oo::ObjectOrderFixedConfig& cfg, const std::string& spec) {
  apply_named_bits(
      spec,
      [&](const std::string& name) -> int* {
        return name == "voxel"          ? &cfg.voxel_bits
               : name == "pos"          ? &cfg.pos_frac_bits
               : name == "weight"       ? &cfg.weight_frac_bits
               : name == "weight_width" ? &cfg.weight_bits
               : name == "density"      ? &cfg.density_bits
               : name == "grad"         ? &cfg.grad_bits
               : name == "lut_value"    ? &cfg.lut_value_bits
               : name == "alpha"        ? &cfg.alpha_bits
               : name == "color"        ? &cfg.color_bits
               : name == "ks"           ? &cfg.ks_bits
               : name == "normal"       ? &cfg.normal_bits
               : name == "accum"        ? &cfg.accum_bits
               : name == "light"        ? &cfg.light_frac_bits
                                        : nullptr;
      },
      "width");
  // A narrower density also narrows the gradient and LUT index unless given.
  if (spec.find("grad=") == std::string::npos) cfg.grad_bits = std::min(cfg.grad_bits, cfg.density_bits);
  if (spec.find("lut_value=") == std::string::npos) cfg.lut_value_bits = std::min(cfg.lut_value_bits, cfg.density_bits);
  cfg.validate();
}

struct State {
  VolumeOptions vo;
  RenderOptions ro;
  std::string out = "object_order.png", exr, stats_path, filter = "trilinear", shading = "heidelberg", cube = "cells",
              zgrad = "central", bits, density, sweep;
  double light_angle = 45;
  std::vector<double> intensity;
  bool light_right = false, vs_float = false, vs_image_order = false, quiet = false;
  int repeat = 1;
  int weight_bits = 0, planes = 16;
  CLI::App* app = nullptr;
};

oo::ObjectOrderParams build(const State& s, const Volume& vol) {
  const RenderParams rp = s.ro.build(vol);
  oo::ObjectOrderParams p = object_order_params(rp, s.filter, s.shading, s.cube, s.zgrad, s.light_angle, s.light_right);
  p.bit_accurate = rp.bit_accurate || !s.bits.empty() || s.weight_bits > 0;
  if (!s.intensity.empty()) {
    if (s.intensity.size() != 2) throw param_error("--light-intensity takes two values i0,i1");
    p.light_intensity[0] = s.intensity[0];
    p.light_intensity[1] = s.intensity[1];
  }
  p.planes_per_task = s.planes;
  if (!s.density.empty()) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& pt : parse_point_list(s.density, 2, "--density")) {
      if (pt[0] < vol.window_lo || pt[0] > vol.window_hi)
        throw param_error("--density: point at " + std::to_string(pt[0]) + " is outside the data range [" +
                          std::to_string(vol.window_lo) + ", " + std::to_string(vol.window_hi) + "]");
      pts.emplace_back(vol.normalize(pt[0]), pt[1]);
    }
    p.density = PiecewiseLinear(pts, "--density");
  }
  if (!s.bits.empty()) apply_oo_bits(p.fixed, s.bits);
  if (s.weight_bits > 0) {
    p.fixed.weight_frac_bits = s.weight_bits;
  }
  p.validate();
  return p;
}

std::vector<int> parse_int_list(const std::string& s, const char* what) {
  std::vector<int> v;
  std::stringstream ss(s);
  for (std::string n; std::getline(ss, n, ',');) {
    try {
      size_t pos;
      v.push_back(std::stoi(n, &pos));
      if (pos != n.size()) throw 0;
    } catch (...) {
      throw param_error(std::string(what) + ": '" + n + "' is not an integer");
    }
  }
  if (v.empty()) throw param_error(std::string(what) + ": empty list");
  return v;
}

int run(const State& s) {
  const Volume vol = s.vo.load();
  oo::ObjectOrderParams p = build(s, vol);
  p.progress = !s.quiet;
  std::string stats_path = s.stats_path.empty() ? path_stem(s.out) + ".json" : s.stats_path;
  check_writable(s.out);
  check_writable(stats_path);
  if (!s.exr.empty()) check_writable(s.exr);
  const std::vector<int> sweep = s.sweep.empty() ? std::vector<int>{} : parse_int_list(s.sweep, "--sweep-weight-bits");
  check_repeat(s.repeat);
  oo::ObjectOrderStats st;
  const Image img = oo::render_object_order(vol, p, &st);
  std::vector<double> times;
  st.render.seconds = repeat_median(
      s.repeat, st.render.seconds,
      [&] {
        oo::ObjectOrderParams q = p;
        q.progress = false;
        oo::ObjectOrderStats again;
        oo::render_object_order(vol, q, &again);
        return again.render.seconds;
      },
      times);
  json j = {
      {"caster", "object-order"},
      {"volume", {{"name", vol.name}, {"dims", vol.dims}, {"spacing", vol.spacing}, {"checksum", vol.checksum()}}},
      {"params", p.to_json()},
      {"stats", st.to_json()},
      {"image", s.out},
      {"repeat", s.repeat},
      {"seconds_all", times}};
  std::unique_ptr<Image> ref;
  auto float_ref = [&]() -> const Image& {
    if (!ref) {
      oo::ObjectOrderParams pf = p;
      pf.bit_accurate = false;
      pf.progress = false;
      ref = std::make_unique<Image>(oo::render_object_order(vol, pf, nullptr));
    }
    return *ref;
  };
  if (s.vs_float && p.bit_accurate) {
    const CompareResult c = compare_images(img, float_ref());
    j["vs_float"] = {
        {"psnr_db", psnr_json(c.psnr)}, {"max_error", c.max_error}, {"differing_pixels", c.differing_pixels}};
  }
  if (!sweep.empty()) {
    json rows = json::array();
    for (int b : sweep) {
      oo::ObjectOrderParams q = p;
      q.bit_accurate = true;
      q.progress = false;
      q.fixed.weight_frac_bits = b;
      q.validate();
      const CompareResult c = compare_images(oo::render_object_order(vol, q, nullptr), float_ref());
      rows.push_back({{"weight_frac_bits", b}, {"psnr_db", psnr_json(c.psnr)}, {"max_error", c.max_error}});
      if (!s.quiet)
        std::printf("weight fraction bits %2d: PSNR vs float %.2f dB, max error %.4f\n", b, c.psnr, c.max_error);
    }
    j["weight_sweep"] = rows;
  }
  if (s.vs_image_order) {
    // The comparable image-order render: same volume, view, TF and step, no
    // shading (emission-absorption); meaningful with --shading none --data-cube centres.
    RenderParams rp = s.ro.build(vol);
    rp.shading = false;
    rp.bit_accurate = false;
    rp.progress = false;
    const Image io = render_image_order(vol, rp, nullptr);
    const CompareResult c = compare_images(img, io);
    j["vs_image_order"] = {{"psnr_db", psnr_json(c.psnr)},
                           {"max_error", c.max_error},
                           {"comparable", p.shading == oo::ShadingModel::kNone && p.cube == oo::DataCube::kCentres}};
  }
  write_image(img, s.out);
  if (!s.exr.empty()) write_image(img, s.exr);
  write_text_file(stats_path, j.dump(2) + "\n");
  if (!s.quiet) {
    std::printf(
        "object-order %s (%s, %s): %dx%d x %d slices, %lld locations, %lld touching the data, %lld shaded in %.3f s "
        "(%.1f M locations/s)\n",
        p.bit_accurate ? "bit-accurate" : "float", oo::to_string(p.shading), oo::to_string(p.filter), img.width,
        img.height, st.slices, st.locations, st.render.samples, st.shaded, st.render.seconds,
        st.render.seconds > 0 ? st.locations / st.render.seconds / 1e6 : 0.0);
    if (j.contains("vs_float"))
      std::printf("bit-accurate vs float: PSNR %.2f dB\n", j["vs_float"]["psnr_db"].get<double>());
    if (j.contains("vs_image_order"))
      std::printf("vs image-order (unshaded): PSNR %.2f dB\n", j["vs_image_order"]["psnr_db"].get<double>());
    std::printf("wrote %s%s%s and %s\n", s.out.c_str(), s.exr.empty() ? "" : ", ", s.exr.c_str(), stats_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void register_object_order(CLI::App& root, std::vector<Command>& out) {
  auto s = std::make_shared<State>();
  auto* app = root.add_subcommand("object-order",
                                  "Render with the golden object-order caster (VIRIM: resampling into view-aligned "
                                  "slices, Sobel gradients, Heidelberg ray-tracing model)");
  s->app = app;
  s->vo.add(*app);
  s->ro.add(*app);
  // Image-order options that have no meaning here.
  for (const char* name : {"--gradient", "--projection", "--light", "--depth-cue", "--xray-gain", "--opaque-threshold",
                           "--bits", "--gradient-opacity", "--gradient-max"})
    app->remove_option(app->get_option(name));
  app->add_option("-o,--output", s->out, "Output image (.png 8-bit, .exr float)")->capture_default_str();
  app->add_option("--exr", s->exr, "Also write the float image as EXR");
  app->add_option("--stats", s->stats_path, "Stats JSON (default: output name with .json)");
  app->add_option("--filter", s->filter, "Weight-memory filter: trilinear or sinc (Lanczos-1)")->capture_default_str();
  app->add_option("--shading", s->shading, "heidelberg (shadows), phong (no shadows) or none (emission-absorption)")
      ->capture_default_str();
  app->add_option("--data-cube", s->cube,
                  "cells (VIRIM: zero beyond the outer voxels, interpolated) or centres (clip to the voxel centres, "
                  "as image order)")
      ->capture_default_str();
  app->add_option("--z-gradient", s->zgrad, "Along-ray gradient in the DSP: central or none")->capture_default_str();
  app->add_option("--light-angle", s->light_angle, "Angle of the second light to the view, degrees")
      ->capture_default_str();
  app->add_flag("--light-right", s->light_right, "Second light from the right (default left)");
  app->add_option("--light-intensity", s->intensity, "Intensities of the two lights i0,i1 (default 0.7,0.5)")
      ->delimiter(',');
  app->add_option("--density", s->density, "Density LUT points value:density,... (value native, density 0..1)");
  app->add_option("--weight-bits", s->weight_bits, "Weight-memory address bits per axis (implies --bit-accurate)");
  app->add_option("--bits", s->bits,
                  "Datapath widths name=bits,... (voxel, pos, weight, weight_width, density, grad, lut_value, alpha, "
                  "color, ks, normal, accum, light); implies --bit-accurate");
  app->add_option("--planes-per-task", s->planes, "Scanline planes per thread task")->capture_default_str();
  app->add_flag("--vs-float", s->vs_float, "Bit-accurate: also render the float path and report PSNR");
  app->add_option("--sweep-weight-bits", s->sweep,
                  "Weight fraction bits to sweep, e.g. 4,5,6,8: PSNR of each vs float");
  app->add_flag("--vs-image-order", s->vs_image_order, "Also render the image-order caster unshaded and report PSNR");
  app->add_flag("-q,--quiet", s->quiet, "No progress or summary");
  app->add_option("--repeat", s->repeat, "Render N times and report the median time (benchmarking)");
  out.push_back({app, [s]() { return run(*s); }});
}

VRW_REGISTER_COMMANDS(30, register_object_order)

}  // namespace vrw::cli
