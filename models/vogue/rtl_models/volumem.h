// VoluMem, the volume memory (Section 4.1): "eight independent memory banks [that deliver]
// eight voxels per access", 16-bit voxels, capacity 256 MB for 512^3 (a parameter).
//
// Mapping (a parameter, so the conflicts the banked one avoids can be seen):
//   parity (the paper's): bank = (x&1) | (y&1)<<1 | (z&1)<<2, word = (x>>1) + X*((y>>1) + Y*(z>>1))
//          with X, Y = ceil(nx/2), ceil(ny/2). Every access of the ASQ holds one voxel of each
//          parity class (types.h), so its eight voxels come from eight banks at once.
//   naive: bank = (x + nx*(y + ny*z)) mod 8, word = that index / 8 (low-order interleaving of
//          the linear address). x and x+1 land in different banks, but y+1 and z+1 shift the
//          index by nx and nx*ny: with nx a multiple of 8 four corners of a cell share a bank.
// Timing: an access holds a bank for `bank_cycle` clocks per voxel it reads there; the access
// takes (largest voxels in one bank) * bank_cycle clocks, then its eight voxels are registered
// on the output (one clock later). The request port is valid/ready with a registered ready:
// one access per clock with the parity mapping and a one-clock bank cycle.
// Voxels outside the volume read as 0 without a bank access (the golden's at_or_zero).
// Host port: voxel reads and writes through the mapping (the TLM host interface uses it).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <systemc>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::vogue {

enum class BankMapping { kParity, kNaive };
const char* to_string(BankMapping m);
BankMapping bank_mapping_from_string(const std::string& s);  // "parity" | "naive"

struct VoluMemParams {
  std::array<int, 3> dims{16, 16, 16};            // the volume held
  uint64_t capacity_bytes = uint64_t(256) << 20;  // the paper's 256 MB
  int bank_cycle = 1;                             // clocks a bank is busy per voxel read
  BankMapping mapping = BankMapping::kParity;
  void validate(const std::string& who) const;  // capacity, bank cycle, dims
  size_t words_per_bank() const;
};

// The mapping as a function (used by the RTL block, the TLM banks and the tests).
void volumem_map(const VoluMemParams& p, int x, int y, int z, int& bank, size_t& word);

struct VoluMemStats {
  uint64_t accesses = 0, busy_cycles = 0, conflict_cycles = 0, zero_lanes = 0;
  std::array<uint64_t, 8> bank_reads{}, bank_conflicts{};  // conflicts: reads that found the bank taken
  uint64_t host_writes = 0, host_reads = 0;
  uint64_t total_conflicts() const {
    uint64_t s = 0;
    for (auto c : bank_conflicts) s += c;
    return s;
  }
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(VoluMemStats, accesses, busy_cycles, conflict_cycles, zero_lanes, bank_reads,
                                   bank_conflicts, host_writes, host_reads)

class VoluMem : public ClockedBlock {
 public:
  sc_core::sc_in<bool> req_valid{"req_valid"};
  sc_core::sc_out<bool> req_ready{"req_ready"};
  sc_core::sc_in<AccessReq> req{"req"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<Octet> out{"out"};

  VoluMem(sc_core::sc_module_name name, const VoluMemParams& p);
  const VoluMemParams& params() const { return p_; }
  const VoluMemStats& stats() const { return stats_; }
  void reset_stats() { stats_ = VoluMemStats{}; }
  // Host port (coordinates range-checked: param_error).
  void host_write(int x, int y, int z, uint16_t v);
  uint16_t host_read(int x, int y, int z);
  void trace(vrw::sc::VcdTrace& tf, int bank = 0) const;

 private:
  void tick();
  void start_access(const AccessReq& r);
  VoluMemParams p_;
  tlmc::BankedStorage<uint16_t> mem_;
  VoluMemStats stats_;
  int remaining_ = 0;  // clocks until the access in progress is registered
  Octet pending_;
  // Bank registers (traceable): enable, word address, data of the access in progress.
  bool bank_en_[8] = {};
  uint32_t bank_addr_[8] = {};
  uint16_t bank_data_[8] = {};
};

}  // namespace vrw::rtl::vogue
