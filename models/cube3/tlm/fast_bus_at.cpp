#include "models/cube3/tlm/fast_bus_at.h"

#include <cmath>

namespace vrw::tlmc::cube3 {

void FastBusAtParams::validate(const std::string& who) const {
  if (n < 1 || width < 1 || width > n) throw param_error(who + ": bus width must be 1..n voxels per cycle");
  if (!(bus_mhz > 0) || !std::isfinite(bus_mhz)) throw param_error(who + ": bus clock must be positive");
}

namespace {
const FastBusAtParams& validated(const FastBusAtParams& p, const std::string& who) {
  p.validate(who);
  return p;
}
}  // namespace

FastBusAt::FastBusAt(sc_core::sc_module_name name, const FastBusAtParams& p)
    : sc_module(name),
      p_(validated(p, std::string(name))),
      T_(1e6 / p.bus_mhz, sc_core::SC_PS),
      peq_(this, &FastBusAt::peq_cb) {
  socket.register_nb_transport_fw(this, &FastBusAt::nb_transport_fw);
}

uint64_t FastBusAt::now_cycles() const { return uint64_t(std::llround(sc_core::sc_time_stamp() / T_)); }

tlm::tlm_sync_enum FastBusAt::nb_transport_fw(tlm::tlm_generic_payload& tx, tlm::tlm_phase& ph, sc_core::sc_time& d) {
  if (ph == tlm::BEGIN_REQ) {
    peq_.notify(tx, ph, d);  // the beam is ready after d
    return tlm::TLM_ACCEPTED;
  }
  if (ph == tlm::END_RESP) return tlm::TLM_COMPLETED;
  throw Error(kExitInternal, std::string(name()) + ": unexpected phase from the initiator");
}

void FastBusAt::grant(tlm::tlm_generic_payload& tx) {
  busy_ = true;
  const uint64_t start = now_cycles(), service = uint64_t((p_.n + p_.width - 1) / p_.width);
  stats_.wait_cycles += start - ready_;
  ++stats_.grants;
  stats_.busy_cycles += service;
  stats_.bytes += tx.get_data_length();
  free_ = start + service;
  tlm::tlm_phase ph = tlm::END_REQ;
  sc_core::sc_time d = sc_core::SC_ZERO_TIME;
  socket->nb_transport_bw(tx, ph, d);                      // the bus has taken the beam
  peq_.notify(tx, tlm::BEGIN_RESP, T_ * double(service));  // its last word crosses then
}

void FastBusAt::peq_cb(tlm::tlm_generic_payload& tx, const tlm::tlm_phase& ph) {
  if (ph == tlm::BEGIN_REQ) {
    ready_ = now_cycles();
    if (busy_)
      queue_.push_back(&tx);
    else
      grant(tx);
    return;
  }
  // BEGIN_RESP: the transfer is done; the next beam in order may take the bus in this cycle.
  busy_ = false;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
  tlm::tlm_phase resp = tlm::BEGIN_RESP;
  sc_core::sc_time d = sc_core::SC_ZERO_TIME;
  socket->nb_transport_bw(tx, resp, d);  // the initiator completes it (TLM_COMPLETED)
  if (!queue_.empty()) {
    tlm::tlm_generic_payload* next = queue_.front();
    queue_.pop_front();
    grant(*next);
  }
}

}  // namespace vrw::tlmc::cube3
