// VIRIM's weight memories (Section 3.2): eight memories of 256K x 16, one per neighbour V0..V7,
// addressed by the three 6-bit fractional parts of the resample location; the host loads the
// filter (tri-linear, a local sinc, ...). 2^(3b) entries each, b = weight_frac_bits.
// The stage pairs the eight densities of a location with the eight weights at its address.
#pragma once
#include <array>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "models/virim/rtl_models/pipe_stage.h"
#include "models/virim/rtl_models/types.h"
#include "reference/huge_pages.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::virim {

class WeightMemory : public PipeStage<Cell, Weighted> {
 public:
  WeightMemory(sc_core::sc_module_name name, int weight_frac_bits = 6);
  // Host side: memory n holds weight V_n of every address.
  tlmc::BankedStorage<uint16_t>& memories() {
    stale_ = true;  // the host may write through it: rebuild the read-out copy before the next read
    return mem_;
  }
  const tlmc::BankedStorage<uint16_t>& memories() const { return mem_; }
  uint32_t entries() const { return uint32_t(mem_.words()); }
  // Fault injection: every n-th location reads the weights of address a ^ 1 (0 = never).
  void inject_wrong_address(uint64_t every) { fault_every_ = every; }
  // Simulator only: bring address a's weights into the host's cache ahead of the read.
  void prefetch(uint32_t a) const {
    if (a < words_.size()) __builtin_prefetch(&words_[a]);
  }
  void trace(vrw::sc::VcdTrace& tf) const { trace_ports(tf, name()); }
  // The block's function (shared with the loosely-timed module): the eight densities of a
  // location and the eight weights at address a.
  static void fetch(const tlmc::BankedStorage<uint16_t>& mem, const Cell& in, uint32_t a, Weighted& out) {
    out.d = in.v;
    out.zero = in.zero;
    for (int n = 0; n < 8; ++n) out.w[size_t(n)] = mem.read(size_t(n), a);
  }

 private:
  bool process(const Cell& in, Weighted& out) override;
  tlmc::BankedStorage<uint16_t> mem_;
  // The eight memories are read at one address in one clock; the simulator keeps a copy with
  // the eight weights of an address side by side, so a read is one host cache line instead of
  // eight in eight 512 KB arrays (the block's slowest line before). Rebuilt from mem_ after any
  // host-side access (the host loads the weights between frames).
  // 4 MB read at random: on transparent huge pages where the host has them (madvise), so the
  // reads and prefetches do not walk the page tables (HugePageAllocator).
  std::vector<std::array<uint16_t, 8>, HugePageAllocator<std::array<uint16_t, 8>>> words_;
  bool stale_ = true;
  uint64_t fault_every_ = 0, count_ = 0;
};

}  // namespace vrw::rtl::virim
