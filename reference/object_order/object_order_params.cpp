#include "reference/object_order/object_order_params.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "reference/error.h"

namespace vrw::oo {

ResampleFilter filter_from_string(const std::string& s) {
  if (s == "trilinear") return ResampleFilter::kTrilinear;
  if (s == "sinc") return ResampleFilter::kSinc;
  throw param_error("unknown filter '" + s + "' (use trilinear or sinc)");
}
ShadingModel shading_model_from_string(const std::string& s) {
  if (s == "heidelberg") return ShadingModel::kHeidelberg;
  if (s == "phong") return ShadingModel::kPhong;
  if (s == "none") return ShadingModel::kNone;
  throw param_error("unknown shading model '" + s + "' (use heidelberg, phong or none)");
}
DataCube data_cube_from_string(const std::string& s) {
  if (s == "cells") return DataCube::kCells;
  if (s == "centres" || s == "centers") return DataCube::kCentres;
  throw param_error("unknown data cube '" + s + "' (use cells or centres)");
}
ZGradient z_gradient_from_string(const std::string& s) {
  if (s == "central") return ZGradient::kCentral;
  if (s == "none") return ZGradient::kNone;
  throw param_error("unknown z gradient '" + s + "' (use central or none)");
}
const char* to_string(ResampleFilter f) { return f == ResampleFilter::kTrilinear ? "trilinear" : "sinc"; }
const char* to_string(ShadingModel m) {
  return m == ShadingModel::kHeidelberg ? "heidelberg" : m == ShadingModel::kPhong ? "phong" : "none";
}
const char* to_string(DataCube c) { return c == DataCube::kCells ? "cells" : "centres"; }
const char* to_string(ZGradient z) { return z == ZGradient::kCentral ? "central" : "none"; }

void ObjectOrderFixedConfig::validate() const {
  auto range = [](const char* name, int v, int lo, int hi) {
    if (v < lo || v > hi)
      throw param_error(std::string(name) + " is " + std::to_string(v) + ", must be in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  };
  range("voxel_bits", voxel_bits, 4, 16);
  range("pos_frac_bits", pos_frac_bits, 8, 24);
  // The address rounds to weight_frac_bits, so one fraction bit must remain below it.
  range("weight_frac_bits", weight_frac_bits, 1, std::min(10, pos_frac_bits - 1));
  range("weight_bits", weight_bits, 4, 16);
  range("density_bits", density_bits, 8, 16);
  range("grad_bits", grad_bits, 6, density_bits);
  range("lut_value_bits", lut_value_bits, 1, std::min(14, density_bits));
  range("alpha_bits", alpha_bits, 2, 16);
  range("color_bits", color_bits, 2, 16);
  range("ks_bits", ks_bits, 2, 16);
  range("normal_bits", normal_bits, 4, 16);
  range("accum_bits", accum_bits, std::max({alpha_bits, color_bits, ks_bits, normal_bits}), 24);
  range("light_frac_bits", light_frac_bits, 1, 16);
}

nlohmann::json ObjectOrderFixedConfig::to_json() const {
  return {{"voxel_bits", voxel_bits},
          {"pos_frac_bits", pos_frac_bits},
          {"weight_frac_bits", weight_frac_bits},
          {"weight_bits", weight_bits},
          {"density_bits", density_bits},
          {"grad_bits", grad_bits},
          {"lut_value_bits", lut_value_bits},
          {"alpha_bits", alpha_bits},
          {"color_bits", color_bits},
          {"ks_bits", ks_bits},
          {"normal_bits", normal_bits},
          {"accum_bits", accum_bits},
          {"light_frac_bits", light_frac_bits}};
}

bool ObjectOrderParams::density_is_identity() const {
  const auto& p = density.points();
  return p.size() == 2 && p[0].first == 0.0 && p[0].second == 0.0 && p[1].first == 1.0 && p[1].second == 1.0;
}

void ObjectOrderParams::validate() const {
  view.validate();
  if (!std::isfinite(step) || step <= 0 || step > 1000) throw param_error("step must be positive (in voxels)");
  if (tf.gradient_opacity.points().size() != 1)
    throw param_error("the object-order caster classifies by density only: gradient opacity is not supported");
  if (!std::isfinite(light_angle) || light_angle < 0 || light_angle > 75)
    throw param_error("light angle must be in [0, 75] degrees");
  for (double i : light_intensity)
    if (!std::isfinite(i) || i < 0 || i > 4) throw param_error("light intensity must be in [0, 4]");
  auto unit = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0 || v > 1) throw param_error(std::string(name) + " must be in [0, 1]");
  };
  unit("ambient", ambient);
  unit("diffuse", diffuse);
  if (!std::isfinite(ert_threshold) || ert_threshold <= 0 || ert_threshold > 1)
    throw param_error("early-termination threshold must be in (0, 1]");
  if (!std::isfinite(specular_power) || specular_power < 1 || specular_power > 256)
    throw param_error("specular power must be in [1, 256]");
  if (threads < 0 || threads > 1024) throw param_error("threads must be in [0, 1024]");
  if (planes_per_task < 1 || planes_per_task > 4096) throw param_error("planes per task must be in [1, 4096]");
  fixed.validate();
}

nlohmann::json ObjectOrderParams::to_json() const {
  nlohmann::json j = {{"width", view.width},
                      {"height", view.height},
                      {"azimuth", view.azimuth},
                      {"elevation", view.elevation},
                      {"view_up", {view.view_up.x, view.view_up.y, view.view_up.z}},
                      {"zoom", view.zoom},
                      {"perspective", view.perspective},
                      {"distance", view.distance},
                      {"step", step},
                      {"filter", to_string(filter)},
                      {"shading", to_string(shading)},
                      {"data_cube", to_string(cube)},
                      {"z_gradient", to_string(z_gradient)},
                      {"light_angle", light_angle},
                      {"light_from_left", light_from_left},
                      {"light_intensity", {light_intensity[0], light_intensity[1]}},
                      {"ambient", ambient},
                      {"diffuse", diffuse},
                      {"specular_power", specular_power},
                      {"ert_threshold", ert_threshold},
                      {"planes_per_task", planes_per_task},
                      {"density_identity", density_is_identity()},
                      {"bit_accurate", bit_accurate}};
  if (bit_accurate) j["fixed"] = fixed.to_json();
  return j;
}

}  // namespace vrw::oo
