// Parameters, bit widths and statistics of the golden hybrid (Cube-3) caster.
//
// The hybrid caster reuses RenderParams for what every caster shares (view,
// transfer function, projection scheme, light, ambient/diffuse/specular, ERT,
// opaque threshold, x-ray gain, threads, bit_accurate) and adds what is
// Cube-3's own: samples per slice, base-plane ray oversampling, Phong or
// Gouraud, the RPC evaluation order, and the hybrid datapath widths.
// RenderParams fields the hybrid does not use: step (the hybrid steps one
// slice along the major axis, split into slice_samples), gradient (Cube-3's
// gradient is always the ABC central difference), fixed (image-order widths).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "reference/render_params.h"

namespace vrw {

// Widths of the bit-accurate hybrid datapath (see hybrid.h for the stages).
// Unit-range values with b fractional bits are integers in [0, 2^b].
struct HybridFixedConfig {
  int voxel_bits = 16;       // CFB voxels (Cube-3: 16-bit); narrower uses the top bits
  int pos_frac_bits = 16;    // F: fraction of the template DDA (ray slope DU, DW) and ray offsets
  int weight_bits = 8;       // W: TRILIN weights (u, w in the slice, s along the ray)
  int grad_bits = 18;        // signed ABC gradient components after the width shift
  int lut_value_bits = 10;   // LUT index bits from the sample value
  int lut_grad_bits = 6;     // LUT index bits from the gradient magnitude
  int depth_frac_bits = 12;  // Q: fraction of optical depth in log2 units (tau LUT, RPC prefix sums)
  int tau_bits = 24;         // optical-depth LUT entry width (saturates: opaque)
  int color_bits = 8;        // RGB LUT entries
  int ks_bits = 8;           // specular LUT entries
  int normal_bits = 12;      // NB: unit vectors and dot products in the shaders
  int accum_bits = 16;       // AB: transparency E(), shaded colour, RPC sums, base-plane pixels
  int warp_frac_bits = 16;   // host warp: fraction of base-plane coordinates
  int warp_weight_bits = 8;  // host warp: bilinear weight bits
  void validate() const;     // throws param_error naming the width
  nlohmann::json to_json() const;
};

// Phong: the light is evaluated at every sample from its own gradient.
// Gouraud: the light is evaluated at the slice-plane samples only (s = 0,
// where the TRILIN is bilinear) and its intensity interpolated along the ray
// with the same weight as the value; identical to Phong when slice_samples = 1.
enum class HybridShading { kPhong, kGouraud };
// Tree: the RPC's binary tree (what the model computes). Sequential: the same
// integer "over" front to back with early termination (faster; equal bit for
// bit, which the tests check).
enum class RpcOrder { kTree, kSequential };

HybridShading hybrid_shading_from_string(const std::string& s);
const char* to_string(HybridShading s);

struct HybridParams {
  RenderParams render;
  // Samples per slice along the ray (1 = Cube-3: one sample per PRP slice).
  // More samples refine the along-ray sampling (quality, linear cost).
  int slice_samples = 1;
  // Continuous rays per voxel along each base-plane axis (1 = Cube-3: one ray
  // per base-plane pixel = voxel column). A power of two; >1 refines the
  // base-plane image at B^2 times the TRILIN/shader/RPC work, with the voxel
  // fetches unchanged (each voxel still fetched once). Golden-caster extension.
  int ray_oversample = 1;
  HybridShading shading_model = HybridShading::kPhong;
  RpcOrder rpc_order = RpcOrder::kTree;
  // ABC gradient estimator: 6 (central differences), 10 or 12 samples (Table 4; abc.h defines them).
  int abc_samples = 6;
  HybridFixedConfig fixed;
  bool count_voxel_fetches = false;  // keep a per-voxel fetch counter (tests; costs a byte per voxel)
  // Float path: classify voxels once and interpolate the classified voxels
  // (classified.h); golden-caster speed option, a different image.
  bool preclassified = false;
  void validate() const;  // throws param_error
  nlohmann::json to_json() const;
};

// What the Cube-3 model will be compared on, per frame.
struct HybridStats {
  RenderStats render;  // seconds (whole frame), rays with samples, samples, early_terminated (ERT cut)
  int major_axis = 2;  // volume axis the rays step along (base plane perpendicular to it)
  std::array<int, 3> traversal_axes{0, 1, 2};  // volume axes of u, w, m
  std::array<bool, 3> traversal_flip{false, false, false};
  double du = 0, dw = 0;   // ray slope per slice
  int64_t DU = 0, DW = 0;  // fixed templates (pos_frac_bits)
  int base_width = 0, base_height = 0;
  int samples_per_ray = 0;  // K
  int rpc_leaves = 0, rpc_levels = 0, rpc_vcus = 0;
  long long rpc_pixels = 0;      // base-plane pixels reduced by the RPC
  long long beams_fetched = 0;   // CFB beams (n voxels along u) read over the Fast Bus
  long long voxels_fetched = 0;  // voxels inside the volume carried by those beams
  long long prp_rows = 0;        // distinct (slice, row) beams = beams_fetched
  long long trilin_samples = 0;  // samples interpolated (incl. the ABC border rays)
  long long volume_voxels = 0;
  int max_fetches_per_voxel = -1;  // with count_voxel_fetches
  long long voxels_never_fetched = -1;
  double warp_seconds = 0;
  // Pre-classified path: the classification and run-length encoding this frame
  // did (0 when a kept classification served it), and the encoded voxels.
  double classify_seconds = 0;
  long long classified_voxels = -1;
  nlohmann::json to_json() const;
};

}  // namespace vrw
