// Base of a machine's host interface: a TLM-2.0 target with an address map over the machine's
// host side. The derived interface implements access() (decode through map_, move the data, or
// refuse(tx, error) with the model's reason); this base counts transactions and bytes, and
// annotates the host-link time of every access: latency + ceil(bytes / bytes_per_cycle) cycles
// of the link clock (loosely timed). Debug transport is read-only (a debugger never starts a
// frame or writes a memory) unless the model lets its host load memories through it in zero
// simulated time (`debug_writes`; the bytes are counted, the link time is not simulated).
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>

#include "tlm/common/address_map.h"

namespace vrw::tlmc {

struct HostLinkParams {
  double clock_mhz = 33;         // a VME/PCI-class host bus
  unsigned bytes_per_cycle = 4;  // link width
  unsigned latency = 2;          // cycles per transaction
  void validate(const std::string& who) const;
};

struct HostLinkStats {
  uint64_t transactions = 0, bytes_written = 0, bytes_read = 0, errors = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(HostLinkStats, transactions, bytes_written, bytes_read, errors)

class HostTarget : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<HostTarget> socket{"socket"};
  const HostLinkStats& stats() const { return stats_; }
  const AddressMap& address_map() const { return map_; }
  const HostLinkParams& link() const { return link_; }

 protected:
  HostTarget(sc_core::sc_module_name name, const HostLinkParams& link, bool debug_writes = false);
  // Moves the data of `tx` (its address decoded through map_) and returns the TLM status.
  virtual tlm::tlm_response_status access(tlm::tlm_generic_payload& tx) = 0;
  AddressMap map_;

 private:
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& tx);
  HostLinkParams link_;
  bool debug_writes_;
  HostLinkStats stats_;
};

}  // namespace vrw::tlmc
