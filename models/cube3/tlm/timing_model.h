// The whole Cube-3 machine as a loosely-timed TLM model: the same dataflow as
// the pin-level model (rtl_models/cube3.h), one transaction per beam
// instead of one process activation per clock, so a 512^3 frame takes
// seconds.
//
// Per beam, in the sequencer's order (rtl_models/template_sequencer.h's
// BeamSweep: PRP by PRP, slice by slice, the whole CFB or the data's beams): a b_transport beam read from the CFB
// target (n voxels, annotated with the access cycles: 1 skewed, up to n naive), then the Fast Bus transfer of ceil(n /
// width) cycles, which may not start before the beam's PRP has a ray-buffer slot (the reader frees slot p after reading
// the pair (p, p+1)); the beam's voxels are written into that slot. A discarded beam (no PRP of the frame uses it)
// needs no slot and is written nowhere. The frame ends at the later of the last pixel and the last beam's bus transfer.
// The reader (TRILIN side) reads a pair in R + 1 cycles once both PRPs are complete; the frame ends when the last pixel
// has crossed the TRILIN, ABC, shader and RPC pipeline (3 log2 n + 6 cycles after the last column). The cycle constants
// (request, access and credit latencies) are those of the pin-level blocks
// (rtl_models/latency.h), so the two agree (the tests require 1 percent; they
// are equal on the sizes tested). Contention comes from targets: the CFB target
// annotates each beam's access cycles, and the Fast Bus is a ResourceTarget
// (tlm/common/resource.h) that grants one beam at a time for ceil(n / width)
// cycles. Time is kept per unit in cycles and annotated through a
// tlm_quantumkeeper (the bench sets the global quantum); sc_time_stamp() at the
// end is the modelled frame time.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>
#include <array>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "models/cube3/rtl_models/cfb.h"
#include "models/cube3/rtl_models/template_sequencer.h"
#include "models/cube3/tlm/fast_bus_at.h"
#include "tlm/common/resource.h"

namespace vrw::tlmc::cube3 {

struct TimingParams {
  int n = 16;
  int bus_width = 1;
  double bus_mhz = 8;
  rtl::cube3::CfbMapping mapping = rtl::cube3::CfbMapping::kSkewed;
  int ray_buffer_slots = 3;
  // The Fast Bus model: false = loosely timed (a ResourceTarget, b_transport with cycle stamps,
  // the fast default); true = approximately timed (fast_bus_at.h: the four phases in simulated
  // time, one wait per phase; the same cycles).
  bool fast_bus_at = false;
  void validate(const std::string& who) const;
};

struct TimingFrame {
  rtl::cube3::SequencerFrame seq;  // templates, PRP range, data extent
  int rays = 0;                    // R: rays per plane incl. the two border rays
};

struct TimingStats {
  uint64_t frame_cycles = 0, beams = 0, discarded_beams = 0, bus_busy_cycles = 0, bus_voxels = 0;
  uint64_t credit_stall_cycles = 0, reader_wait_cycles = 0, transactions = 0, syncs = 0;
  std::array<uint64_t, 3> cfb_conflicts{0, 0, 0};
  double frame_seconds = 0, frame_rate_hz = 0, bus_utilisation = 0;
  double wall_seconds = 0;
};

class Cube3Timing : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Cube3Timing> cfb{"cfb"};  // to the CFB target
  SC_HAS_PROCESS(Cube3Timing);
  Cube3Timing(sc_core::sc_module_name name, const TimingParams& p);
  void configure(const TimingFrame& f);  // before sc_start
  bool done() const { return done_; }
  const TimingStats& stats() const { return stats_; }
  const TimingParams& params() const { return p_; }
  const vrw::tlmc::ResourceTarget& fast_bus() const { return fast_bus_; }
  const FastBusAt& fast_bus_at() const { return fast_bus_at_; }
  // The Fast Bus statistics of whichever model ran.
  vrw::tlmc::ResourceStats bus_stats() const { return p_.fast_bus_at ? fast_bus_at_.stats() : fast_bus_.total(); }

 private:
  void run();
  TimingParams p_;
  TimingFrame f_;
  bool configured_ = false, done_ = false;
  TimingStats stats_;
  std::vector<std::vector<uint16_t>> slots_;  // ray-buffer slots (the beams' destination)
  tlm_utils::simple_initiator_socket<Cube3Timing> bus_{"bus"};
  vrw::tlmc::ResourceTarget fast_bus_;  // the contention point every beam crosses
  // Approximately timed: the same bus with phases.
  tlm::tlm_sync_enum nb_transport_bw(tlm::tlm_generic_payload& tx, tlm::tlm_phase& ph, sc_core::sc_time& d);
  tlm_utils::simple_initiator_socket<Cube3Timing> bus_at_{"bus_at"};
  FastBusAt fast_bus_at_;
  sc_core::sc_event end_req_, begin_resp_;
};

}  // namespace vrw::tlmc::cube3
