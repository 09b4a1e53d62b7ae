// Parameters of the golden object-order caster (VIRIM, Heidelberg ray-tracing
// model): the view, the transfer function the DSPs apply, the density LUT the
// geometry unit applies, the resampling filter, the lighting model, and the bit
// widths of the bit-accurate datapath (object_order.h lists its stages).
//
// VIRIM fixes some widths (16-bit voxels, 16-bit density and gradient, weight
// memories of 256K x 16 addressed by three 6-bit fractions); those are the
// defaults here. The widths the paper leaves open (LUT index, opacity, colour,
// unit vectors, accumulators) take the image-order datapath's defaults so the
// two casters can be compared width for width.
#pragma once
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "reference/camera.h"
#include "reference/transfer_function.h"

namespace vrw::oo {

// Interpolation filter loaded into the weight memory. The geometry unit reads
// exactly the eight neighbours, so every filter is a 2-tap kernel per axis.
enum class ResampleFilter {
  kTrilinear,  // VIRIM's default
  kSinc,       // "local approximation of a sinc": Lanczos-1 window, 2 taps, normalised
};
// What the ray-casting unit (the DSPs) computes per sample.
enum class ShadingModel {
  kHeidelberg,  // two lights at 0 and light_angle degrees, absorbed on the way in (shadows)
  kPhong,       // the same two lights, not absorbed (no shadows)
  kNone,        // emission-absorption: the TF colour only (the cross-check with image order)
};
// Where the data cube ends.
enum class DataCube {
  kCells,    // VIRIM: voxel addresses outside [0,n-1] read 0, so samples up to one voxel
             // beyond the outer voxel centres interpolate toward zero
  kCentres,  // a location outside the box of voxel centres is outside (density 0),
             // the clipping the image-order caster does; for like-for-like comparisons
};
// The z (along-ray) gradient component. The geometry unit delivers only X and Y
// (the 2D Sobel of Eq. 1); the DSP of a scanline plane holds the densities along
// its own rays, so it can form z by a central difference without leaving the plane.
enum class ZGradient { kCentral, kNone };

ResampleFilter filter_from_string(const std::string& s);
ShadingModel shading_model_from_string(const std::string& s);
DataCube data_cube_from_string(const std::string& s);
ZGradient z_gradient_from_string(const std::string& s);
const char* to_string(ResampleFilter f);
const char* to_string(ShadingModel m);
const char* to_string(DataCube c);
const char* to_string(ZGradient z);

// Widths of the bit-accurate datapath. Unit-range quantities with b fractional
// bits are integers in [0, 2^b].
struct ObjectOrderFixedConfig {
  int voxel_bits = 16;       // VIRIM's 16-bit voxels; narrower uses the top bits
  int pos_frac_bits = 16;    // address generator: fractional bits of resample positions
  int weight_frac_bits = 6;  // weight-memory address bits per axis (6: 2^18 = 256K entries)
  int weight_bits = 16;      // each stored weight (the "x16"); weight_bits-1 fractional bits
  int density_bits = 16;     // density LUT output and interpolated density
  int grad_bits = 16;        // signed Sobel X/Y outputs
  int lut_value_bits = 12;   // DSP classification LUT index bits from the density
  int alpha_bits = 12;       // opacity LUT entries
  int color_bits = 8;        // RGB LUT entries (per channel)
  int ks_bits = 8;           // specular coefficient LUT entries
  int normal_bits = 12;      // fractional bits of unit vectors, dot products, light terms
  int accum_bits = 16;       // colour, opacity and light-transmittance accumulators
  int light_frac_bits = 12;  // fraction of the oblique light's per-slice column shift
  void validate() const;     // throws param_error naming the width
  nlohmann::json to_json() const;
};

struct ObjectOrderParams {
  ViewParams view;
  TransferFunction tf = TransferFunction::preset("ramp");  // applied by the DSPs to the density
  // Density LUT of the geometry unit: normalised voxel -> normalised density,
  // applied to the eight voxels before interpolation (grey-value segmentation).
  PiecewiseLinear density{{{0.0, 0.0}, {1.0, 1.0}}, "density LUT"};
  double step = 0.5;  // slice distance along each ray, in voxels of the smallest spacing
  ResampleFilter filter = ResampleFilter::kTrilinear;
  ShadingModel shading = ShadingModel::kHeidelberg;
  DataCube cube = DataCube::kCells;
  ZGradient z_gradient = ZGradient::kCentral;
  // Light 0 shines along the view direction; light 1 at light_angle degrees to
  // it, inside the scanline plane (so its path never leaves the plane), coming
  // from the left (light travels toward +u) or the right.
  double light_angle = 45;
  bool light_from_left = true;
  double light_intensity[2] = {0.7, 0.5};
  double ambient = 0.25, diffuse = 0.7, specular_power = 24;  // as the image-order caster
  double ert_threshold = 0.99;                                // the DSP stops shading a ray at this opacity
  int threads = 0;                                            // 0 = all hardware threads
  int planes_per_task = 16;  // scanline planes per thread task (each task resamples 2 extra rows)
  bool progress = false;
  bool bit_accurate = false;
  ObjectOrderFixedConfig fixed;
  void validate() const;  // throws param_error
  nlohmann::json to_json() const;
  bool density_is_identity() const;
};

}  // namespace vrw::oo
