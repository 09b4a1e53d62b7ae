#include "tlm/common/host_target.h"

#include <cmath>

#include "reference/error.h"

namespace vrw::tlmc {

void HostLinkParams::validate(const std::string& who) const {
  if (!(clock_mhz > 0) || !std::isfinite(clock_mhz) || clock_mhz > 1e5)
    throw param_error(who + ": host link clock must be between 0 and 100000 MHz");
  if (bytes_per_cycle == 0) throw param_error(who + ": host link width must be at least one byte");
}

namespace {
const HostLinkParams& validated(const HostLinkParams& p, const std::string& who) {
  p.validate(who);
  return p;
}
}  // namespace

HostTarget::HostTarget(sc_core::sc_module_name name, const HostLinkParams& link, bool debug_writes)
    : sc_module(name),
      map_(std::string(this->name())),
      link_(validated(link, std::string(this->name()))),
      debug_writes_(debug_writes) {
  socket.register_b_transport(this, &HostTarget::b_transport);
  socket.register_transport_dbg(this, &HostTarget::transport_dbg);
}

void HostTarget::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const tlm::tlm_response_status st = access(tx);
  tx.set_response_status(st);
  ++stats_.transactions;
  if (st != tlm::TLM_OK_RESPONSE) {
    ++stats_.errors;
    return;
  }
  const unsigned len = tx.get_data_length();
  (tx.is_write() ? stats_.bytes_written : stats_.bytes_read) += len;
  const sc_core::sc_time period(1e6 / link_.clock_mhz, sc_core::SC_PS);
  delay += period * double(link_.latency + (len + link_.bytes_per_cycle - 1) / link_.bytes_per_cycle);
}

unsigned HostTarget::transport_dbg(tlm::tlm_generic_payload& tx) {
  if (tx.is_write() && !debug_writes_) return 0;
  tx.set_byte_enable_ptr(nullptr);
  if (access(tx) != tlm::TLM_OK_RESPONSE) return 0;
  (tx.is_write() ? stats_.bytes_written : stats_.bytes_read) += tx.get_data_length();
  return tx.get_data_length();
}

}  // namespace vrw::tlmc
