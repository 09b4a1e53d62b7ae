// Analytic test volumes, generated in code.
#pragma once
#include <string>

#include "reference/volume.h"

namespace vrw {

// Marschner-Lobb (1994) on [-1,1]^3 with fM = 6, alpha = 0.25, sampled at n^3
// grid points x_i = -1 + 2i/(n-1); the standard check of reconstruction.
double marschner_lobb(double x, double y, double z, double fm = 6.0, double alpha = 0.25);
Volume make_marschner_lobb(int n);
// Sphere of radius r (voxels) about the centre; one-voxel linear edge ramp, 1.0 inside.
Volume make_sphere(int n, double radius);
// Constant `value` (normalised) in the z range [z0, z1] (voxel indices), 0 elsewhere.
Volume make_slab(int n, double value, int z0, int z1);
// Linear ramp 0 -> 1 along `axis` (0, 1 or 2).
Volume make_ramp(int n, int axis);
// One voxel of value 1 at (i,j,k) in an n^3 volume of zeros.
Volume make_point(int n, int i, int j, int k);

// "gen:ml:N", "gen:sphere:N[:radius]", "gen:slab:N[:value]" (whole volume),
// "gen:ramp:N[:axis]", "gen:point:N". Throws param_error on a bad spec.
Volume generate_volume(const std::string& spec);

}  // namespace vrw
