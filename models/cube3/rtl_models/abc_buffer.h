// The ABC buffers (Section 5.1): three planes of continuous-ray samples, the
// scanline above (A), the current one (B) and the one below (C), and the
// central-difference gradient at every sample, from the rays left and right
// (same plane), above and below (planes A and C) and along the ray (the
// neighbouring TRILIN lanes). No voxel is read again.
//
// Streaming: the TRILINs deliver ray ia of plane p each clock. The planes are
// a ring of three (p mod 3); when ray ia of plane p arrives, ray ia-1 of plane
// p-1 has all its neighbours and its gradient is computed in the same clock:
// the output is (plane p-1, ray ia-1), its samples and gradient. Rays 0 and
// R-1 and the planes first and last are border rays that only feed their
// neighbours, as in the golden hybrid. Samples beyond a ray's ends read 0.
//
// Bit-accurate, exactly the golden hybrid's ABC stage at B = S = 1
// (reference/hybrid/abc.h), "2x-derivative" units:
//   Gu = s[p][ia+1][k] - s[p][ia-1][k]     Gw = s[p+1][ia][k] - s[p-1][ia][k]
//   Gr = s[p][ia][k+1] - s[p][ia][k-1]     Gm = Gr - ((DU*Gu + DW*Gw + 2^(F-1)) >> F)
//   g = clamp(G >> (V + 2 - grad_bits), +-(2^(grad_bits-1) - 1)); g = (g*AX + 2^13) >> 14.
// The 10- and 12-sample estimators of Table 4 (the golden's definition, reference/hybrid/abc.h),
// with s(d, e, r) = plane p+d, ray ia+e, sample k+r and Du(d,r) = s(d,1,r) - s(d,-1,r),
// Dw(e,r) = s(1,e,r) - s(-1,e,r), Dr(d,e) = s(d,e,1) - s(d,e,-1), replace (Gu, Gw, Gr):
//   10: Gu = (2Du(0,0) + Du(-1,0) + Du(1,0) + 2) >> 2, Gw = (2Dw(0,0) + Dw(-1,0) + Dw(1,0) + 2) >> 2, Gr = Dr(0,0)
//   12: each the rounded mean of its four edge differences, e.g. Gu = (Du(-1,0) + Du(1,0) + Du(0,-1) + Du(0,1) + 2) >>
//   2
// Perspective (the golden's abc.h): each ray's own slopes DU(a) = DU0 + ((a*KAP) >> 16), DW(b)
// likewise, and the host's reciprocal-spread table RS[k] (14-bit fraction) rescales the cross-ray
// differences before the shear removal: Gu' = (Gu*RS[k] + 2^13) >> 14, Gw' likewise,
// Gm = Gr - ((DU(a)*Gu' + DW(b)*Gw' + 2^(F-1)) >> F).
// All neighbours are in the three planes when the output ray is computed (its diagonal
// neighbour in plane p+1 is the ray arriving in that clock), so no estimator adds a cycle.
#pragma once
#include <array>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct AbcParams {
  int n = 16;
  int max_rays = 64;  // rays per plane the buffers hold
  int voxel_bits = 16, grad_bits = 18, pos_frac_bits = 16;
  void validate(const std::string& who) const;
};

struct AbcFrame {
  int rays = 0;         // R: rays per plane, border rays included
  int first_plane = 0;  // the border plane above the first pixel row
  int64_t DU = 0, DW = 0;
  std::array<int64_t, 3> ax{1 << 14, 1 << 14, 1 << 14};  // ref_length/spacing of u, w, m (14-bit fraction)
  int samples = 6;                                       // gradient estimator: 6, 10 or 12 samples
  bool perspective = false;
  int col0 = 0;  // continuous ray a of ray index 0
  int64_t DU0 = 0, DW0 = 0, KAP = 0;
  std::vector<int64_t> rs;  // perspective: RS[k], n entries
};

class ABCBuffer : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<int> in_plane{"in_plane"}, in_ray{"in_ray"};
  sc_core::sc_in<LaneVec<uint16_t>> in_sample{"in_sample"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<int> out_plane{"out_plane"}, out_ray{"out_ray"};
  sc_core::sc_out<LaneVec<uint16_t>> out_sample{"out_sample"};
  sc_core::sc_out<LaneVec<int32_t>> out_gu{"out_gu"}, out_gw{"out_gw"}, out_gm{"out_gm"};

  ABCBuffer(sc_core::sc_module_name name, const AbcParams& p);
  void configure(const AbcFrame& f);
  void trace(vrw::sc::VcdTrace& tf, int lane = 0, bool wide = false);

 private:
  void tick();
  const uint16_t* ray(int plane, int ia) const {
    return &store_[(size_t(((plane % 3) + 3) % 3) * size_t(p_.max_rays) + size_t(ia)) * size_t(p_.n)];
  }
  AbcParams p_;
  AbcFrame f_;
  std::vector<uint16_t> store_;  // [3 planes][max_rays][n]
  LaneVec<uint16_t> smp_;
  LaneVec<int32_t> gu_, gw_, gm_;
  int lane_ = 0;
  int32_t l_gu_ = 0, l_gw_ = 0, l_gm_ = 0;
  uint16_t l_s_ = 0;
};

}  // namespace vrw::rtl::cube3
