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
//
// Perspective (templates.h). The viewer is at the eye, so V and H vary from ray
// to ray, and so does the sample length (a ray's world length per slice).
// Both are set up once per ray (a, b) from its slopes DU(a), DW(b):
//   SP[i] = round(2^12 * spacing_i/ref) per traversal axis (u, w, m), host constants
//   D = (DU(a)*SP_u, DW(b)*SP_w, 2^F*SP_m);  MAG = floor(sqrt(D.D))   (exact, 128-bit)
//   LEN = (MAG*2^16 + S*2^(F+11)) / (S*2^(F+12))   (integer division: rounded, 16-bit fraction)
//   V_i = -(D_i*2^NB) / MAG  (truncating);  Hs = L + V;  HM = floor(sqrt(Hs.Hs));
//   H_i = Hs_i*2^NB / HM (truncating; H = 0 if HM = 0)
// and the per-sample tau uses the ray's LEN in place of the frame's:
//   tau = min(PSAT, (TAU[vi][gi]*LEN + 2^15) >> 16)
// (the per-ray sample length is one multiply on the optical-depth LUT output,
// as for parallel views). The normal flip and the diffuse/specular terms use
// the ray's V and H; everything else is as above.
// Float: D = (du(a)*s_u, dw(b)*s_w, s_m); len = |D|/(S*ref); V = -D/|D|;
// H = normalize(L + V); alpha = 1 - (1 - a)^len.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reference/hybrid/hybrid_params.h"
#include "reference/hybrid/templates.h"

namespace vrw {

struct HybridShaderFixed {
  HybridFixedConfig cfg;
  std::vector<uint32_t> tau;       // [vi << lut_grad_bits | gi]
  std::vector<uint8_t> opaque;     // same index
  std::vector<uint16_t> rgb;       // [vi*3 + c]
  std::vector<uint16_t> ks;        // [vi]
  std::vector<uint32_t> spec_pow;  // 1024 entries
  int64_t grad_index_scale = 0;    // GS
  int64_t ka = 0, kd = 0, intensity = 0;
  int64_t L[3] = {}, V[3] = {}, H[3] = {};  // traversal frame, NB bits
  int64_t len = 0;                          // LEN (perspective: the LEN of a slope-0 ray, the shortest)
  int64_t psat = 0;
  // Perspective.
  int F = 16, S = 1;
  int64_t sp[3] = {4096, 4096, 4096};  // SP
  struct Ray {
    int64_t len = 0;
    int64_t V[3] = {}, H[3] = {};
  };
  void ray_setup(int64_t DUr, int64_t DWr, Ray& r) const;
  int64_t sample_tau(size_t li, int64_t ray_len) const;
  void light(const int64_t g[3], uint64_t mag, const int64_t Vr[3], const int64_t Hr[3], int64_t& f,
             int64_t& spec) const;
  HybridShaderFixed(const Volume& vol, const HybridParams& p, const HybridGeometry& g, const Camera& cam);
  size_t lut_index(int64_t sample, uint64_t mag) const;
  int64_t sample_tau(size_t li) const;
  void light(const int64_t g[3], uint64_t mag, int64_t& f, int64_t& spec) const;
  void colour(int64_t sample, int64_t f, int64_t spec, int64_t c[3]) const;
};
uint64_t hybrid_isqrt128(unsigned __int128 x);  // floor(sqrt(x)), exact

struct HybridShaderFloat {
  static constexpr int kTable = 4096;
  std::vector<float> opacity, r, g, b, ks, grad_opacity;
  float zero_below = 0;  // every value below it looks up an opacity of exactly 0
  // Some sample's colour or opacity reads its gradient: shading, or a
  // gradient-opacity factor that is not exactly 1 everywhere (then raw_alpha
  // of any magnitude equals raw_alpha(s, 0)).
  bool uses_gradient = true;
  double alpha_exp = 1;  // sample length / reference length
  double gradient_max = 0.5, opaque_threshold = 0.5;
  double ka = 0, kd = 0, spec_power = 1, intensity = 1;
  int spec_int = -1;  // spec_power when it is an integer (then x^p by squaring), else -1
  static double ipow(double x, int n);
  double L[3] = {}, V[3] = {}, H[3] = {};
  // Perspective.
  double sp[3] = {1, 1, 1};  // spacing/ref per traversal axis
  int S = 1;
  struct Ray {
    double alpha_exp = 1;  // ray sample length / reference length
    double V[3] = {}, H[3] = {};
  };
  void ray_setup(double du, double dw, Ray& r) const;
  static double step_alpha(double a_raw, double exp);
  void light(const double g[3], double gmag, const double Vr[3], const double Hr[3], double& f, double& spec) const;
  HybridShaderFloat(const Volume& vol, const HybridParams& p, const HybridGeometry& g, const Camera& cam);
  static float lookup(const std::vector<float>& t, int n, float x);
  // Every value-indexed table at one value, read with one index and fraction
  // (the same interpolation as lookup() of each table). alpha: the opacity
  // corrected for the frame's sample length, used when the opacity does not
  // depend on the gradient. Between two entries the opacity is linear, and
  // 1 - (1 - a)^e is interpolated from its values at the entries where that
  // is within kAlphaTol of step_alpha of the interpolated opacity (the
  // interpolation error is at most da^2/8 * max |g''|, checked per entry
  // pair when the table is made); elsewhere (steep TF steps, opacity near 1
  // with e < 2) alpha is step_alpha of the interpolated opacity itself.
  static constexpr double kAlphaTol = 1.0 / (1 << 24);
  struct Sample {
    float opacity, alpha, rgb[3], ks;
    bool tabled;  // (entries) the corrected alpha is interpolated toward the next entry
  };
  Sample sample(float s) const {
    const float x = std::min(std::max(s, 0.0f), 1.0f) * float(kTable);
    const int i = int(x);
    const float f = x - float(i);
    const Entry &e0 = entries_[size_t(i)], &e1 = entries_[size_t(i) + 1];
    // Every table at once, four lanes a vector (each lane a + (b - a)*f, as lookup()).
    const Entry::F4 m0 = e0.lo + (e1.lo - e0.lo) * f, m1 = e0.hi + (e1.hi - e0.hi) * f;
    Sample c{m0[0], m0[1], {m0[2], m0[3], m1[0]}, m1[1], e0.hi[2] != 0};
    if (!c.tabled) c.alpha = float(step_alpha(c.opacity));
    return c;
  }
  bool grad_opacity_unit = true;  // the gradient-opacity factor is exactly 1 everywhere
  void colour(const Sample& c, double f, double spec, float out[3]) const;
  double raw_alpha(float s, double gmag) const;  // TF opacity (per reference length)
  double step_alpha(double a_raw) const;         // corrected for the sample length
  void light(const double g[3], double gmag, double& f, double& spec) const;
  void colour(float s, double f, double spec, float c[3]) const;

 private:
  // (opacity, alpha, r, g) and (b, ks, tabled, 0), a sample's two vectors.
  struct Entry {
    typedef float F4 __attribute__((vector_size(16)));
    F4 lo, hi;
  };
  std::vector<Entry> entries_;  // kTable + 2, as the tables above
};

// Unit direction to the parallel light and to the viewer, world frame.
void hybrid_light_dirs(const Camera& cam, const RenderParams& p, Vec3& L, Vec3& V);

}  // namespace vrw
