// The untimed core of VIRIM's eight-neighbour volume memory (Section 3.2): "data access rates of up to 640MBytes
// per second (40MHz x 8 neighbors x 2Bytes/voxel) ... by accessing the 8 voxel neighbors
// conflict free and by using the Fast Page Mode, alternate memory bank read-out, a 1-entry
// cache for storing previously used data voxels, and a controller that returns 0 when the
// address lies outside of the data cube."
//
// Eight banks: voxel (x, y, z) lives in bank (x&1) | (y&1)<<1 | (z&1)<<2 at the bank word of
// (x>>1, y>>1, z>>1). Open choice, a parameter: how those word coordinates map to DRAM rows.
// kBrick (default): a DRAM page holds a brick of bank words (512 words = 8x8x8, i.e. 16^3
// voxels of the volume over the eight banks), the row address is the brick, the column the
// offset in it - the address wiring keeps page hits high along any ray direction. kLinear: x
// fastest, a page is page_words consecutive words of an x row (many misses when the scanlines
// cross z). The eight neighbours of any
// cell differ in the low bit of at least one axis from each other, so they are in eight
// different banks: one access per bank per location, never a conflict.
// DRAM timing per bank (Fast Page Mode): a word in the bank's open page (page_words words)
// costs page_hit_cycles, another page page_miss_cycles (precharge + RAS + CAS). Alternate
// bank read-out is folded into page_hit_cycles = 1: each bank is two interleaved DRAM sets
// read alternately, so a page-mode access completes every clock (the 640 MB/s peak).
// Each bank keeps its last word (the 1-entry cache): the same word again costs no DRAM access.
// Voxels outside [0,n) read 0 without a DRAM access. The location's cost is the slowest of its
// eight banks (all eight are read in parallel), at least one clock.
// Open choices, all parameters: page size, hit/miss cycles, DRAM words per bank (4 Mbit parts:
// 256^3 x 16 bits in 8 banks = 2 Mi words each; 16 Mbit parts: 512x512x256 = 8 Mi words).
// DramBanks is that core: the banks (kit BankedStorage), the address wiring, the open page and
// cached word of each bank, and the cost in clocks of one location. The pin-level
// NeighbourMemory (neighbour_memory.h) and the loosely-timed module (tlm/module_model.h) both
// wrap it, so the two see the same page hits, misses and cache hits.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/virim/rtl_models/types.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::virim {

// Cycle costs shared by the pin-level memory and any timing model of it.
namespace dram {
constexpr unsigned kPageHitCycles = 1;   // fast page mode with alternate bank read-out: one word per clock
constexpr unsigned kPageMissCycles = 4;  // precharge + RAS-to-CAS of an ~80 ns part at 40 MHz (100 ns)
constexpr unsigned kPageWords = 512;     // a 256K x 16 part: 512 columns per row
constexpr size_t kWordsPerBank4Mbit = size_t(1) << 21;  // 256^3 / 8
}  // namespace dram

enum class DramLayout : int { kBrick = 0, kLinear = 1 };

struct NeighbourMemoryParams {
  unsigned page_words = dram::kPageWords;
  DramLayout layout = DramLayout::kBrick;
  unsigned page_hit_cycles = dram::kPageHitCycles, page_miss_cycles = dram::kPageMissCycles;
  size_t words_per_bank = dram::kWordsPerBank4Mbit;
  bool cache = true;  // the 1-entry cache (per bank: its last word)
  void validate(const std::string& who) const;
  // DRAM words per bank a volume needs (bricks are padded).
  size_t words_needed(int nx, int ny, int nz) const;
};

struct NeighbourMemoryStats {
  uint64_t cycles = 0, locations = 0, bank_reads = 0, page_hits = 0, page_misses = 0, cache_hits = 0,
           outside_voxels = 0, stall_cycles = 0, busy_cycles = 0;
  std::vector<uint64_t> bank_page_hits, bank_page_misses;
  double locations_per_cycle = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NeighbourMemoryStats, cycles, locations, bank_reads, page_hits, page_misses,
                                   cache_hits, outside_voxels, stall_cycles, busy_cycles, bank_page_hits,
                                   bank_page_misses, locations_per_cycle)

class DramBanks {
 public:
  DramBanks() = default;
  DramBanks(const std::string& who, const NeighbourMemoryParams& p, int trace_bank = 0);
  // Host side: the volume dims (checked against the DRAM size) and voxel access.
  void set_dims(int nx, int ny, int nz);
  void write_voxel(int x, int y, int z, uint16_t v);
  uint16_t read_voxel(int x, int y, int z) const;
  static int bank_of(int x, int y, int z) { return (x & 1) | ((y & 1) << 1) | ((z & 1) << 2); }
  size_t word_of(int x, int y, int z) const {
    const size_t a = size_t(x >> 1), b = size_t(y >> 1), c = size_t(z >> 1);
    if (p_.layout == DramLayout::kLinear) return a + size_t(hx_) * (b + size_t(hy_) * c);
    const size_t page = (a >> bx_) + bricks_x_ * ((b >> by_) + bricks_y_ * (c >> bz_));
    const size_t off = (a & ((size_t(1) << bx_) - 1)) | ((b & ((size_t(1) << by_) - 1)) << bx_) |
                       ((c & ((size_t(1) << bz_) - 1)) << (bx_ + by_));
    return page * p_.page_words + off;
  }
  // The cost in clocks of reading cell l now (updates open pages, caches and counters).
  unsigned access(const Location& l, Cell& out);
  void new_frame();                                   // closes the pages and empties the caches
  int traced_event() const { return traced_event_; }  // 1 hit, 2 miss in the traced bank at the last access
  int open_row(int bank) const { return int(open_row_[size_t(bank)]); }
  const NeighbourMemoryStats& stats() const { return st_; }
  const NeighbourMemoryParams& params() const { return p_; }
  const std::string& who() const { return who_; }

 private:
  std::string who_ = "memory";
  NeighbourMemoryParams p_;
  int trace_bank_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0, hx_ = 0, hy_ = 0;
  int bx_ = 0, by_ = 0, bz_ = 0;  // brick edge bits per axis (page_words = 2^(bx+by+bz))
  size_t bricks_x_ = 1, bricks_y_ = 1;
  tlmc::BankedStorage<uint16_t> banks_;
  std::vector<int64_t> open_row_, cached_word_;
  int traced_event_ = 0;
  NeighbourMemoryStats st_;
};

}  // namespace vrw::rtl::virim
