// One VOGUE unit as a loosely-timed TLM model: the same dataflow, latencies and arithmetic as the
// pin-level unit (rtl_models/vogue.h), run by the unit pipeline (tlm/unit_pipeline.h) one ray at a
// time instead of one process activation per clock, so a 512^3 frame takes seconds to simulate.
// VoluMem is the unit's TLM target (tlm/volumem_target.h); its banks are the contention points.
// The frame buffer is the pin-level unit's, bit for bit, and the cycle count equal to it (tests:
// within 1 percent; equal on every frame they run). Time is kept in unit clocks and annotated
// through a tlm_quantumkeeper once per ray (temporal decoupling: the global quantum).
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <memory>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/tlm/unit_pipeline.h"
#include "models/vogue/tlm/volumem_target.h"

namespace vrw::tlmc::vogue {

struct UnitModelStats {
  uint64_t frame_cycles = 0, rays = 0, points = 0, accesses = 0, terminated_rays = 0, points_skipped = 0;
  uint64_t credit_wait_cycles = 0, memory_wait_cycles = 0, rex_busy_cycles = 0;
  uint64_t syncs = 0;                        // quantum-keeper synchronisations (one wait each)
  double wall_seconds = 0, cpu_seconds = 0;  // the frame's wall and CPU time
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(UnitModelStats, frame_cycles, rays, points, accesses, terminated_rays,
                                   points_skipped, credit_wait_cycles, memory_wait_cycles, rex_busy_cycles, syncs,
                                   wall_seconds, cpu_seconds)

class UnitModel : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<UnitModel> volumem{"volumem"};
  SC_HAS_PROCESS(UnitModel);
  UnitModel(sc_core::sc_module_name name, const rtl::vogue::VogueParams& p);
  // Binds the socket to the unit's VoluMem and takes its access interface (VoluMemTarget::serve,
  // what the socket's b_transport wraps), as an initiator takes a DMI pointer.
  void bind(VoluMemTarget& mem);
  // The decoded frame and ray table (what the pin-level unit decodes from the host's words).
  void configure(const rtl::vogue::VogueFrame& f, std::vector<rtl::vogue::RayEntry> rays);
  bool done() const { return done_; }
  const UnitModelStats& stats() const { return stats_; }
  const std::vector<int32_t>& frame_buffer() const { return fb_; }
  const rtl::vogue::CometStats& comet_stats() const { return pipe_->comet().stats; }

 private:
  void run();
  rtl::vogue::VogueParams p_;
  rtl::vogue::VogueFrame f_;
  std::vector<rtl::vogue::RayEntry> rays_;
  bool configured_ = false, done_ = false;
  UnitModelStats stats_;
  std::vector<int32_t> fb_;
  std::unique_ptr<UnitPipeline> pipe_;
};

}  // namespace vrw::tlmc::vogue
