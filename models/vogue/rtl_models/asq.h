// ASQ, the address sequencer (Section 4.1): "after having obtained all ray parameters from the
// host, the address sequencer sequentially generates all ray points. For each of them, up to
// seven sets of eight addresses are passed to the memory system."
//
// Per ray (one entry of the ray table the host loaded): P_0 = P0, P_k+1 = P_k + DP per axis in
// pos_frac_bits fixed point (equal to P0 + k*DP, the golden's stage 1), and the depth-cue ramp
// cue_k the same way. Per point: the cell's base voxel floor(P) and the weights (stage 2), then
// 1, 4 or 7 accesses of eight voxel coordinates (types.h: access_offset) on the request port.
//
// Flow control: the request is valid/ready with VoluMem (registered ready). The first access of
// a point also needs a REX window credit (one per slot of REX's window FIFO; `win_free` returns
// one), so the ASQ never runs ahead of the reconstruction unit. Early ray termination: COMET
// reports the ray on `term_valid/term_ray`; the ASQ stops that ray at its next point boundary
// (points already in flight are discarded by COMET, counted there).
#pragma once
#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/registers.h"
#include "models/vogue/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::vogue {

struct AsqParams {
  int pos_frac_bits = 16, weight_bits = 8;
  int windows = 8;  // REX window credits
  void validate(const std::string& who) const;
};

struct AsqStats {
  uint64_t rays = 0, points = 0, accesses = 0;
  uint64_t setup_cycles = 0;                         // clocks loading ray parameters
  uint64_t credit_stall_cycles = 0;                  // a point waited for a REX window (REX bound)
  uint64_t memory_stall_cycles = 0;                  // a request waited for VoluMem (bank busy)
  uint64_t terminated_rays = 0, points_skipped = 0;  // by early ray termination
  uint64_t busy_cycles = 0;                          // clocks from start to the last request
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AsqStats, rays, points, accesses, setup_cycles, credit_stall_cycles,
                                   memory_stall_cycles, terminated_rays, points_skipped, busy_cycles)

class ASQ : public ClockedBlock {
 public:
  sc_core::sc_in<bool> start{"start"};
  sc_core::sc_out<bool> req_valid{"req_valid"};
  sc_core::sc_in<bool> req_ready{"req_ready"};
  sc_core::sc_out<AccessReq> req{"req"};
  sc_core::sc_in<bool> win_free{"win_free"};  // REX freed a window slot
  sc_core::sc_in<bool> term_valid{"term_valid"};
  sc_core::sc_in<int> term_ray{"term_ray"};
  sc_core::sc_out<bool> done{"done"};  // every ray issued
  sc_core::sc_out<uint64_t> points_issued{"points_issued"};

  ASQ(sc_core::sc_module_name name, const AsqParams& p);
  // Frame configuration (decoded from the ray table at start).
  void configure(int accesses, std::vector<RayEntry> rays);
  const AsqStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  void next_ray();
  void load_ray();
  void build(AccessReq& r) const;

  AsqParams p_;
  int accesses_ = 1;
  std::vector<RayEntry> rays_;
  AsqStats stats_;
  enum State : int { kIdle = 0, kLoad = 1, kIssue = 2, kDone = 3 };
  int state_ = kIdle;
  int ray_ = 0, k_ = 0, a_ = 0, credits_ = 0;
  bool terminate_ = false, valid_ = false;
  int64_t P_[3] = {0, 0, 0}, cue_ = 0;
  AccessReq out_;
};

}  // namespace vrw::rtl::vogue
