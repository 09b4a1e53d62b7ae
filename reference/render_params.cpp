#include "reference/render_params.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "reference/error.h"

namespace vrw {

GradientMode gradient_mode_from_string(const std::string& s) {
  if (s == "fast" || s == "1") return GradientMode::kFast;
  if (s == "central4" || s == "4") return GradientMode::kCentral4;
  if (s == "stencil7" || s == "7") return GradientMode::kStencil7;
  throw param_error("unknown gradient mode '" + s + "' (use fast, central4 or stencil7)");
}

Projection projection_from_string(const std::string& s) {
  if (s == "composite") return Projection::kComposite;
  if (s == "mip") return Projection::kMip;
  if (s == "first-opaque") return Projection::kFirstOpaque;
  if (s == "last-opaque") return Projection::kLastOpaque;
  if (s == "weighted-sum" || s == "xray") return Projection::kWeightedSum;
  throw param_error("unknown projection '" + s + "' (use composite, mip, first-opaque, last-opaque or weighted-sum)");
}

const char* to_string(GradientMode m) {
  switch (m) {
    case GradientMode::kFast:
      return "fast";
    case GradientMode::kCentral4:
      return "central4";
    case GradientMode::kStencil7:
      return "stencil7";
  }
  return "?";
}

const char* to_string(Projection p) {
  switch (p) {
    case Projection::kComposite:
      return "composite";
    case Projection::kMip:
      return "mip";
    case Projection::kFirstOpaque:
      return "first-opaque";
    case Projection::kLastOpaque:
      return "last-opaque";
    case Projection::kWeightedSum:
      return "weighted-sum";
  }
  return "?";
}

int gradient_accesses(GradientMode m) {
  switch (m) {
    case GradientMode::kFast:
      return 1;
    case GradientMode::kCentral4:
      return 4;
    case GradientMode::kStencil7:
      return 7;
  }
  return 0;
}

void FixedPointConfig::validate() const {
  auto range = [](const char* name, int v, int lo, int hi) {
    if (v < lo || v > hi)
      throw param_error(std::string(name) + " is " + std::to_string(v) + ", must be in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  };
  range("voxel_bits", voxel_bits, 4, 16);
  range("pos_frac_bits", pos_frac_bits, 4, 24);
  range("weight_bits", weight_bits, 1, pos_frac_bits);
  range("grad_bits", grad_bits, 6, voxel_bits + 2);
  range("lut_value_bits", lut_value_bits, 1, std::min(12, voxel_bits));
  range("lut_grad_bits", lut_grad_bits, 1, 10);
  range("alpha_bits", alpha_bits, 2, 16);
  range("color_bits", color_bits, 2, 16);
  range("ks_bits", ks_bits, 2, 16);
  range("normal_bits", normal_bits, 4, 16);
  range("accum_bits", accum_bits, std::max({alpha_bits, color_bits, ks_bits}), 24);
}

nlohmann::json FixedPointConfig::to_json() const {
  return {{"voxel_bits", voxel_bits},   {"pos_frac_bits", pos_frac_bits},   {"weight_bits", weight_bits},
          {"grad_bits", grad_bits},     {"lut_value_bits", lut_value_bits}, {"lut_grad_bits", lut_grad_bits},
          {"alpha_bits", alpha_bits},   {"color_bits", color_bits},         {"ks_bits", ks_bits},
          {"normal_bits", normal_bits}, {"accum_bits", accum_bits}};
}

void RenderParams::validate() const {
  view.validate();
  if (!std::isfinite(step) || step < 1e-3 || step > 1000) {
    char b[96];
    std::snprintf(b, sizeof b, "step %g must be between 0.001 and 1000 voxels", step);
    throw param_error(b);
  }
  if (lights.size() > 4) throw param_error("at most four lights are supported");
  for (const auto& l : lights)
    if (!std::isfinite(l.position.x) || !std::isfinite(l.position.y) || !std::isfinite(l.position.z) ||
        !std::isfinite(l.intensity) || l.intensity < 0 || l.intensity > 4)
      throw param_error("light position must be finite and intensity in [0, 4]");
  auto unit = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0 || v > 1) throw param_error(std::string(name) + " must be in [0, 1]");
  };
  unit("ambient", ambient);
  unit("diffuse", diffuse);
  unit("depth_cue", depth_cue);
  unit("opaque_threshold", opaque_threshold);
  if (!std::isfinite(ert_threshold) || ert_threshold <= 0 || ert_threshold > 1)
    throw param_error("early-termination threshold must be in (0, 1]");
  if (!std::isfinite(specular_power) || specular_power < 1 || specular_power > 256)
    throw param_error("specular power must be in [1, 256]");
  if (!std::isfinite(xray_gain) || xray_gain <= 0) throw param_error("x-ray gain must be positive");
  if (threads < 0 || threads > 1024) throw param_error("threads must be in [0, 1024]");
  fixed.validate();
}

nlohmann::json RenderParams::to_json() const {
  nlohmann::json lj = nlohmann::json::array();
  for (const auto& l : lights)
    lj.push_back({{"position", {l.position.x, l.position.y, l.position.z}}, {"intensity", l.intensity}});
  nlohmann::json j = {{"width", view.width},
                      {"height", view.height},
                      {"azimuth", view.azimuth},
                      {"elevation", view.elevation},
                      {"view_up", {view.view_up.x, view.view_up.y, view.view_up.z}},
                      {"zoom", view.zoom},
                      {"perspective", view.perspective},
                      {"step", step},
                      {"gradient", to_string(gradient)},
                      {"projection", to_string(projection)},
                      {"shading", shading},
                      {"lights", lj},
                      {"ambient", ambient},
                      {"diffuse", diffuse},
                      {"specular_power", specular_power},
                      {"depth_cue", depth_cue},
                      {"ert_threshold", ert_threshold},
                      {"bit_accurate", bit_accurate},
                      {"tf", tf.to_json()}};  // loadable with --tf: edit a derived default and pass it back
  if (bit_accurate) j["fixed"] = fixed.to_json();
  return j;
}

nlohmann::json RenderStats::to_json() const {
  return {{"seconds", seconds},
          {"rays", rays},
          {"samples", samples},
          {"samples_per_second", samples_per_second()},
          {"early_terminated_rays", early_terminated},
          {"skipped_samples", skipped}};
}

}  // namespace vrw
