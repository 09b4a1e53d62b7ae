// The bit-accurate image-order datapath: VOGUE's pipeline as integer
// arithmetic, step by step. The VOGUE model is checked against this bit for
// bit, so every stage is specified here (widths in FixedPointConfig):
//
// Host (per frame): LUTs and registers in FixedFrame; (per ray) P0, DP, the
// sample count and the depth-cue ramp in FixedRay, from the float ray setup.
// Unit-range values with b fractional bits are integers in [0, 2^b].
//
//  1 ASQ     P_k = P0 + k*DP, per axis, pos_frac_bits (F) fractional bits.
//  2 split   i = P >> F (floor); weight w = (P mod 2^F) >> (F - W), W = weight_bits.
//  3 VoluMem the 8 cell voxels (0 outside the volume), top voxel_bits (V) bits.
//  4 REX     lerp(a,b,w) = a + (((b-a)*w + 2^(W-1)) >> W) along x, then y, then z.
//  5 REX     gradient in 2x-derivative units (sample LSB per 2 voxels):
//            fast: 2*(face differences), bilinear; central4: V(+1)-V(-1) at the
//            corners, tri-linear; stencil7: Eq. 2 with doubled weights (12x) at the
//            corners, tri-linear, then (D*10923 + 2^15) >> 16 (= D/6).
//            Then >> (V+2-grad_bits), clamped to grad_bits signed, and scaled per
//            axis by (g*AX + 2^13) >> 14 for anisotropic spacing.
//  6 REX     |G| = floor(sqrt(gx^2+gy^2+gz^2)).
//  7 LUTs    vi = S >> (V - lut_value_bits); gi = min(2^gb-1, (|G|*GS) >> 24);
//            alpha[vi][gi] (step-corrected, alpha_bits), opaque[vi][gi], rgb[vi], ks[vi].
//  8 COLOSSUS N = -G*2^NB / |G| (truncating), L, V, H normalised the same way from
//            index-space vectors scaled by spacing; two-sided; N.L, N.H >> NB,
//            clamped to [0, 2^NB]; (N.H)^n from a 1024-entry table; per light
//            sums weighted by intensity; F = KA + KD*diff >> NB;
//            c = (rgb<<(AB-CB))*F >> NB + (ks<<(AB-KB))*spec >> NB, clamped to 2^AB;
//            depth cue c = c*cue >> NB with cue = clamp((CUE0 + k*DCUE) >> (24-NB)).
//  9 COMET   a = alpha << (AB - alpha_bits); w = ((2^AB - A)*a + 2^(AB-1)) >> AB;
//            C += (w*c + 2^(AB-1)) >> AB; A += w; stop when A >= ERT.
//            MIP keeps max S; weighted sum sum(S) * XS >> 32; first/last opaque
//            take c of the first/last sample whose opaque bit is set.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/image_order.h"

namespace vrw {

struct FixedFrame {
  FixedPointConfig cfg;
  GradientMode gradient = GradientMode::kCentral4;
  Projection projection = Projection::kComposite;
  bool shading = true;
  // LUTs, loaded by the host.
  std::vector<uint16_t> alpha;     // [vi << lut_grad_bits | gi]
  std::vector<uint8_t> opaque;     // same index
  std::vector<uint16_t> rgb;       // [vi*3 + c]
  std::vector<uint16_t> ks;        // [vi]
  std::vector<uint32_t> spec_pow;  // 1024 entries, normal_bits fraction
  // Registers.
  int64_t grad_index_scale = 0;                          // GS
  int64_t axis_scale[3] = {1 << 14, 1 << 14, 1 << 14};   // AX: reference/spacing, 14-bit fraction
  int64_t world_scale[3] = {1 << 14, 1 << 14, 1 << 14};  // spacing/max spacing, 14-bit fraction
  int64_t ka = 0, kd = 0;                                // normal_bits fraction
  int num_lights = 0;
  int64_t light_pos[4][3] = {};  // index space, pos_frac_bits fraction
  int64_t light_intensity[4] = {};
  bool perspective = false;
  int64_t view_vec[3] = {};  // orthographic: unit vector toward the viewer, normal_bits
  int64_t eye_pos[3] = {};   // perspective: index space, pos_frac_bits
  bool depth_cue = false;
  int64_t ert = 0;          // accum_bits fraction
  uint64_t xray_scale = 0;  // XS
  FixedFrame(const Volume& vol, const RenderParams& p, const FrameSetup& frame);
};

struct FixedRay {
  int count = 0;
  int64_t p0[3] = {}, dp[3] = {};
  int64_t cue0 = 0, dcue = 0;  // 24-bit fraction
};
FixedRay make_fixed_ray(const FixedFrame& ff, const FrameSetup& frame, const RaySegment& seg);

// Runs one ray through the datapath. out: R, G, B, A as integers with
// accum_bits fraction (MIP: the voxel_bits sample value in R, G, B).
struct FixedPixel {
  int64_t rgba[4] = {0, 0, 0, 0};
};
FixedPixel fixed_datapath_ray(const FixedFrame& ff, const Volume& vol, const FixedRay& ray, RenderStats& st);
// Integer pixel -> float image pixel (exact for accum_bits <= 24).
void fixed_to_float(const FixedFrame& ff, const FixedPixel& px, float out[4]);

Image render_image_order_fixed(const Volume& vol, const RenderParams& p, RenderStats* stats = nullptr);

uint64_t isqrt64(uint64_t x);  // floor(sqrt(x)), exact

// Host-side LUT and register contents shared by the bit-accurate datapaths
// (image order, hybrid). Entries hold the TF at the centre of each index bin.
int64_t round_fixed(double v, int bits);  // round(v * 2^bits)
// rgb[vi*3+c] and ks[vi] for 2^lut_value_bits bins.
void fill_color_luts(const TransferFunction& tf, int lut_value_bits, int color_bits, int ks_bits,
                     std::vector<uint16_t>& rgb, std::vector<uint16_t>& ks);
// (i/1023)^power for i in [0, 1023], normal_bits fraction.
std::vector<uint32_t> specular_power_table(double power, int normal_bits);
// GS: |G| in integer units (2x-derivative scale after the width shift) equal
// to gradient_max maps to 2^lut_grad_bits after (|G|*GS) >> 24.
int64_t gradient_index_scale(double gradient_max, int voxel_bits, int grad_bits, int lut_grad_bits);

}  // namespace vrw
