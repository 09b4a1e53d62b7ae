// The skeleton's host interface: a TLM-2.0 target over the machine's host side, decoded through
// an AddressMap, every access annotated with host-link time from a Resource (the link is a
// contention point: one transaction at a time).
//   control   +0 CTRL (write 1: start)  +4 STATUS (bit 0 busy, bit 1 done)  +8/+12 frame cycles
//   registers the RegisterLayout words
//   input     16-bit voxels, word w lane l at 2*(w*lanes + l)
//   output    the same layout, read only
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>

#include "models/passthrough/rtl_models/machine.h"
#include "tlm/common/address_map.h"
#include "tlm/common/resource.h"

namespace vrw::tlmc::passthrough {

struct HostLinkStats {
  uint64_t transactions = 0, bytes = 0, errors = 0, wait_cycles = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(HostLinkStats, transactions, bytes, errors, wait_cycles)

class HostInterface : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<HostInterface> socket{"socket"};
  HostInterface(sc_core::sc_module_name name, rtl::passthrough::Machine& m, const ResourceParams& link);
  const AddressMap& address_map() const { return map_; }
  HostLinkStats stats() const;

 private:
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
  tlm::tlm_response_status access(tlm::tlm_generic_payload& tx);
  rtl::passthrough::Machine& m_;
  ResourceParams link_;
  Resource link_res_;
  AddressMap map_;
  HostLinkStats stats_;
};

}  // namespace vrw::tlmc::passthrough
