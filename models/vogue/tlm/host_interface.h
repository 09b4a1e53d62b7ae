// VOGUE's host interface: a TLM-2.0 target through which the host loads the volume into
// VoluMem, writes the frame registers and LUTs and the ray table, starts a frame and reads the
// frame buffer back. The pin-level unit (rtl_models/vogue.h) sits behind it. Address map
// (address_map(), printed by `vrw vogue --help-map`); little-endian, accesses aligned to the
// element size, any multiple of it long:
//   ctrl    control/status words: +0 CTRL (write 1: start), +4 STATUS (bit 0 busy, bit 1 done),
//           +8/+12 frame cycles lo/hi, +16 register words, +20 words per ray entry,
//           +24 ray-table words, +28/+32/+36 volume dims, +40/+44 frame-buffer width/height
//   regs    frame registers and LUTs, 32-bit words (registers.h, RegisterLayout)
//   rays    ray table, 32-bit words (registers.h: one RayEntry per ray)
//   volume  voxel (x,y,z) at 2*(x + nx*(y + ny*z)), 16 bits; VoluMem maps it onto its banks
//   fb      frame buffer, read only: pixel p channel q (R,G,B,A) at 4*(4*p + q), signed 32-bit
// Timing: every access costs latency + ceil(bytes / bytes_per_cycle) host-link cycles, added
// to the transaction's delay (loosely timed).
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <string>
#include <systemc>
#include <tlm>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"
#include "tlm/common/address_map.h"
#include "tlm/common/host_target.h"

namespace vrw::tlmc::vogue {

using HostLinkParams = vrw::tlmc::HostLinkParams;

namespace ctrl {
constexpr uint64_t kCtrl = 0x00, kStatus = 0x04, kCyclesLo = 0x08, kCyclesHi = 0x0C, kRegWords = 0x10,
                   kRayEntryWords = 0x14, kRayWords = 0x18, kDimX = 0x1C, kDimY = 0x20, kDimZ = 0x24, kFbWidth = 0x28,
                   kFbHeight = 0x2C, kSize = 0x40;
}

// The map for a unit with these parameters (the host takes its bases from the same map).
AddressMap address_map(const rtl::vogue::Vogue& m);
AddressMap address_map(const rtl::vogue::VogueParams& p, size_t register_words, size_t ray_words);

using HostLinkStats = vrw::tlmc::HostLinkStats;

class HostInterface : public vrw::tlmc::HostTarget {
 public:
  HostInterface(sc_core::sc_module_name name, rtl::vogue::Vogue& machine, const HostLinkParams& p);
  const AddressMap& map() const { return address_map(); }

 private:
  tlm::tlm_response_status access(tlm::tlm_generic_payload& tx) override;
  rtl::vogue::Vogue& m_;
};

}  // namespace vrw::tlmc::vogue
