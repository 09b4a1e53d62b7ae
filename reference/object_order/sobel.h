// VIRIM's gradient hardware: the X and Y gradient components by the 2D Sobel
// operator of Eq. 1 within each resampled slice (slice k, columns u, rows v).
//
//   Gy = 1/8 * [ -1 -2 -1 ; 0 0 0 ; 1 2 1 ]  (rows v-1, v, v+1),  Gx = its transpose.
// Eq. 1 prints the rows the other way up; the sign is a convention, and this one
// makes G the derivative along +u / +v in density units per ray spacing (a
// linear ramp of slope s gives exactly s). The 1/8 is the paper's.
//
// Bit-accurate: S = the integer stencil sum of three rows of densities
// (density_bits each, |S| <= 4*(2^density_bits - 1)), then
//   G = clamp((S + 2^(2+e)) >> (3+e), grad_bits signed),  e = density_bits - grad_bits,
// i.e. 16-bit gradients from 16-bit densities by default. A plane needs the rows
// v-1 and v+1 of the same slice: the geometry unit resamples them (the DSPs
// never exchange data).
#pragma once
#include <cstdint>

namespace vrw::oo {

// Rows r0 (v-1), r1 (v), r2 (v+1) in SliceGrid layout (stride W+2, u and k offset
// by one). Writes gx, gy for u in [0,W), k in [0,K) at [k*W + u].
void sobel_float(const float* r0, const float* r1, const float* r2, int W, int K, float* gx, float* gy);
void sobel_fixed(const uint16_t* r0, const uint16_t* r1, const uint16_t* r2, int W, int K, int density_bits,
                 int grad_bits, int16_t* gx, int16_t* gy);
// One location, for tests and models: the integer stencil sums of a 3x3 window
// d[row][col] (row 0 = v-1, col 0 = u-1) and their gradient outputs.
void sobel_window_fixed(const int32_t d[3][3], int density_bits, int grad_bits, int16_t& gx, int16_t& gy);

}  // namespace vrw::oo
