// VIRIM's geometry unit: backward-mapped resampling of the rotated, translated
// and zoomed volume into view-aligned slices.
//
// The resampled grid (host side, shared by both paths): column u and row v are
// the image pixels (the camera's rays, camera.h), slice k sits at ray parameter
//   t_k = t_c + (k - (K-1)/2) * dt,   K = ceil(D/dt) + 1,
// t_c the depth of the volume centre, D the volume diagonal, dt = step * smallest
// spacing. So the slices are centred on the volume and cover its bounding sphere
// along every ray (parallel and perspective); in perspective they are spherical
// shells about the eye, so every ray is sampled at the same distance dt and one
// step-corrected opacity serves the whole frame. The geometry unit also produces
// the border u = -1, W, v = -1, H (for the Sobel) and k = -1, K (for the DSP's
// along-ray difference): those are ordinary resample locations.
//
// Address generation, as VIRIM stores it: per ray the starting point and the
// vector to the next resample location (index space, pos_frac_bits fraction):
//   P0 = round(2^F * P(t_{-1})), DP = round(2^F * dP);  P_k = P0 + (k+1) * DP.
// Per location (bit-accurate):
//   1 round   R = P + 2^(F-b-1)                    (to b = weight_frac_bits; "the rounded components")
//   2 split   i = R >> F (floor), f = (R mod 2^F) >> (F-b), address a = fx<<2b | fy<<b | fz
//   3 memory  V_n = voxel(i + n&1, j + (n>>1)&1, k + n>>2) >> (16 - voxel_bits), 0 outside the cube
//   4 LUT     D_n = dlut[V_n], dlut[x] = round(density(x / (2^voxel_bits - 1)) * (2^density_bits - 1))
//   5 weights w_n = WeightMemory[a] (weight_memory.h), sum exactly 2^(weight_bits-1)
//   6 interp  rho = min(2^density_bits - 1, (sum w_n*D_n + 2^(weight_bits-2)) >> (weight_bits-1))
// Data cube: kCells - every location goes through 1-6 (a cell with all eight
// neighbours outside gives dlut[0] exactly, so it is not fetched); kCentres - a
// location with any P outside [0, (n-1)*2^F] gives rho = 0.
// The float path does the same with exact positions, exact filter weights and a
// float density LUT.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/camera.h"
#include "reference/object_order/object_order_params.h"
#include "reference/object_order/weight_memory.h"
#include "reference/volume.h"

namespace vrw::oo {

struct SliceGrid {
  Camera camera;
  int width = 0, height = 0, slices = 0;  // W, H, K
  double dt = 0.5;                        // world distance between slices along every ray
  double t_centre = 0;                    // ray parameter of the volume centre's depth
  double ref_length = 1;                  // smallest spacing: TF opacity is per this length
  std::array<double, 3> spacing{1, 1, 1};
  std::array<int, 3> dims{1, 1, 1};
  SliceGrid(const Volume& vol, const ObjectOrderParams& p);
  double t(int k) const { return t_centre + (k - 0.5 * (slices - 1)) * dt; }
  // World distance between neighbouring rays at slice k (perspective: grows with depth).
  double lateral(int k) const;
  // Index-space start (at slice -1) and step of the ray of pixel (u, v).
  void ray(int u, int v, Vec3& p_start, Vec3& dp) const;
  // Row layout of one scanline plane's densities: u in [-1, W], k in [-1, K].
  int stride() const { return width + 2; }
  size_t row_size() const { return size_t(width + 2) * size_t(slices + 2); }
  size_t at(int u, int k) const { return size_t(k + 1) * size_t(width + 2) + size_t(u + 1); }
};

// Conservative slice range [k0, k1] of a ray that may come within `margin`
// voxels of the box [lo, hi]^3 (per-axis hi = dims-1+hi_off); outside it every
// location is certainly outside. Speeds both paths; results do not depend on it.
void ray_slice_range(const SliceGrid& g, const Vec3& p_start, const Vec3& dp, double lo_off, double hi_off, int& k0,
                     int& k1);

class FloatGeometryUnit {
 public:
  FloatGeometryUnit(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& grid);
  // Density (normalised) at index-space location P.
  float sample(const Vec3& P) const;
  // Resamples scanline plane v (all u in [-1,W], k in [-1,K]) into row (SliceGrid layout).
  // Returns the number of locations that touched the data cube.
  long long row(int v, float* row) const;

 private:
  const Volume& vol_;
  const SliceGrid& g_;
  ResampleFilter filter_;
  DataCube cube_;
  std::vector<float> dlut_;  // 65536 entries: density of each datapath voxel value
  float outside_;            // density of a cell entirely outside (dlut[0])
};

// Per-ray address registers of the bit-accurate path.
struct RayAddress {
  int64_t p0[3] = {}, dp[3] = {};
};

class FixedGeometryUnit {
 public:
  FixedGeometryUnit(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& grid);
  RayAddress address(int u, int v) const;  // host: per-ray registers
  // Stages 1-6 at position P (pos_frac_bits fraction). `touched` is set when the
  // cell touches the data cube.
  uint16_t location(const int64_t P[3], bool& touched) const;
  long long row(int v, uint16_t* row) const;
  const std::vector<uint16_t>& density_lut() const { return dlut_; }
  const WeightMemory& weights() const { return wm_; }

 private:
  const Volume& vol_;
  const SliceGrid& g_;
  ObjectOrderFixedConfig cfg_;
  DataCube cube_;
  WeightMemory wm_;
  std::vector<uint16_t> dlut_;  // 2^voxel_bits entries of density_bits
};

}  // namespace vrw::oo
