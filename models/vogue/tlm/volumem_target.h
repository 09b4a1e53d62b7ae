// VoluMem as a TLM-2.0 target for the loosely-timed unit model: the same eight banks and
// mapping as the pin-level VoluMem (rtl_models/volumem.h, volumem_map), with one access of
// eight voxels per transaction. Each bank is a contention point (tlm/common/resource.h:
// Resource, in unit clocks): an access starts when the memory port and every bank it uses are
// free, holds each bank for bank_cycle clocks per voxel it reads there and the port for
// (largest per-bank count) * bank_cycle clocks, as the pin-level block does. The initiator
// passes its ready cycle in a CycleStamp extension and gets the access's start and end back.
// serve() is that access as a function (the core b_transport wraps): the loosely-timed unit
// models call it directly, as an initiator uses a DMI pointer, so an access costs no payload
// and no sc_time arithmetic; the banks, their contention and the statistics stay here.
//   kVoxels + 2*(x + nx*(y + ny*z))  host loads and reads (untimed), any length
//   kAccess                          one access: data is a VoxelAccess (coordinates in, voxels out)
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <systemc>
#include <tlm>

#include "models/vogue/rtl_models/volumem.h"
#include "tlm/common/resource.h"
#include "tlm/common/storage.h"

namespace vrw::tlmc::vogue {

constexpr uint64_t kVoxels = 0x10000000, kAccess = 0x40000000;

struct VoxelAccess {
  int32_t x[8] = {}, y[8] = {}, z[8] = {};
  uint16_t v[8] = {};
};

class VoluMemTarget : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<VoluMemTarget> socket{"socket"};
  VoluMemTarget(sc_core::sc_module_name name, const rtl::vogue::VoluMemParams& p, double clock_mhz);
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);  // public: untimed host loads
  struct Served {
    uint64_t start, end;  // unit edges: the access holds the port over [start, end)
  };
  // One access of eight voxels, ready at unit edge `ready`: reads acc.v, returns its start and end.
  inline Served serve(VoxelAccess& acc, uint64_t ready);
  const Resource& bank(int b) const { return banks_[size_t(b)]; }
  const Resource& port() const { return port_; }
  rtl::vogue::VoluMemStats stats() const;  // in the pin-level block's terms

 private:
  rtl::vogue::VoluMemParams p_;
  sc_core::sc_time T_;
  BankedStorage<uint16_t> mem_;
  std::array<Resource, 8> banks_;
  Resource port_;
  rtl::vogue::VoluMemStats st_;
  // The parity mapping's banks in bricks: volumem_map's word in a bank is x/2 + hx*(y/2) +
  // hx*hy*(z/2), so a ray along z steps by a power-of-two stride and touches a new host cache line
  // at every point. The target stores each bank in bricks of 4 x 4 x 4 words (8 x 8 x 8 voxels of
  // the volume), with one spare brick per brick row and slice against power-of-two strides; where
  // a word sits in a bank is not visible to the model (the bank of every voxel, what the timing
  // and the statistics depend on, is volumem_map's).
  size_t bx_ = 1, bxy_ = 1;  // bricks per brick row and per brick slice
  void map(bool parity, int x, int y, int z, int& b, size_t& w) const {
    if (parity) {
      const unsigned xh = unsigned(x) >> 1, yh = unsigned(y) >> 1, zh = unsigned(z) >> 1;
      b = (x & 1) | ((y & 1) << 1) | ((z & 1) << 2);
      w = (size_t(xh >> 2) + bx_ * size_t(yh >> 2) + bxy_ * size_t(zh >> 2)) * 64 +
          ((xh & 3) | ((yh & 3) << 2) | ((zh & 3) << 4));
    } else {
      rtl::vogue::volumem_map(p_, x, y, z, b, w);
    }
  }
};

inline VoluMemTarget::Served VoluMemTarget::serve(VoxelAccess& acc, uint64_t ready) {
  // Locals: the compiler cannot keep members in registers across the statistics' stores.
  const int X = p_.dims[0], Y = p_.dims[1], Z = p_.dims[2];
  const bool parity = p_.mapping == rtl::vogue::BankMapping::kParity;
  const uint16_t* data = mem_.bank_data(0);
  const size_t words = mem_.words();
  unsigned used = 0, twice = 0;  // banks used, banks used more than once
  int bank[8];
  uint64_t zeros = 0;
  for (int n = 0; n < 8; ++n) {
    const int x = acc.x[n], y = acc.y[n], z = acc.z[n];
    if (unsigned(x) >= unsigned(X) || unsigned(y) >= unsigned(Y) || unsigned(z) >= unsigned(Z)) {
      acc.v[n] = 0, bank[n] = -1, ++zeros;
      continue;
    }
    int b;
    size_t w;
    map(parity, x, y, z, b, w);
    twice |= used & (1u << b), used |= 1u << b, bank[n] = b;
    acc.v[n] = data[size_t(b) * words + w];
  }
  st_.zero_lanes += zeros;
  const uint64_t bc = uint64_t(p_.bank_cycle);
  uint64_t start = std::max(ready, port_.free_at()), C = bc;
  if (!twice) {  // every bank at most once (always so with the parity mapping)
    for (int b = 0; b < 8; ++b)
      if (used >> b & 1) start = std::max(start, banks_[size_t(b)].free_at()), ++st_.bank_reads[size_t(b)];
    for (int b = 0; b < 8; ++b)
      if (used >> b & 1) banks_[size_t(b)].acquire(start, bc, 2);
  } else {
    // The access starts when the port and every bank it uses are free; a bank serves its
    // voxels one after the other, the port is held for the busiest bank.
    int count[8] = {0, 0, 0, 0, 0, 0, 0, 0}, most = 1;
    for (int n = 0; n < 8; ++n)
      if (bank[n] >= 0) ++count[bank[n]];
    for (int b = 0; b < 8; ++b)
      if (count[b]) {
        start = std::max(start, banks_[size_t(b)].free_at()), most = std::max(most, count[b]);
        st_.bank_reads[size_t(b)] += uint64_t(count[b]), st_.bank_conflicts[size_t(b)] += uint64_t(count[b] - 1);
      }
    C = uint64_t(most) * bc;
    for (int b = 0; b < 8; ++b)
      if (count[b]) banks_[size_t(b)].acquire(start, uint64_t(count[b]) * bc, uint64_t(count[b]) * 2);
  }
  port_.acquire(start, C, 16);
  ++st_.accesses;
  st_.conflict_cycles += C - bc;
  return {start, start + C};
}

}  // namespace vrw::tlmc::vogue
