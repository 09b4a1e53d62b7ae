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
// serve_inside() is serve() for the common case (parity mapping, every voxel inside the volume).
//   kVoxels + 2*(x + nx*(y + ny*z))  host loads and reads (untimed), any length
//   kAccess                          one access: data is a VoxelAccess (coordinates in, voxels out)
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <algorithm>
#include <array>
#include <cstddef>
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

  // The same access for eight voxels that all lie inside the volume under the parity mapping
  // (then each bank holds exactly one of them, types.h): the time and the statistics of
  // serve(). Its initiator reads the voxels through voxels() + index() + offset(), as a DMI
  // initiator reads through the target's pointer. The unit pipeline takes this path for every
  // point whose window is inside the volume, serve() for the others; both give the same cycles
  // and statistics.
  bool parity() const { return parity_; }
  bool inside(int x, int y, int z, int lo, int hi) const {  // [x+lo, x+hi] (per axis) in the volume
    return x + lo >= 0 && y + lo >= 0 && z + lo >= 0 && x + hi < p_.dims[0] && y + hi < p_.dims[1] &&
           z + hi < p_.dims[2];
  }
  size_t index(int x, int y, int z) const {
    const unsigned X = unsigned(x + kBorder), Y = unsigned(y + kBorder), Z = unsigned(z + kBorder);
    return ((X >> 1) + row_ * (Y >> 1) + slice_ * (Z >> 1)) * 8 + ((X & 1) | (Y & 1) << 1 | (Z & 1) << 2);
  }
  // index(x + dx, y + dy, z + dz) - index(x, y, z): the same for every (x, y, z) of one parity.
  ptrdiff_t offset(int parity, int dx, int dy, int dz) const {
    const int x = parity & 1, y = parity >> 1 & 1, z = parity >> 2;
    return ptrdiff_t(index(x + dx, y + dy, z + dz)) - ptrdiff_t(index(x, y, z));
  }
  inline Served serve_inside(uint64_t ready);
  const uint16_t* voxels() const { return &mem_.at(0, 0); }

  const Resource& port() const { return port_; }
  rtl::vogue::VoluMemStats stats() const;  // in the pin-level block's terms

 private:
  rtl::vogue::VoluMemParams p_;
  sc_core::sc_time T_;
  bool parity_ = true;
  // Host storage of the eight banks, interleaved, bank-address-major: word w of every bank,
  // i.e. one aligned 2x2x2 block of voxels, in 16 consecutive bytes; the blocks x fastest, with
  // a zero border of kBorder voxels and a spare cache line per slice against power-of-two
  // strides. The eight voxels of any cell then lie in one to four host cache lines instead of
  // eight banks' worth. Where a word sits is not visible to the model: the bank of every voxel,
  // what the timing and the statistics depend on, is volumem_map's.
  static constexpr int kBorder = 2;  // even: a voxel's parity is its stored parity
  BankedStorage<uint16_t> mem_;
  size_t row_ = 0, slice_ = 0;
  std::array<Resource, 8> banks_;
  Resource port_;
  rtl::vogue::VoluMemStats st_;
  // Accesses by serve_inside: each read every bank once for one bank cycle (added to the banks'
  // reads in stats()). Their banks are not acquired: an access holds each of its banks from its
  // start for at most the port's time, so no bank is ever busy when the port is free and the
  // banks' free times never decide a start (serve() still asks them).
  uint64_t inside_ = 0;
  int bank_of(int x, int y, int z) const {
    if (parity_) return (x & 1) | ((y & 1) << 1) | ((z & 1) << 2);
    int b;
    size_t w;
    rtl::vogue::volumem_map(p_, x, y, z, b, w);
    return b;
  }
};

inline VoluMemTarget::Served VoluMemTarget::serve(VoxelAccess& acc, uint64_t ready) {
  // Locals: the compiler cannot keep members in registers across the statistics' stores.
  const int X = p_.dims[0], Y = p_.dims[1], Z = p_.dims[2];
  const uint16_t* data = &mem_.at(0, 0);
  unsigned used = 0, twice = 0;  // banks used, banks used more than once
  int bank[8];
  uint64_t zeros = 0;
  for (int n = 0; n < 8; ++n) {
    const int x = acc.x[n], y = acc.y[n], z = acc.z[n];
    if (unsigned(x) >= unsigned(X) || unsigned(y) >= unsigned(Y) || unsigned(z) >= unsigned(Z)) {
      acc.v[n] = 0, bank[n] = -1, ++zeros;
      continue;
    }
    const int b = bank_of(x, y, z);
    twice |= used & (1u << b), used |= 1u << b, bank[n] = b;
    acc.v[n] = data[index(x, y, z)];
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

inline VoluMemTarget::Served VoluMemTarget::serve_inside(uint64_t ready) {
  const uint64_t bc = uint64_t(p_.bank_cycle);
  const uint64_t start = port_.acquire(std::max(ready, port_.free_at()), bc, 16);
  ++st_.accesses, ++inside_;
  return {start, start + bc};
}

}  // namespace vrw::tlmc::vogue
