// VOGUE's latency constants, in clocks of the unit's one clock: the pin-level blocks
// (rtl_models/) and the loosely-timed unit model (tlm/unit_model.h) both take their timing from
// here, so the two cannot drift apart. The paper gives no cycle figures; every value below is
// our choice, written with its reason.
#pragma once

namespace vrw::rtl::vogue {

// ASQ: one clock to load a ray's parameters (P0, DP, count, cue ramp) from the ray table
// before its first point; no request is issued in that clock. (A double-buffered ray register
// would hide it; the paper's ASQ "obtains all ray parameters from the host", so we keep it.)
constexpr int kAsqRaySetupCycles = 1;

// VoluMem: an access of eight voxels holds each bank for `bank_cycle` clocks per voxel it
// serves there (1 per bank with the parity mapping); the eight voxels are registered at the
// end of the access, so REX sees them one clock after the last bank cycle.
constexpr int kVoluMemDefaultBankCycle = 1;

// REX: the window FIFO between VoluMem and the reconstruction unit holds this many complete
// sample neighbourhoods; the ASQ holds one credit per slot (a credit loop, like a ready that
// reaches back over the memory latency).
constexpr int kRexDefaultWindows = 8;
// REX: the Eq. 2 stencil unit evaluates the three weighted sums of this many cell corners per
// clock (30 voxel terms per corner). One corner per clock makes the 7-access mode REX-bound at
// 8 clocks per sample (the memory needs 7): see docs in the bench (Table 2).
constexpr int kRexDefaultStencilCornersPerClock = 1;
// REX: clocks from popping a window to the sample value, gradient and |G| on its output
// (interpolation tree, width shift and scaling, square root).
constexpr int kRexLatency = 3;

// LUTs: one clock (synchronous RAMs addressed by value and |G|).
constexpr int kLutLatency = 1;
// COLOSSUS: clocks per cascaded unit (normalisation, dot products, power table).
constexpr int kColossusLatency = 2;
// COMET: one clock (accumulate, compare with the ERT threshold, write the pixel).
constexpr int kCometLatency = 1;

// REX clocks a window occupies the reconstruction unit in a gradient mode (1, 1, 8/corners).
inline int rex_occupancy(int accesses, int stencil_corners_per_clock) {
  return accesses == 7 ? (8 + stencil_corners_per_clock - 1) / stencil_corners_per_clock : 1;
}

}  // namespace vrw::rtl::vogue
