// The CFB as a TLM-2.0 target for the loosely-timed model: the same n modules
// and mapping as the pin-level CFB (rtl_models/cfb.h; both wrap CfbStore), with a
// beam read as one transaction.
//   0x1000_0000 + 2*(x + n*(y + n*z))      voxel space, host loads (any length)
//   0x4000_0000 + 2*n*((axis*n + c0)*n + c1) beam read: n voxels in beam order
// A beam read costs the largest number of its voxels in one module, in CFB
// cycles (1 when skewed); conflicts are counted as in the pin-level CFB.
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <array>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "models/cube3/rtl_models/cfb.h"
#include "models/cube3/rtl_models/cfb_store.h"

namespace vrw::tlmc::cube3 {

struct CfbTargetParams {
  int n = 16;
  rtl::cube3::CfbMapping mapping = rtl::cube3::CfbMapping::kSkewed;
  double clock_mhz = 8;
  void validate(const std::string& who) const;
};

constexpr uint64_t kCfbVoxels = 0x10000000, kCfbBeams = 0x40000000;

class CfbTarget : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<CfbTarget> socket{"socket"};
  CfbTarget(sc_core::sc_module_name name, const CfbTargetParams& p);
  std::array<uint64_t, 3> conflicts{0, 0, 0}, conflict_cycles{0, 0, 0}, beams{0, 0, 0};
  int last_access_cycles() const { return last_cycles_; }
  // The socket's transport; public so a host loader can call it directly (untimed loads).
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

 private:
  CfbTargetParams p_;
  rtl::cube3::CfbStore mem_;  // the functional core shared with the pin-level CFB
  std::vector<int> count_;
  int last_cycles_ = 1;
};

}  // namespace vrw::tlmc::cube3
