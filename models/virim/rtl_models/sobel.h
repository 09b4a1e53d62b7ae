// VIRIM's gradient hardware (Section 3.2, Eq. 1): X and Y gradients by 2D Sobel filters in
// each resampled slice, on line buffers. The interpolated densities arrive slice by slice,
// row by row (rows r = 0..R-1 = planes v0-1..v1), columns u = -1..W. Three row buffers of W+2
// densities (the two previous rows and the one filling) hold the window: when the density at
// (r, u) arrives, the 3x3 window centred at (r-1, u-1) is complete, and for an interior centre
// the block emits the bus word (density at the centre, Gx, Gy). Bit-accurate (the golden's
// sobel.h): S = integer stencil sum, G = clamp((S + 2^(2+e)) >> (3+e), grad_bits signed),
// e = density_bits - grad_bits; Gx along +u, Gy along +v.
#pragma once
#include <cstdint>
#include <vector>

#include "models/virim/rtl_models/pipe_stage.h"
#include "models/virim/rtl_models/types.h"

namespace vrw::rtl::virim {

class Sobel : public PipeStage<uint16_t, BusWord> {
 public:
  Sobel(sc_core::sc_module_name name, int density_bits = 16, int grad_bits = 16);
  void configure(int width, int rows);  // W columns (plus 2 border), R rows per slice
  // One window d[row][col] (row 0 = v-1, col 0 = u-1).
  static void window(const int32_t d[3][3], int density_bits, int grad_bits, int16_t& gx, int16_t& gy);
  void trace(vrw::sc::VcdTrace& tf) const { trace_ports(tf, name()); }

 private:
  bool process(const uint16_t& in, BusWord& out) override;
  void reset_state() override { r_ = 0, u_ = 0; }
  int db_, gb_, W_ = 1, R_ = 3;
  int r_ = 0, u_ = 0;  // position of the next input in the slice (u_ from 0 = column -1)
  std::vector<uint16_t> lines_[3];
};

}  // namespace vrw::rtl::virim
