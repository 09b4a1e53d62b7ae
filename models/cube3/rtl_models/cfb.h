// Cube-3's cubic frame buffer (CFB): n dual-access memory modules of n^2
// voxels each, holding an n^3 volume of 16-bit voxels (Section 5.2).
//
// Mapping (a parameter, so its cost can be seen):
//   skewed (the paper's): voxel (x,y,z) -> module k = (x+y+z) mod n, address
//          j*n + i with (i,j) = (x,y). Along any beam two coordinates are
//          fixed and the third runs 0..n-1, so the n voxels fall in n distinct
//          modules: one access per beam, for every axis.
//   naive:  module k = z, address y*n + x (one slice per module, the obvious
//          board-per-slice layout). Beams along z are still conflict-free, but
//          a beam along x or y has all n voxels in one module: n accesses.
//
// Beam access (read port): a request names the axis and the two fixed
// coordinates (the other axes in ascending order: axis x -> (y,z), y -> (x,z),
// z -> (x,y)). Each module serves one voxel per cycle; a beam takes as many
// cycles as the largest number of its voxels in one module (1 when skewed).
// The module outputs are then de-skewed into beam order: with the skewed
// mapping module k holds beam position (k - s) mod n, s = sum of the fixed
// coordinates, so the de-skew is a rotation by s. The beam leaves through a
// two-entry output register (valid/ready), so a new access can start in the
// cycle the previous beam is taken: one beam per clock when nothing stalls.
//
// Host port (the second access port of the dual-access modules): single voxel
// reads and writes, used by the TLM host interface to load the volume.
//
// Conflicts are counted per axis: for every beam, (voxels - distinct modules)
// conflicting accesses and (largest per-module count - 1) stall cycles.
#pragma once
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "models/cube3/rtl_models/cfb_store.h"
#include "models/cube3/rtl_models/latency.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct CfbParams {
  int n = 16;  // volume edge; a power of two from 4 to 512 (the RPC is a binary tree over n lanes)
  CfbMapping mapping = CfbMapping::kSkewed;
  void validate(const std::string& who) const;  // throws param_error
};

struct CfbStats {
  std::array<uint64_t, 3> beams{0, 0, 0};            // beam accesses per axis
  std::array<uint64_t, 3> conflicts{0, 0, 0};        // accesses that found their module already taken
  std::array<uint64_t, 3> conflict_cycles{0, 0, 0};  // extra cycles those conflicts cost
  uint64_t busy_cycles = 0;                          // cycles some module was serving a beam
  uint64_t output_stalls = 0;                        // cycles a finished beam waited for the bus
  uint64_t host_writes = 0, host_reads = 0;
  uint64_t total_conflicts() const { return conflicts[0] + conflicts[1] + conflicts[2]; }
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CfbStats, beams, conflicts, conflict_cycles, busy_cycles, output_stalls, host_writes,
                                   host_reads)

class CFB : public ClockedBlock {
 public:
  // Beam request.
  sc_core::sc_in<bool> req_valid{"req_valid"};
  sc_core::sc_out<bool> req_ready{"req_ready"};
  sc_core::sc_in<int> req_axis{"req_axis"};
  sc_core::sc_in<int> req_c0{"req_c0"}, req_c1{"req_c1"};  // the fixed coordinates, ascending axis order
  sc_core::sc_in<BeamTag> req_tag{"req_tag"};
  // De-skewed beam out.
  sc_core::sc_out<bool> beam_valid{"beam_valid"};
  sc_core::sc_in<bool> beam_ready{"beam_ready"};
  sc_core::sc_out<LaneVec<uint16_t>> beam{"beam"};
  sc_core::sc_out<BeamTag> beam_tag{"beam_tag"};

  CFB(sc_core::sc_module_name name, const CfbParams& p);

  const CfbParams& params() const { return p_; }
  const CfbStats& stats() const { return stats_; }
  int n() const { return p_.n; }

  // The mapping: voxel -> (module, address in module), and back.
  void map(int x, int y, int z, int& module, int& address) const;
  void unmap(int module, int address, int& x, int& y, int& z) const;

  // Host port. Coordinates and module/address are range-checked (param_error).
  void host_write(int x, int y, int z, uint16_t v);
  uint16_t host_read(int x, int y, int z);
  void host_write_module(int module, int address, uint16_t v);
  uint16_t host_read_module(int module, int address);

  // Traces the request/beam ports and the address, data and enable registers of
  // memory module `module` (-1: none).
  void trace(vrw::sc::VcdTrace& tf, int module = 0) const;

 private:
  void tick();
  void start_access();
  void serve_cycle();

  CfbParams p_;
  CfbStore mem_;  // the modules (the functional core shared with the TLM CFB target)
  CfbStats stats_;
  // Access in progress: per module the beam positions still to serve.
  bool servicing_ = false;
  int cur_axis_ = 0, cur_c0_ = 0, cur_c1_ = 0;
  BeamTag cur_tag_;
  std::vector<std::vector<int>> pending_;  // [module] -> beam positions
  std::vector<int> served_;                // [module] -> how many served
  LaneVec<uint16_t> assembly_;             // de-skewed beam being assembled
  // Module registers (traceable).
  std::unique_ptr<bool[]> mod_en_;  // bool[] so each element is traceable
  std::vector<int> mod_addr_;
  std::vector<uint16_t> mod_data_;
  OutputQueue<TaggedBeam, latency::kCfbOutputEntries> outq_;  // the output register
};

}  // namespace vrw::rtl::cube3
