#include "models/cube3/tlm/cfb_target.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vrw::tlmc::cube3 {

void CfbTargetParams::validate(const std::string& who) const {
  rtl::cube3::CfbParams{n, mapping}.validate(who);
  if (!(clock_mhz > 0) || !std::isfinite(clock_mhz)) throw param_error(who + ": clock must be positive");
}

namespace {
const CfbTargetParams& validated(const CfbTargetParams& p, const char* who) {
  p.validate(who);
  return p;
}
}  // namespace

CfbTarget::CfbTarget(sc_core::sc_module_name name, const CfbTargetParams& p)
    : sc_module(name), p_(validated(p, this->name())), mem_(this->name(), p.n, p.mapping) {
  count_.assign(size_t(p_.n), 0);
  socket.register_b_transport(this, &CfbTarget::b_transport);
}

void CfbTarget::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const int n = p_.n;
  const uint64_t a = tx.get_address();
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const sc_core::sc_time T(1e6 / p_.clock_mhz, sc_core::SC_PS);
  if (a >= kCfbVoxels && a < kCfbVoxels + 2ull * n * n * n && (a - kCfbVoxels) % 2 == 0 && len % 2 == 0 &&
      (a - kCfbVoxels) + len <= 2ull * n * n * n) {
    const uint64_t i0 = (a - kCfbVoxels) / 2;
    for (unsigned o = 0; o < len; o += 2) {
      const uint64_t i = i0 + o / 2;
      int k, w;
      mem_.map(int(i % n), int((i / n) % n), int(i / (uint64_t(n) * n)), k, w);
      uint16_t v;
      if (tx.is_write())
        std::memcpy(&v, d + o, 2), mem_.write(k, w, v);
      else
        v = mem_.read(k, w), std::memcpy(d + o, &v, 2);
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  if (a >= kCfbBeams && tx.is_read() && len == unsigned(2 * n) && (a - kCfbBeams) % (2ull * n) == 0) {
    const uint64_t b = (a - kCfbBeams) / (2ull * n);
    const int axis = int(b / (uint64_t(n) * n)), c0 = int((b / n) % n), c1 = int(b % n);
    if (axis > 2) {
      tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
      return;
    }
    std::fill(count_.begin(), count_.end(), 0);
    int distinct = 0, most = 0;
    for (int pos = 0; pos < n; ++pos) {
      int k, w;
      mem_.beam_map(axis, c0, c1, pos, k, w);
      if (count_[size_t(k)]++ == 0) ++distinct;
      most = std::max(most, count_[size_t(k)]);
      const uint16_t v = mem_.word(k, w);
      std::memcpy(d + 2 * pos, &v, 2);
    }
    ++beams[size_t(axis)];
    conflicts[size_t(axis)] += uint64_t(n - distinct);
    conflict_cycles[size_t(axis)] += uint64_t(most - 1);
    last_cycles_ = most;
    delay += T * double(most);
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

}  // namespace vrw::tlmc::cube3
