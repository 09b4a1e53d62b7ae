#include "tlm/common/resource.h"

#include <cmath>

namespace vrw::tlmc {

void ResourceParams::validate(const std::string& who) const {
  if (!(clock_mhz > 0) || !std::isfinite(clock_mhz) || clock_mhz > 1e5)
    throw param_error(who + ": clock " + std::to_string(clock_mhz) + " MHz must be between 0 and 100000");
  if (bytes_per_cycle == 0) throw param_error(who + ": bytes per cycle must be at least 1");
}

ResourceTarget::ResourceTarget(sc_core::sc_module_name name, const ResourceParams& p, size_t banks,
                               std::function<size_t(uint64_t)> bank_of)
    : sc_module(name), p_(p), res_(banks), bank_of_(std::move(bank_of)) {
  p_.validate(this->name());
  if (banks == 0) throw param_error(std::string(this->name()) + ": at least one bank");
  if (banks > 1 && !bank_of_) throw param_error(std::string(this->name()) + ": banks need an address decode");
  socket.register_b_transport(this, &ResourceTarget::b_transport);
}

ResourceStats ResourceTarget::total() const {
  ResourceStats t;
  for (const auto& r : res_) {
    const auto& s = r.stats();
    t.grants += s.grants, t.busy_cycles += s.busy_cycles, t.wait_cycles += s.wait_cycles, t.bytes += s.bytes;
    t.max_wait = std::max(t.max_wait, s.max_wait);
  }
  return t;
}

void ResourceTarget::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const size_t b = bank_of_ ? bank_of_(tx.get_address()) : 0;
  if (b >= res_.size()) {
    tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  const sc_core::sc_time T = p_.period();
  CycleStamp* stamp = nullptr;
  tx.get_extension(stamp);
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const uint64_t ready = stamp ? stamp->ready : uint64_t(std::ceil((now + delay) / T - 1e-9));
  const uint64_t len = tx.get_data_length();
  const uint64_t start = res_[b].acquire(ready, p_.service(len), len);
  const uint64_t end = start + p_.service(len);
  if (stamp) stamp->start = start, stamp->end = end;
  const sc_core::sc_time done = T * double(end);
  if (done > now + delay) delay = done - now;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace vrw::tlmc
