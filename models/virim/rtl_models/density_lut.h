// VIRIM's density LUT (Section 3.2): "Before interpolation, the voxel values are mapped onto
// density values using a density lookup table (LUT)" - grey-value segmentation on the fly.
// Eight lookups per location (one LUT per neighbour bank), 2^voxel_bits entries of
// density_bits, loaded by the host (the golden's stage 4): D_n = lut[V_n >> (16 - voxel_bits)].
#pragma once
#include <cstdint>
#include <vector>

#include "models/virim/rtl_models/pipe_stage.h"
#include "models/virim/rtl_models/types.h"

namespace vrw::rtl::virim {

class DensityLut : public PipeStage<Cell, Cell> {
 public:
  DensityLut(sc_core::sc_module_name name, int voxel_bits = 16);
  std::vector<uint16_t>& table() { return lut_; }  // host side
  int voxel_bits() const { return voxel_bits_; }
  // The block's function (shared with the loosely-timed module): D_n = lut[V_n >> (16 - bits)].
  static void map(const Cell& in, Cell& out, const std::vector<uint16_t>& lut, int voxel_bits) {
    out = in;
    const int shift = 16 - voxel_bits;
    for (int n = 0; n < 8; ++n) out.v[size_t(n)] = lut[size_t(in.v[size_t(n)] >> shift)];
  }
  void trace(vrw::sc::VcdTrace& tf) const { trace_ports(tf, name()); }

 private:
  bool process(const Cell& in, Cell& out) override;
  int voxel_bits_;
  std::vector<uint16_t> lut_;
};

}  // namespace vrw::rtl::virim
