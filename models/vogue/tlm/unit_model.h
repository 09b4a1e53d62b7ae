// One VOGUE unit as a loosely-timed TLM model: the same dataflow and arithmetic as the
// pin-level unit (rtl_models/vogue.h), one VoluMem transaction per access instead of one
// process activation per clock, so a 512^3 frame takes seconds to simulate.
//
// Per ray, per point, in the ASQ's order: the point waits for a REX window credit (freed when
// REX took the window D points earlier), its 1, 4 or 7 accesses go to the VoluMem target
// (tlm/volumem_target.h), whose banks are the contention points and give each access its
// start and end cycle; the window reaches REX one clock after its last access, REX takes it
// when its unit is free (8 clocks per window in the stencil mode), and the sample leaves COMET
// a fixed pipeline latency later. COMET's early termination reaches the ASQ one clock after
// COMET, so points issued before that are wasted, as in the pin-level unit. Every latency is
// from rtl_models/timing.h, the ones the pin-level blocks use; the data path uses the same
// cores (rex_reconstruct, lut_classify, colossus_shade, CometCore), so the frame buffer is the
// pin-level unit's, bit for bit, and the cycle count equal to it (tests: within 1 percent).
// Time is kept in unit clocks and annotated through a tlm_quantumkeeper.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <memory>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"

namespace vrw::tlmc::vogue {

struct UnitModelStats {
  uint64_t frame_cycles = 0, rays = 0, points = 0, accesses = 0, terminated_rays = 0, points_skipped = 0;
  uint64_t credit_wait_cycles = 0, memory_wait_cycles = 0, rex_busy_cycles = 0, transactions = 0, syncs = 0;
  double wall_seconds = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(UnitModelStats, frame_cycles, rays, points, accesses, terminated_rays,
                                   points_skipped, credit_wait_cycles, memory_wait_cycles, rex_busy_cycles,
                                   transactions, syncs, wall_seconds)

// The blocks' arithmetic configured from a frame, as the pin-level unit configures its blocks at
// start; the unit model and the multi-unit model both run their points through it.
struct UnitDatapath {
  rtl::vogue::RexParams rp;
  rtl::vogue::RexFrame rf;
  rtl::vogue::LutParams lp;
  rtl::vogue::LutFrame lf;
  rtl::vogue::ColossusFrame cf;
  std::vector<rtl::vogue::ColossusParams> cps;
  rtl::vogue::CometFrame mf;
};
UnitDatapath unit_datapath(const rtl::vogue::VogueParams& p, const rtl::vogue::VogueFrame& f);

class UnitModel : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<UnitModel> volumem{"volumem"};
  SC_HAS_PROCESS(UnitModel);
  UnitModel(sc_core::sc_module_name name, const rtl::vogue::VogueParams& p);
  // The decoded frame and ray table (what the pin-level unit decodes from the host's words).
  void configure(const rtl::vogue::VogueFrame& f, std::vector<rtl::vogue::RayEntry> rays);
  bool done() const { return done_; }
  const UnitModelStats& stats() const { return stats_; }
  const std::vector<int32_t>& frame_buffer() const { return fb_; }
  const rtl::vogue::CometStats& comet_stats() const { return comet_->stats; }

 private:
  void run();
  rtl::vogue::VogueParams p_;
  rtl::vogue::VogueFrame f_;
  std::vector<rtl::vogue::RayEntry> rays_;
  bool configured_ = false, done_ = false;
  UnitModelStats stats_;
  std::vector<int32_t> fb_;
  std::unique_ptr<rtl::vogue::CometCore> comet_;
};

}  // namespace vrw::tlmc::vogue
