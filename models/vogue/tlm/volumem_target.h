// VoluMem as a TLM-2.0 target for the loosely-timed unit model: the same eight banks and
// mapping as the pin-level VoluMem (rtl_models/volumem.h, volumem_map), with one access of
// eight voxels per transaction. Each bank is a contention point (tlm/common/resource.h:
// Resource, in unit clocks): an access starts when the memory port and every bank it uses are
// free, holds each bank for bank_cycle clocks per voxel it reads there and the port for
// (largest per-bank count) * bank_cycle clocks, as the pin-level block does. The initiator
// passes its ready cycle in a CycleStamp extension and gets the access's start and end back.
//   kVoxels + 2*(x + nx*(y + ny*z))  host loads and reads (untimed), any length
//   kAccess                          one access: data is a VoxelAccess (coordinates in, voxels out)
#pragma once
#include <tlm_utils/simple_target_socket.h>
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
};

}  // namespace vrw::tlmc::vogue
