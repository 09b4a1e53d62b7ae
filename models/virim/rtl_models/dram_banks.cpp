#include "models/virim/rtl_models/dram_banks.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void NeighbourMemoryParams::validate(const std::string& who) const {
  check_power_of_two(who, "page size (words)", page_words, 1, 1 << 16);
  check_range(who, "page hit cycles", page_hit_cycles, 1u, 64u);
  check_range(who, "page miss cycles", page_miss_cycles, page_hit_cycles, 256u);
  check_range<size_t>(who, "DRAM words per bank", words_per_bank, 1, size_t(1) << 28);
}

namespace {
void brick_bits(unsigned page_words, int& bx, int& by, int& bz) {
  int p = 0;
  while ((1u << p) < page_words) ++p;
  bx = (p + 2) / 3, by = (p + 1) / 3, bz = p / 3;
}
size_t ceil_div(size_t a, size_t b) { return (a + b - 1) / b; }
}  // namespace

size_t NeighbourMemoryParams::words_needed(int nx, int ny, int nz) const {
  const size_t hx = size_t(nx + 1) / 2, hy = size_t(ny + 1) / 2, hz = size_t(nz + 1) / 2;
  if (layout == DramLayout::kLinear) return hx * hy * hz;
  int bx, by, bz;
  brick_bits(page_words, bx, by, bz);
  return ceil_div(hx, size_t(1) << bx) * ceil_div(hy, size_t(1) << by) * ceil_div(hz, size_t(1) << bz) * page_words;
}

DramBanks::DramBanks(const std::string& who, const NeighbourMemoryParams& p, int trace_bank)
    : who_(who), p_(p), trace_bank_(trace_bank) {
  p_.validate(who_);
  check_range(who_, "traced bank", trace_bank, 0, 7);
  banks_ = tlmc::BankedStorage<uint16_t>(who_, 8, 1);  // sized by set_dims
  st_.bank_page_hits.assign(8, 0);
  st_.bank_page_misses.assign(8, 0);
  new_frame();
}

void DramBanks::set_dims(int nx, int ny, int nz) {
  const int hx = (nx + 1) / 2, hy = (ny + 1) / 2;
  const size_t need = p_.words_needed(nx, ny, nz);
  if (nx < 1 || ny < 1 || nz < 1 || need > p_.words_per_bank)
    throw param_error(who_ + ": volume " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) +
                      " needs " + std::to_string(need) + " words per bank, the DRAM holds " +
                      std::to_string(p_.words_per_bank));
  nx_ = nx, ny_ = ny, nz_ = nz, hx_ = hx, hy_ = hy;
  brick_bits(p_.page_words, bx_, by_, bz_);
  bricks_x_ = ceil_div(size_t(hx), size_t(1) << bx_);
  bricks_y_ = ceil_div(size_t(hy), size_t(1) << by_);
  // Simulator only: the banks hold the words a volume of these dims uses (every word the model
  // can address), not the whole DRAM: zeroing 8 x 2 Mi words for a 64^3 volume was 5 % of a
  // pin-level run. The DRAM's size is checked above.
  if (banks_.words() != need) banks_ = tlmc::BankedStorage<uint16_t>(who_, 8, need);
}

void DramBanks::write_voxel(int x, int y, int z, uint16_t v) {
  banks_.write(size_t(bank_of(x, y, z)), word_of(x, y, z), v);
}
uint16_t DramBanks::read_voxel(int x, int y, int z) const {
  return banks_.read(size_t(bank_of(x, y, z)), word_of(x, y, z));
}

void DramBanks::new_frame() {
  open_row_.assign(8, -1);
  cached_word_.assign(8, -1);
}

unsigned DramBanks::access(const Location& l, Cell& out) {
  out.waddr = l.waddr;
  out.zero = l.zero;
  unsigned cost = 1;
  traced_event_ = 0;
  ++st_.locations;
  for (int n = 0; n < 8; ++n) {
    const int x = l.i + (n & 1), y = l.j + ((n >> 1) & 1), z = l.k + (n >> 2);
    if (l.zero || x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) {
      out.v[size_t(n)] = 0;  // the controller: 0 outside the data cube, no DRAM access
      ++st_.outside_voxels;
      continue;
    }
    const size_t b = size_t(bank_of(x, y, z));
    const int64_t w = int64_t(word_of(x, y, z));
    out.v[size_t(n)] = banks_.at(b, size_t(w));
    if (p_.cache && cached_word_[b] == w) {
      ++st_.cache_hits;
      continue;
    }
    cached_word_[b] = w;
    ++st_.bank_reads;
    const int64_t row = w / int64_t(p_.page_words);
    unsigned c;
    if (open_row_[b] == row) {
      c = p_.page_hit_cycles;
      ++st_.page_hits, ++st_.bank_page_hits[b];
      if (int(b) == trace_bank_) traced_event_ = 1;
    } else {
      c = p_.page_miss_cycles;
      open_row_[b] = row;
      ++st_.page_misses, ++st_.bank_page_misses[b];
      if (int(b) == trace_bank_) traced_event_ = 2;
    }
    cost = std::max(cost, c);
  }
  st_.stall_cycles += cost - 1;
  st_.busy_cycles += cost;
  return cost;
}

}  // namespace vrw::rtl::virim
