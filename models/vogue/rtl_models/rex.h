// REX, the reconstructor and extractor (Section 4.1): "performs the tri-linear reconstruction
// and computes the gradient and gradient magnitude in all rendering modes".
//
// Input: the octets of a point's 1, 4 or 7 accesses, in order; they fill a 4x4x4 window
// (offsets -1..2 around the cell). A complete window enters the window FIFO (one ASQ credit per
// slot; `win_free` pulses when the reconstruction unit takes one). The unit computes, in the
// golden's integer arithmetic (reference/image_order_fixed.h, stages 4-6):
//   S   tri-linear, lerp(a,b,w) = a + (((b-a)*w + 2^(W-1)) >> W) along x, y, z
//   G   fast:     2*(face differences) of the cell, bilinear over the other two weights
//       central4: V(+1) - V(-1) at the eight corners, tri-linear
//       stencil7: Eq. 2 with doubled weights at the corners, tri-linear, then *10923 >> 16 (/6)
//       then >> (V+2-grad_bits), clamped to grad_bits signed, and (g*AX + 2^13) >> 14 per axis
//   |G| floor(sqrt(gx^2+gy^2+gz^2)), a bit-serial integer square root
// Timing: one window per clock in the fast and central4 modes; the stencil unit evaluates
// `stencil_corners_per_clock` corners per clock, so a stencil7 window holds it 8/c clocks
// (timing.h). The result leaves kRexLatency clocks after the unit is done with the window.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <systemc>
#include <utility>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/types.h"
#include "reference/render_params.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::vogue {

struct RexParams {
  int voxel_bits = 16, weight_bits = 8, grad_bits = 18;
  int windows = 8;
  int stencil_corners_per_clock = 1;
  void validate(const std::string& who) const;
};

struct RexFrame {
  GradientMode gradient = GradientMode::kFast;
  std::array<int64_t, 3> axis_scale{1 << 14, 1 << 14, 1 << 14};
};

struct RexStats {
  uint64_t octets = 0, windows = 0, busy_cycles = 0, max_fifo = 0;
  uint64_t starved_cycles = 0;  // the unit was free and no window was complete
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RexStats, octets, windows, busy_cycles, max_fifo, starved_cycles)

uint64_t bit_serial_sqrt(uint64_t x);  // floor(sqrt(x)), two result bits per step
// The same result from the host's floating-point square root and an exact integer correction
// (equal to bit_serial_sqrt for every x, test VogueRex.SquareRootsAgree): what rex_reconstruct
// computes |G| with, so the model does not loop over result bits for every sample.
uint64_t floor_sqrt(uint64_t x);

// The reconstruction unit's arithmetic (the untimed core the pin-level REX and the TLM unit
// model share): a complete 4x4x4 window (voxel_bits values) -> S, G, |G| (value_only: S alone,
// for a consumer that reads nothing else).
constexpr int window_index(int dx, int dy, int dz) { return (dz + 1) * 16 + (dy + 1) * 4 + (dx + 1); }
void rex_reconstruct(const RexParams& p, const RexFrame& f, const int32_t win[64], const SampleTag& tag, RexSample& r,
                     bool value_only = false);

class REX : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<Octet> in{"in"};
  sc_core::sc_out<bool> win_free{"win_free"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<RexSample> out{"out"};

  REX(sc_core::sc_module_name name, const RexParams& p);
  void configure(const RexFrame& f);
  const RexStats& stats() const { return stats_; }
  int occupancy() const;  // clocks per window in the configured mode
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  struct Window {
    SampleTag tag;
    int32_t v[64] = {};  // [(z+1)*16 + (y+1)*4 + (x+1)], voxel_bits values
  };
  void tick();
  RexParams p_;
  RexFrame f_;
  int accesses_ = 1;
  RexStats stats_;
  uint64_t edge_ = 0, next_pop_ = 0;
  Window assembly_;
  std::deque<Window> fifo_;
  std::deque<std::pair<uint64_t, RexSample>> outq_;  // (edge written, value)
  RexSample out_reg_;
};

}  // namespace vrw::rtl::vogue
