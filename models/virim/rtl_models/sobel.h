// VIRIM's gradient hardware (Section 3.2, Eq. 1): X and Y gradients by 2D Sobel filters in
// each resampled slice, on line buffers. The interpolated densities arrive slice by slice,
// row by row (rows r = 0..R-1 = planes v0-1..v1), columns u = -1..W. Three row buffers of W+2
// densities (the two previous rows and the one filling) hold the window: when the density at
// (r, u) arrives, the 3x3 window centred at (r-1, u-1) is complete, and for an interior centre
// the block emits the bus word (density at the centre, Gx, Gy) with its plane r-2 (the bus's
// select). Bit-accurate (the golden's sobel.h): S = integer stencil sum,
// G = clamp((S + 2^(2+e)) >> (3+e), grad_bits signed), e = density_bits - grad_bits;
// Gx along +u, Gy along +v.
//
// Per-ray entry and exit (clip()): the block walks the same (slice, row, column) grid as the
// address generator, reading the ray memory's ranges (a second read port): a position outside
// its ray's gen_lo..gen_hi gets no input, so the block writes the outside density into its
// line buffer there itself, in no time, and emits a word only for a centre inside its ray's
// word_lo..word_hi. Open choice: a word whose window completes at a skipped position (the
// host's tables never ask for one: a ray generates the words of its 3x3 neighbourhood) is
// emitted at the next edge with room, one per clock, in_ready low meanwhile.
#pragma once
#include <cstdint>
#include <vector>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/pipe_stage.h"
#include "models/virim/rtl_models/types.h"

namespace vrw::rtl::virim {

class Sobel : public PipeStage<uint16_t, PlaneWord> {
 public:
  Sobel(sc_core::sc_module_name name, int density_bits = 16, int grad_bits = 16);
  void configure(int width, int rows);  // W columns (plus 2 border), R rows per slice; no clipping
  // Per-ray entry and exit for the frame configured last: the ray memory ((W+2) x R, read
  // during the frame), the slices K and the outside density.
  void clip(const std::vector<RayRegisters>& rays, int slices, uint16_t outside);
  // One window d[row][col] (row 0 = v-1, col 0 = u-1).
  static void window(const int32_t d[3][3], int density_bits, int grad_bits, int16_t& gx, int16_t& gy);
  void trace(vrw::sc::VcdTrace& tf) const { trace_ports(tf, name()); }

 private:
  bool process(const uint16_t& in, PlaneWord& out) override;
  bool own(PlaneWord& out) override;
  void reset_state() override { k_ = -1, r_ = 0, u_ = 0, owes_ = false; }
  bool due() const;  // the window completed at the cursor gives a word
  void emit(PlaneWord& out) const;
  void step();  // the cursor to the next position
  void skip();  // with clipping: fill positions with no input, up to one that owes a word
  int db_, gb_, W_ = 1, R_ = 3, K_ = 1;
  int k_ = -1, r_ = 0, u_ = 0;                       // the cursor: position of the next input (u_ from 0 = column -1)
  const std::vector<RayRegisters>* rays_ = nullptr;  // clipping on
  uint16_t outside_ = 0;
  std::vector<uint16_t> lines_[3];
};

}  // namespace vrw::rtl::virim
