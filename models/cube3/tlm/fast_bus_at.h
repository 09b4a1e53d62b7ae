// The Fast Bus as an approximately-timed TLM target (non-blocking transport, the base
// protocol's four phases), beside the loosely-timed ResourceTarget the timing model uses by
// default. A beam transfer is one transaction:
//   BEGIN_REQ  from the initiator, annotated with the delay until the beam is ready (its CFB
//              access done and its ray-buffer slot granted); it waits in a PEQ until then;
//   END_REQ    from the bus when it takes the beam: at once if idle, else when the beam before
//              it has crossed (in request order, as the bus's latches are);
//   BEGIN_RESP from the bus ceil(n / width) cycles later, when the beam's last word has crossed;
//   END_RESP   implied: the initiator completes the transaction on BEGIN_RESP (TLM_COMPLETED).
// The initiator learns the grant cycle at END_REQ and the end at BEGIN_RESP from simulated time,
// so the cycle counts come from the phases, not from a stamp. Statistics as the LT target's.
#pragma once
#include <tlm_utils/peq_with_cb_and_phase.h>
#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <string>
#include <systemc>
#include <tlm>

#include "tlm/common/resource.h"

namespace vrw::tlmc::cube3 {

struct FastBusAtParams {
  int n = 16;          // voxels per beam
  int width = 1;       // voxels per bus cycle
  double bus_mhz = 8;  // bus clock
  void validate(const std::string& who) const;
};

class FastBusAt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<FastBusAt> socket{"socket"};
  FastBusAt(sc_core::sc_module_name name, const FastBusAtParams& p);
  const vrw::tlmc::ResourceStats& stats() const { return stats_; }
  uint64_t free_at() const { return free_; }  // cycle the bus is free again

 private:
  tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload& tx, tlm::tlm_phase& ph, sc_core::sc_time& d);
  void peq_cb(tlm::tlm_generic_payload& tx, const tlm::tlm_phase& ph);
  void grant(tlm::tlm_generic_payload& tx);
  uint64_t now_cycles() const;
  FastBusAtParams p_;
  sc_core::sc_time T_;
  tlm_utils::peq_with_cb_and_phase<FastBusAt> peq_;
  std::deque<tlm::tlm_generic_payload*> queue_;
  bool busy_ = false;
  uint64_t free_ = 0, ready_ = 0;
  vrw::tlmc::ResourceStats stats_;
};

}  // namespace vrw::tlmc::cube3
