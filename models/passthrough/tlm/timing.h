// The skeleton's loosely-timed twin: the same frame as transactions. Each word is one
// transaction through the Scaler as a contention point (ResourceTarget: one word per clock),
// ready when the reader would drive it; the frame ends the blocks' latencies (latency.h) after
// the last word. Equal to the pin-level machine's cycles by construction of the shared
// constants, and checked by a test.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>
#include <systemc>
#include <tlm>

#include "tlm/common/resource.h"

namespace vrw::tlmc::passthrough {

struct TimingParams {
  int lanes = 4;
  uint32_t words = 0;
  double clock_mhz = 100;
  void validate(const std::string& who) const;
};

class PassthroughTiming : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(PassthroughTiming);
  PassthroughTiming(sc_core::sc_module_name name, const TimingParams& p);
  bool done() const { return done_; }
  uint64_t frame_cycles() const { return frame_cycles_; }
  const ResourceTarget& scaler() const { return scaler_; }

 private:
  void run();
  TimingParams p_;
  tlm_utils::simple_initiator_socket<PassthroughTiming> socket_{"socket"};
  ResourceTarget scaler_;
  bool done_ = false;
  uint64_t frame_cycles_ = 0;
};

}  // namespace vrw::tlmc::passthrough
