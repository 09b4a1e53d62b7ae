#include "models/vogue/tlm/volumem_target.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vrw::tlmc::vogue {

using rtl::vogue::volumem_map;

VoluMemTarget::VoluMemTarget(sc_core::sc_module_name name, const rtl::vogue::VoluMemParams& p, double clock_mhz)
    : sc_module(name), p_(p), T_(1e6 / clock_mhz, sc_core::SC_PS) {
  p_.validate(this->name());
  mem_ = BankedStorage<uint16_t>(std::string(this->name()), 8, p_.words_per_bank());
  socket.register_b_transport(this, &VoluMemTarget::b_transport);
}

rtl::vogue::VoluMemStats VoluMemTarget::stats() const {
  rtl::vogue::VoluMemStats s = st_;
  s.busy_cycles = port_.stats().busy_cycles;
  return s;
}

void VoluMemTarget::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const uint64_t a = tx.get_address();
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const auto& dims = p_.dims;
  const uint64_t nvox = uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]);
  if (a >= kVoxels && a - kVoxels < 2 * nvox && (a - kVoxels) % 2 == 0 && len % 2 == 0 &&
      len <= 2 * nvox - (a - kVoxels)) {
    const uint64_t i0 = (a - kVoxels) / 2, nx = uint64_t(dims[0]), nxy = nx * uint64_t(dims[1]);
    for (unsigned o = 0; o < len; o += 2) {
      const uint64_t i = i0 + o / 2;
      int b;
      size_t w;
      volumem_map(p_, int(i % nx), int((i / nx) % uint64_t(dims[1])), int(i / nxy), b, w);
      uint16_t v;
      if (tx.is_write())
        std::memcpy(&v, d + o, 2), mem_.write(size_t(b), w, v), ++st_.host_writes;
      else
        v = mem_.read(size_t(b), w), std::memcpy(d + o, &v, 2), ++st_.host_reads;
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  if (a != kAccess || len != sizeof(VoxelAccess) || !tx.is_read()) {
    tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  VoxelAccess& acc = *reinterpret_cast<VoxelAccess*>(d);
  CycleStamp* stamp = nullptr;
  tx.get_extension(stamp);
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const uint64_t ready = stamp ? stamp->ready : uint64_t(std::ceil((now + delay) / T_ - 1e-9));
  int count[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int n = 0; n < 8; ++n) {
    const int x = acc.x[n], y = acc.y[n], z = acc.z[n];
    if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) {
      acc.v[n] = 0;
      ++st_.zero_lanes;
      continue;
    }
    int b;
    size_t w;
    volumem_map(p_, x, y, z, b, w);
    if (count[b]++ > 0) ++st_.bank_conflicts[size_t(b)];
    ++st_.bank_reads[size_t(b)];
    acc.v[n] = mem_.at(size_t(b), w);
  }
  // The access starts when the port and every bank it uses are free.
  uint64_t start = std::max(ready, port_.free_at());
  int most = 1;
  for (int b = 0; b < 8; ++b)
    if (count[b]) start = std::max(start, banks_[size_t(b)].free_at()), most = std::max(most, count[b]);
  const uint64_t bc = uint64_t(p_.bank_cycle), C = uint64_t(most) * bc;
  for (int b = 0; b < 8; ++b)
    if (count[b]) banks_[size_t(b)].acquire(start, uint64_t(count[b]) * bc, uint64_t(count[b]) * 2);
  port_.acquire(start, C, 16);
  ++st_.accesses;
  st_.conflict_cycles += C - bc;
  if (stamp) stamp->start = start, stamp->end = start + C;
  const sc_core::sc_time done = T_ * double(start + C);
  if (done > now + delay) delay = done - now;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace vrw::tlmc::vogue
