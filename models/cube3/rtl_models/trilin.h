// The n TRILIN units (Section 5.2), one per slice of the ray: sheared
// tri-linear interpolation between the top and bottom PRP. One process over a
// vector of n lanes.
//
// Each clock the ray buffers deliver one column c of the top PRP (row r = b +
// Tw[t] in slice t) and the bottom PRP (row r + 1). The previous column is
// kept in a register: overlapping voxels of neighbouring discrete rays are
// shared between consecutive rays, so every voxel leaves the buffer once. Ray
// ia = c - 1 (continuous ray a = col0 + ia) is interpolated in the 2x2 square
// of discrete rays (c-1, c) x (top, bottom) of its slice, u first, then w, with
// the template fractions fu[t], fw[t] (the slice position of the continuous
// ray, W = weight_bits):
//   v = voxel >> (16 - V)
//   lerp(x, y, f) = x + (((y - x)*f + 2^(W-1)) >> W)
//   sample[t] = lerp(lerp(v00, v10, fu), lerp(v01, v11, fu), fw)
// exactly the golden hybrid's bit-accurate TRILIN (reference/hybrid/trilin.h)
// at one sample per slice (S = 1). Samples stay V-bit unsigned.
// Perspective: every ray has its own slopes (reference/hybrid/trilin.h with
// DU(a), DW(b)); the ray buffers deliver each lane's 2x2 voxels (in_top, in_top2,
// in_bottom, in_bottom2) and its fractions (in_fu, in_fw) for ray col - 1, and
// the lerps are the same.
#pragma once
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct TrilinParams {
  int n = 16;
  int voxel_bits = 16;  // V
  int weight_bits = 8;  // W
  void validate(const std::string& who) const;
};

struct TrilinFrame {
  std::vector<int> fu, fw;  // per lane (slice): W-bit template fractions
  bool perspective = false;
};

class TRILIN : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<int> in_plane{"in_plane"}, in_col{"in_col"};
  sc_core::sc_in<LaneVec<uint16_t>> in_top{"in_top"}, in_bottom{"in_bottom"};
  sc_core::sc_in<LaneVec<uint16_t>> in_top2{"in_top2"}, in_bottom2{"in_bottom2"};  // perspective
  sc_core::sc_in<LaneVec<int32_t>> in_fu{"in_fu"}, in_fw{"in_fw"};                 // perspective
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<int> out_plane{"out_plane"}, out_ray{"out_ray"};
  sc_core::sc_out<LaneVec<uint16_t>> out_sample{"out_sample"};

  TRILIN(sc_core::sc_module_name name, const TrilinParams& p);
  void configure(const TrilinFrame& f);
  uint64_t samples() const { return samples_; }
  // Ports (without the wide vectors unless `wide`) and lane `lane`'s registers.
  void trace(vrw::sc::VcdTrace& tf, int lane = 0, bool wide = false);

 private:
  void tick();
  TrilinParams p_;
  TrilinFrame f_;
  LaneVec<uint16_t> prev_top_, prev_bot_, out_;
  bool have_prev_ = false;
  int prev_plane_ = 0;
  uint64_t samples_ = 0;
  int lane_ = 0;
  // The traced lane's registers.
  uint16_t l_v00_ = 0, l_v10_ = 0, l_v01_ = 0, l_v11_ = 0, l_out_ = 0;
  int l_fu_ = 0, l_fw_ = 0;
};

}  // namespace vrw::rtl::cube3
