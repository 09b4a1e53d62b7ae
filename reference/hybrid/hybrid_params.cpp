#include "reference/hybrid/hybrid_params.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "reference/error.h"

namespace vrw {

HybridShading hybrid_shading_from_string(const std::string& s) {
  if (s == "phong") return HybridShading::kPhong;
  if (s == "gouraud") return HybridShading::kGouraud;
  throw param_error("unknown hybrid shading '" + s + "' (use phong or gouraud)");
}

const char* to_string(HybridShading s) { return s == HybridShading::kPhong ? "phong" : "gouraud"; }

void HybridFixedConfig::validate() const {
  auto range = [](const char* name, int v, int lo, int hi) {
    if (v < lo || v > hi)
      throw param_error(std::string("hybrid ") + name + " is " + std::to_string(v) + ", must be in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  range("voxel_bits", voxel_bits, 4, 16);
  range("pos_frac_bits", pos_frac_bits, 8, 24);
  range("weight_bits", weight_bits, 1, std::min(12, pos_frac_bits - 6));
  range("grad_bits", grad_bits, 6, voxel_bits + 2);
  range("lut_value_bits", lut_value_bits, 1, std::min(12, voxel_bits));
  range("lut_grad_bits", lut_grad_bits, 1, 10);
  range("depth_frac_bits", depth_frac_bits, 4, 14);
  range("color_bits", color_bits, 2, 16);
  range("ks_bits", ks_bits, 2, 16);
  range("normal_bits", normal_bits, 4, 16);
  range("accum_bits", accum_bits, std::max(color_bits, ks_bits), 24);
  // The LUT must be able to hold PSAT = (AB+1)*2^Q (opaque) with headroom for short samples.
  int psat_bits = 0;
  while ((int64_t(1) << psat_bits) <= (int64_t(accum_bits + 1) << depth_frac_bits)) ++psat_bits;
  range("tau_bits", tau_bits, psat_bits + 1, 31);
  range("warp_frac_bits", warp_frac_bits, 8, 24);
  range("warp_weight_bits", warp_weight_bits, 1, std::min(12, warp_frac_bits));
}

nlohmann::json HybridFixedConfig::to_json() const {
  return {{"voxel_bits", voxel_bits},           {"pos_frac_bits", pos_frac_bits},
          {"weight_bits", weight_bits},         {"grad_bits", grad_bits},
          {"lut_value_bits", lut_value_bits},   {"lut_grad_bits", lut_grad_bits},
          {"depth_frac_bits", depth_frac_bits}, {"tau_bits", tau_bits},
          {"color_bits", color_bits},           {"ks_bits", ks_bits},
          {"normal_bits", normal_bits},         {"accum_bits", accum_bits},
          {"warp_frac_bits", warp_frac_bits},   {"warp_weight_bits", warp_weight_bits}};
}

void HybridParams::validate() const {
  render.validate();
  if (render.lights.size() > 1)
    throw param_error("hybrid caster: Cube-3 has one parallel light (give at most one --light)");
  if (render.depth_cue != 0) throw param_error("hybrid caster: depth cueing is not part of Cube-3's pipeline");
  if (slice_samples < 1 || slice_samples > 64) throw param_error("slice samples must be in [1, 64]");
  if (abc_samples != 6 && abc_samples != 10 && abc_samples != 12)
    throw param_error("hybrid ABC gradient: " + std::to_string(abc_samples) + " samples; use 6, 10 or 12");
  if (ray_oversample < 1 || ray_oversample > 16 || (ray_oversample & (ray_oversample - 1)) != 0)
    throw param_error("ray oversampling must be 1, 2, 4, 8 or 16");
  if (preclassified) {
    const char* no = render.bit_accurate                           ? "the bit-accurate datapath"
                     : render.view.perspective                     ? "perspective views"
                     : render.projection != Projection::kComposite ? "projections other than composite"
                     : slice_samples != 1                          ? "more than one slice sample"
                     : ray_oversample != 1                         ? "ray oversampling"
                     : abc_samples != 6 ? "ABC gradients (it shades from voxel central differences)"
                                        : nullptr;
    if (no) throw param_error(std::string("pre-classified hybrid: not defined for ") + no);
  }
  fixed.validate();
  if ((1 << 6) * ray_oversample > (1 << fixed.pos_frac_bits))
    throw param_error("pos_frac_bits too small for the oversampling");
}

nlohmann::json HybridParams::to_json() const {
  nlohmann::json j = render.to_json();
  j.erase("step");
  j.erase("gradient");
  j.erase("fixed");
  j.erase("depth_cue");
  j["slice_samples"] = slice_samples;
  j["abc_samples"] = abc_samples;
  j["ray_oversample"] = ray_oversample;
  j["shading_model"] = to_string(shading_model);
  j["rpc_order"] = rpc_order == RpcOrder::kTree ? "tree" : "sequential";
  if (render.bit_accurate) j["fixed"] = fixed.to_json();
  if (preclassified) j["preclassified"] = true;
  return j;
}

nlohmann::json HybridStats::to_json() const {
  static const char* names = "xyz";
  std::string axes;
  for (int t = 0; t < 3; ++t)
    axes += std::string(traversal_flip[size_t(t)] ? "-" : "+") + names[traversal_axes[size_t(t)]];
  nlohmann::json j = render.to_json();
  j.update({{"major_axis", std::string(1, names[major_axis])},
            {"traversal_uwm", axes},
            {"du", du},
            {"dw", dw},
            {"DU", DU},
            {"DW", DW},
            {"base_width", base_width},
            {"base_height", base_height},
            {"samples_per_ray", samples_per_ray},
            {"rpc_leaves", rpc_leaves},
            {"rpc_levels", rpc_levels},
            {"rpc_vcus", rpc_vcus},
            {"rpc_pixels", rpc_pixels},
            {"beams_fetched", beams_fetched},
            {"voxels_fetched", voxels_fetched},
            {"fastbus_bytes", voxels_fetched * 2},
            {"trilin_samples", trilin_samples},
            {"volume_voxels", volume_voxels},
            {"warp_seconds", warp_seconds}});
  if (classified_voxels >= 0) {
    j["classify_seconds"] = classify_seconds;
    j["classified_voxels"] = classified_voxels;
  }
  if (max_fetches_per_voxel >= 0) {
    j["max_fetches_per_voxel"] = max_fetches_per_voxel;
    j["voxels_never_fetched"] = voxels_never_fetched;
  }
  return j;
}

}  // namespace vrw
