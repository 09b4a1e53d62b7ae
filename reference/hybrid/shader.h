// Shaders: classification by a user-controlled LUT and shading with one
// movable parallel light (Phong reflection; Phong or Gouraud evaluation, see
// HybridShading). The light is parallel: its direction is from the volume
// centre toward RenderParams::lights[0] (camera frame, as for the image-order
// caster), so it moves with the view; the viewer is at infinity (parallel
// projection), so L, V and H = normalize(L + V) are constants of the frame,
// loaded into the shaders in the traversal frame. Two-sided: the normal is
// turned toward the viewer.
//
// Bit-accurate stages (NB = normal_bits, AB = accum_bits, Q = depth_frac_bits):
//   |G| = floor(sqrt(gu^2 + gw^2 + gm^2));  vi = S >> (V - lut_value_bits);
//   gi = min(2^lut_grad_bits - 1, (|G|*GS) >> 24)
//   tau = min(PSAT, (TAU[vi][gi]*LEN + 2^15) >> 16): the LUT holds optical depth
//     per reference length, -log2(1 - a)*2^Q (saturating at 2^tau_bits - 1 = opaque),
//     LEN = sample length / reference length with 16 fraction bits, PSAT = (AB+1)*2^Q.
//   opaque[vi][gi]: TF opacity >= opaque threshold (first/last opaque).
//   N = -G*2^NB/|G| (truncating), flipped if N.V < 0; diff = clamp(N.L >> NB, 0, 2^NB),
//   spec = SPEC[(clamp(N.H >> NB)*1023 + 2^(NB-1)) >> NB] (1024-entry (x)^p table, NB bits),
//   each times the light intensity >> NB; |G| = 0: diff = 2^NB, spec = 0.
//   f = KA + (KD*diff >> NB); c = min(2^AB, (rgb << (AB-CB))*f >> NB + (ks << (AB-KB))*spec >> NB).
//   Gouraud: f and spec at slice samples, lerp (TRILIN lerp, W bits) to the others.
#pragma once
#include <cstdint>
#include <vector>

#include "hybrid_params.h"
#include "templates.h"

namespace vrw {

struct HybridShaderFixed {
  HybridFixedConfig cfg;
  std::vector<uint32_t> tau;     // [vi << lut_grad_bits | gi]
  std::vector<uint8_t> opaque;   // same index
  std::vector<uint16_t> rgb;     // [vi*3 + c]
  std::vector<uint16_t> ks;      // [vi]
  std::vector<uint32_t> spec_pow;  // 1024 entries
  int64_t grad_index_scale = 0;  // GS
  int64_t ka = 0, kd = 0, intensity = 0;
  int64_t L[3] = {}, V[3] = {}, H[3] = {};  // traversal frame, NB bits
  int64_t len = 0;                           // LEN
  int64_t psat = 0;
  HybridShaderFixed(const Volume& vol, const HybridParams& p, const HybridGeometry& g, const Camera& cam);
  size_t lut_index(int64_t sample, uint64_t mag) const;
  int64_t sample_tau(size_t li) const;
  void light(const int64_t g[3], uint64_t mag, int64_t& f, int64_t& spec) const;
  void colour(int64_t sample, int64_t f, int64_t spec, int64_t c[3]) const;
};

struct HybridShaderFloat {
  static constexpr int kTable = 4096;
  std::vector<float> opacity, r, g, b, ks, grad_opacity;
  double alpha_exp = 1;  // sample length / reference length
  double gradient_max = 0.5, opaque_threshold = 0.5;
  double ka = 0, kd = 0, spec_power = 1, intensity = 1;
  double L[3] = {}, V[3] = {}, H[3] = {};
  HybridShaderFloat(const Volume& vol, const HybridParams& p, const HybridGeometry& g, const Camera& cam);
  static float lookup(const std::vector<float>& t, int n, float x);
  double raw_alpha(float s, double gmag) const;  // TF opacity (per reference length)
  double step_alpha(double a_raw) const;         // corrected for the sample length
  void light(const double g[3], double gmag, double& f, double& spec) const;
  void colour(float s, double f, double spec, float c[3]) const;
};

// Unit direction to the parallel light and to the viewer, world frame.
void hybrid_light_dirs(const Camera& cam, const RenderParams& p, Vec3& L, Vec3& V);

}  // namespace vrw
