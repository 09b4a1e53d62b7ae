#include "models/vogue/tlm/volumem_target.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vrw::tlmc::vogue {

using rtl::vogue::volumem_map;

VoluMemTarget::VoluMemTarget(sc_core::sc_module_name name, const rtl::vogue::VoluMemParams& p, double clock_mhz)
    : sc_module(name), p_(p), T_(1e6 / clock_mhz, sc_core::SC_PS) {
  p_.validate(this->name());
  socket.register_b_transport(this, &VoluMemTarget::b_transport);
  size_t words = p_.words_per_bank();  // the capacity check (validate) counts the unpadded words
  if (p_.mapping == rtl::vogue::BankMapping::kParity) {
    auto bricks = [&](int a) { return (size_t((p_.dims[size_t(a)] + 1) / 2) + 3) / 4; };
    bx_ = bricks(0) + 1, bxy_ = bx_ * (bricks(1) + 1);
    words = bxy_ * bricks(2) * 64;
  }
  mem_ = BankedStorage<uint16_t>(std::string(this->name()), 8, words);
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
    const bool parity = p_.mapping == rtl::vogue::BankMapping::kParity;
    int x = int(i0 % nx), y = int((i0 / nx) % uint64_t(dims[1])), z = int(i0 / nxy);  // then stepped
    for (unsigned o = 0; o < len; o += 2) {
      int b;
      size_t w;
      map(parity, x, y, z, b, w);
      if (++x == dims[0] && (x = 0, ++y == dims[1])) y = 0, ++z;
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
  const Served s = serve(acc, ready);
  if (stamp) stamp->start = s.start, stamp->end = s.end;
  const sc_core::sc_time done = T_ * double(s.end);
  if (done > now + delay) delay = done - now;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace vrw::tlmc::vogue
