#include "models/vogue/tlm/volumem_target.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vrw::tlmc::vogue {

VoluMemTarget::VoluMemTarget(sc_core::sc_module_name name, const rtl::vogue::VoluMemParams& p, double clock_mhz)
    : sc_module(name), p_(p), T_(1e6 / clock_mhz, sc_core::SC_PS) {
  p_.validate(this->name());  // the capacity check counts the eight banks' words, not the border
  socket.register_b_transport(this, &VoluMemTarget::b_transport);
  parity_ = p_.mapping == rtl::vogue::BankMapping::kParity;
  auto blocks = [&](int a) { return size_t(p_.dims[size_t(a)] + 2 * kBorder + 1) / 2; };
  row_ = blocks(0);
  slice_ = row_ * blocks(1) + 4;  // + 64 bytes: no power-of-two slice stride
  mem_ = BankedStorage<uint16_t>(std::string(this->name()), 1, slice_ * blocks(2) * 8);
}

rtl::vogue::VoluMemStats VoluMemTarget::stats() const {
  rtl::vogue::VoluMemStats s = st_;
  s.busy_cycles = port_.stats().busy_cycles;
  for (auto& r : s.bank_reads) r += inside_;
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
    int x = int(i0 % nx), y = int((i0 / nx) % uint64_t(dims[1])), z = int(i0 / nxy);  // then stepped
    for (unsigned o = 0; o < len; o += 2) {
      const size_t w = index(x, y, z);
      if (++x == dims[0] && (x = 0, ++y == dims[1])) y = 0, ++z;
      uint16_t v;
      if (tx.is_write())  // unchecked: the transaction's range is checked above
        std::memcpy(&v, d + o, 2), mem_.at(0, w) = v, ++st_.host_writes;
      else
        v = mem_.at(0, w), std::memcpy(d + o, &v, 2), ++st_.host_reads;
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
  const Served s = serve(acc, ready);
  if (stamp) stamp->start = s.start, stamp->end = s.end;
  const sc_core::sc_time done = T_ * double(s.end);
  if (done > now + delay) delay = done - now;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace vrw::tlmc::vogue
