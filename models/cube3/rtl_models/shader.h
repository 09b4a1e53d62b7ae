// The n Shaders (Section 5.2): classification by the user's LUT and shading
// with one parallel light, one lane per sample of the ray; one process over a
// vector. Each lane produces an RPC leaf: the sample's optical depth tau, its
// shaded colour, the raw value (MIP, weighted sum), the opaque bit (first and
// last opaque) and whether it lies inside the data box.
//
// Bit-accurate, exactly the golden hybrid's shader (reference/hybrid/shader.h;
// NB = normal_bits, AB = accum_bits), Phong evaluation at every sample.
// Gouraud (the golden's HybridShading::kGouraud: the light evaluated at the
// slice-plane samples only and interpolated along the ray between slices) is
// this same datapath: with one TRILIN per slice (one sample per slice) every
// sample is a slice-plane sample, so the golden's Gouraud and Phong are the
// same integers. The host accepts either and the bench checks against the
// golden's Gouraud; a Gouraud that differs from Phong needs several samples
// per slice, which Cube-3's n TRILINs (one per slice) do not produce.
//   |G| = floor(sqrt(gu^2 + gw^2 + gm^2)); vi = S >> (V - lut_value_bits);
//   gi = min(2^lut_grad_bits - 1, (|G|*GS) >> 24);
//   tau = min(PSAT, (TAU[vi][gi]*LEN + 2^15) >> 16); opaque = OPQ[vi][gi]
//   N = -G*2^NB/|G| (truncating), flipped toward V; diff = clamp(N.L >> NB),
//   spec = SPEC[(clamp(N.H >> NB)*1023 + 2^(NB-1)) >> NB], each * I >> NB;
//   |G| = 0: diff = 2^NB, spec = 0;  f = KA + (KD*diff >> NB); unshaded: f = 2^NB, spec = 0
//   c = min(2^AB, ((rgb << (AB-CB))*f >> NB) + ((ks << (AB-KB))*spec >> NB))
// Inside the data box: the continuous ray's position in slice t,
// (a*2^F + t*DU, b*2^F + t*DW), lies in [0, (n_u-1)*2^F] x [0, (n_w-1)*2^F].
// Perspective (the golden's shader.h): per ray (one per clock) its slopes DU(a), DW(b) replace
// DU, DW in that test, and a ray setup gives its LEN, V and H:
//   D = (DU(a)*SP_u, DW(b)*SP_w, 2^F*SP_m); MAG = floor(sqrt(D.D)) (exact, 128-bit);
//   LEN = (MAG*2^16 + 2^(F+11)) / 2^(F+12); V_i = -(D_i*2^NB)/MAG; Hs = L + V; H_i = Hs_i*2^NB/floor(|Hs|)
// tau uses the ray's LEN; the flip and the light use its V and H. LEN goes to the RPC (out_len)
// for the weighted sum's per-ray scale.
#pragma once
#include <array>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

// One RPC leaf as it leaves a shader lane.
struct Leaf {
  int32_t tau = 0;
  int32_t c[3] = {0, 0, 0};
  uint16_t value = 0;
  bool opaque = false, valid = false;
  bool operator==(const Leaf& o) const {
    return tau == o.tau && c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2] && value == o.value &&
           opaque == o.opaque && valid == o.valid;
  }
};
std::ostream& operator<<(std::ostream& os, const Leaf& l);
void sc_trace(sc_core::sc_trace_file* tf, const Leaf& l, const std::string& name);

struct ShaderParams {
  int n = 16;
  int voxel_bits = 16, lut_value_bits = 10, lut_grad_bits = 6, color_bits = 8, ks_bits = 8;
  int normal_bits = 12, accum_bits = 16, depth_frac_bits = 12, tau_bits = 24, pos_frac_bits = 16;
  void validate(const std::string& who) const;
};

// LUTs and registers of the shaders, loaded by the host per frame.
struct ShaderFrame {
  std::vector<uint32_t> tau;       // [vi << lut_grad_bits | gi]: optical depth per reference length
  std::vector<uint8_t> opaque;     // same index
  std::vector<uint16_t> rgb;       // [vi*3 + c]
  std::vector<uint16_t> ks;        // [vi]
  std::vector<uint32_t> spec_pow;  // 1024 entries
  int64_t grad_index_scale = 0, ka = 0, kd = 0, intensity = 0, len = 0;
  std::array<int64_t, 3> L{0, 0, 0}, V{0, 0, 0}, H{0, 0, 0};
  // Data box test.
  int col0 = 0;  // continuous ray a of ray index 0 (a = col0 + ia)
  int64_t DU = 0, DW = 0;
  int nu = 0, nw = 0, nm = 0;  // data extent; lanes t >= nm are CFB padding (masked)
  bool shading = true;         // false: f = 2^NB, spec = 0 (classified colour only)
  bool perspective = false;
  int64_t DU0 = 0, DW0 = 0, KAP = 0;
  std::array<int64_t, 3> sp{4096, 4096, 4096};  // spacing/ref per traversal axis, 12-bit fraction
};

class Shader : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<int> in_plane{"in_plane"}, in_ray{"in_ray"};
  sc_core::sc_in<LaneVec<uint16_t>> in_sample{"in_sample"};
  sc_core::sc_in<LaneVec<int32_t>> in_gu{"in_gu"}, in_gw{"in_gw"}, in_gm{"in_gm"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<int> out_plane{"out_plane"}, out_ray{"out_ray"};
  sc_core::sc_out<LaneVec<Leaf>> out_leaf{"out_leaf"};
  sc_core::sc_out<int64_t> out_len{"out_len"};  // the ray's LEN (16-bit fraction)

  Shader(sc_core::sc_module_name name, const ShaderParams& p);
  void configure(const ShaderFrame& f);  // checks the LUT sizes
  void trace(vrw::sc::VcdTrace& tf, int lane = 0, bool wide = false);

 private:
  void tick();
  void ray_setup(int64_t DUr, int64_t DWr, int64_t& len, std::array<int64_t, 3>& V, std::array<int64_t, 3>& H) const;
  ShaderParams p_;
  ShaderFrame f_;
  int64_t psat_ = 0;
  LaneVec<Leaf> out_;
  int lane_ = 0;
  Leaf l_leaf_;
  uint32_t l_mag_ = 0;
};

}  // namespace vrw::rtl::cube3
