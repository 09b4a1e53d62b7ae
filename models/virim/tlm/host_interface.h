// VIRIM's host interface: a TLM-2.0 target on one module (pin-level or loosely timed: any
// ModuleHostSide) through which the host loads every
// memory and LUT (Section 3.2: "All memories and LUTs can be accessed by the host system so that
// they can be reloaded in real-time"), writes the frame registers, starts a frame and reads the
// frame buffer the master CPU filled. Decoded through an AddressMap (describe() prints it):
//   control    CTRL (write 1: start), STATUS (bit 0 busy, bit 1 done), frame cycles lo/hi,
//              shape: LUT index bits, slices K, ray table width W and planes, register words
//   registers  frame registers and DSP tables, 32-bit words (rtl_models/registers.h)
//   volume     voxel (x,y,z) at 2*(x + nx*(y + ny*z)); the memory spreads it over its 8 banks
//   dims       nx, ny, nz (written before the volume; checked against the DRAM size)
//   dlut       density LUT, 16-bit entries
//   weights    weight memory n, address a at 2*(n*2^(3b) + a)
//   rays       ray (u, r): P0.xyz, DP.xyz, entry/exit (gen_lo | gen_hi << 32, word_lo | word_hi << 32)
//              as eight int64 at 64*(r*(W+2) + u+1)
//   image      frame buffer, read only: plane p, column u, channel q at 4*(4*(p*W + u) + q)
// The debug path (transport_dbg) moves bulk loads in zero time; the bench models their time.
// Timing: every access costs latency + ceil(bytes / bytes_per_cycle) host-link cycles.
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>

#include "models/virim/rtl_models/host_side.h"
#include "tlm/common/address_map.h"
#include "tlm/common/host_target.h"

namespace vrw::tlmc::virim {

using HostLinkParams = vrw::tlmc::HostLinkParams;

namespace addr {
constexpr uint64_t kCtrl = 0x0, kStatus = 0x4, kCyclesLo = 0x8, kCyclesHi = 0xC, kLutBits = 0x10, kSlices = 0x14,
                   kRayWidth = 0x18, kRayPlanes = 0x1C, kRegWords = 0x20;
constexpr uint64_t kDims = 0x00000100;
constexpr uint64_t kRegs = 0x01000000, kVolume = 0x10000000, kDlut = 0x20000000, kWeights = 0x30000000,
                   kRays = 0x40000000, kImage = 0x50000000;
constexpr uint64_t kRegionSize = 0x10000000;
constexpr unsigned kRayBytes = 64;
}  // namespace addr

using HostLinkStats = vrw::tlmc::HostLinkStats;

class HostInterface : public vrw::tlmc::HostTarget {
 public:
  HostInterface(sc_core::sc_module_name name, rtl::virim::ModuleHostSide& machine, const HostLinkParams& p);
  const std::string& last_error() const { return last_error_; }

 private:
  tlm::tlm_response_status access(tlm::tlm_generic_payload& tx) override;
  rtl::virim::ModuleHostSide& m_;
  uint32_t shape_[4] = {12, 1, 1, 1};
  int dims_[3] = {1, 1, 1};
  std::string last_error_;
};

}  // namespace vrw::tlmc::virim
