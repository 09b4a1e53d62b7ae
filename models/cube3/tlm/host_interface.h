// Cube-3's host interface: a TLM-2.0 target through which the host loads the
// volume into the CFB, writes the frame registers and LUTs, starts a frame and
// reads the base-plane image back (Section 5.2: "the resulting pixel of the
// base-plane is transmitted to the host"). The pin-level machine
// (rtl_models/cube3.h) sits behind it.
//
// Address map (bytes, little-endian, accesses aligned to their element size,
// any length that is a multiple of it, so the host can burst whole rows):
//   0x0000_0000  control/status words: +0 CTRL (write 1: start), +4 STATUS
//                (bit 0 busy, bit 1 done), +8/+12 frame cycles lo/hi,
//                +16 base width, +20 base height, +24 n, +28 register words
//   0x0100_0000  frame registers and LUTs, 32-bit words (registers.h, a RegisterLayout)
//   0x1000_0000  CFB, volume space: voxel (x,y,z) at 2*(x + n*(y + n*z)), 16 bits;
//                the CFB applies its skewing (the host never sees modules)
//   0x2000_0000  CFB, module space: module k word a at 2*(k*n^2 + a)
//   0x3000_0000  base-plane image, read only: pixel (a,b) channel q (R,G,B,A)
//                at 4*(4*(b*width + a) + q), signed 32-bit
// Timing: every access costs latency + ceil(bytes / bytes_per_cycle) cycles
// of the host link clock, added to the transaction's delay (loosely timed).
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>

#include "models/cube3/rtl_models/cube3.h"
#include "tlm/common/address_map.h"
#include "tlm/common/host_target.h"

namespace vrw::tlmc::cube3 {

using HostLinkParams = vrw::tlmc::HostLinkParams;

namespace addr {
constexpr uint64_t kCtrl = 0x00000000, kStatus = 0x4, kCyclesLo = 0x8, kCyclesHi = 0xC, kBaseWidth = 0x10,
                   kBaseHeight = 0x14, kN = 0x18, kRegWords = 0x1C;
constexpr uint64_t kRegs = 0x01000000, kVolume = 0x10000000, kModules = 0x20000000, kBase = 0x30000000;
constexpr uint64_t kRegionSize = 0x10000000;
}  // namespace addr

using HostLinkStats = vrw::tlmc::HostLinkStats;

class HostInterface : public vrw::tlmc::HostTarget {
 public:
  HostInterface(sc_core::sc_module_name name, rtl::cube3::Cube3& machine, const HostLinkParams& p);

 private:
  // Returns a TLM response status; moves the data.
  tlm::tlm_response_status access(tlm::tlm_generic_payload& tx) override;
  rtl::cube3::Cube3& m_;
};

}  // namespace vrw::tlmc::cube3
