// Parameters shared by the golden casters: sampling, gradients, shading,
// lights, projection scheme, and the bit widths of the bit-accurate datapath.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "reference/camera.h"
#include "reference/transfer_function.h"
#include "reference/vec.h"

namespace vrw {

// VOGUE's three gradient modes (Section 4 of the paper).
enum class GradientMode {
  kFast,      // differences of the cell's face values: 1 access of 8 voxels
  kCentral4,  // central differences at the 8 corners, interpolated: 4 accesses, 32 voxels
  kStencil7,  // Eq. 2's weighted 3x3 stencil at the corners, interpolated: 7 accesses, 56 voxels
};
// Cube-3's projection schemes.
enum class Projection { kComposite, kMip, kFirstOpaque, kLastOpaque, kWeightedSum };

GradientMode gradient_mode_from_string(const std::string& s);
Projection projection_from_string(const std::string& s);
const char* to_string(GradientMode m);
const char* to_string(Projection p);
int gradient_accesses(GradientMode m);  // memory accesses of 8 voxels per sample

// A point light. Its position is given in the camera frame, relative to the
// volume centre, in units of the volume diagonal D: world = centre +
// D*(x*right + y*down + z*forward). So (-1,-1,-2) is up-left, behind the viewer,
// and lights move with the view.
struct Light {
  Vec3 position{-1, -1, -2};
  double intensity = 1.0;
};

// Bit widths of the bit-accurate datapath (VOGUE-style image order). Unit-range
// quantities with b fractional bits are integers in [0, 2^b] meaning q/2^b.
struct FixedPointConfig {
  int voxel_bits = 16;      // VOGUE's 16-bit voxels; narrower uses the top bits
  int pos_frac_bits = 16;   // ASQ: fractional bits of sample positions
  int weight_bits = 8;      // REX: fractional bits of the interpolation weights
  int grad_bits = 18;       // signed gradient components (2x derivative scale needs voxel_bits+2)
  int lut_value_bits = 10;  // LUT index bits from the sample value
  int lut_grad_bits = 6;    // LUT index bits from the gradient magnitude
  int alpha_bits = 12;      // opacity LUT entries
  int color_bits = 8;       // RGB LUT entries (per channel)
  int ks_bits = 8;          // specular coefficient LUT entries
  int normal_bits = 12;     // COLOSSUS: fractional bits of unit vectors and dot products
  int accum_bits = 16;      // COMET: fractional bits of the colour and opacity accumulators
  void validate() const;    // throws param_error naming the width
  nlohmann::json to_json() const;
};

struct RenderParams {
  ViewParams view;
  TransferFunction tf = TransferFunction::preset("ramp");
  double step = 0.5;  // sample distance in units of the smallest voxel spacing
  GradientMode gradient = GradientMode::kCentral4;
  Projection projection = Projection::kComposite;
  bool shading = true;
  std::vector<Light> lights{Light{}};  // up to four
  double ambient = 0.25, diffuse = 0.7, specular_power = 24;
  double depth_cue = 0.0;         // 0 = off; 1 = the back of the volume is black
  double ert_threshold = 0.99;    // early ray termination opacity
  double opaque_threshold = 0.5;  // first/last opaque: TF opacity that counts as opaque
  double xray_gain = 1.0;         // weighted sum: mean value along the diagonal, times gain
  int threads = 0;                // 0 = all hardware threads
  bool progress = false;
  bool space_leaping = true;  // float path: skip blocks of zero opacity (never changes the image)
  // Float path, central4 gradients of a uint8 volume, when the caller keeps a VolumeAccel across
  // frames: keep each voxel's halved central differences beside its value (16 bytes a voxel,
  // built once per volume, up to 1 GiB; the build costs about one frame's saving), so a sample
  // reads 8 voxels' entries instead of 32 voxels. The same floats go into the same arithmetic,
  // so it never changes the image. `vrw render` sets it for --repeat above 1.
  bool gradient_cache = true;
  // Float path, composite projection: four samples at once in SSE2 lanes, each lane computing
  // the one-at-a-time arithmetic exactly, so it never changes the image (false: one at a time).
  bool four_lanes = true;
  bool bit_accurate = false;
  FixedPointConfig fixed;
  // Whether a sample needs its gradient: for shading, or for a gradient-opacity factor that
  // is not constant.
  bool needs_gradient() const { return shading || tf.gradient_opacity.points().size() != 1; }
  void validate() const;  // throws param_error
  nlohmann::json to_json() const;
};

// Per-frame statistics of a caster.
struct RenderStats {
  double seconds = 0;
  long long rays = 0;     // rays that hit the volume
  long long samples = 0;  // samples taken (skipped empty space not counted)
  long long early_terminated = 0;
  long long skipped = 0;  // samples skipped by empty-space leaping
  double samples_per_second() const { return seconds > 0 ? samples / seconds : 0; }
  void add(const RenderStats& o) {
    rays += o.rays;
    samples += o.samples;
    early_terminated += o.early_terminated;
    skipped += o.skipped;
  }
  nlohmann::json to_json() const;
};

}  // namespace vrw
