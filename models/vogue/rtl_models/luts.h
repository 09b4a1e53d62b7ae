// The lookup tables (Section 4.1): "sample value and gradient magnitude then address several
// lookup tables to yield the sample color (RGB) and its material properties (opacity alpha,
// k_s)". Loaded by the host (registers.h); the golden's stage 7:
//   vi = S >> (V - lut_value_bits); gi = min(2^gb - 1, (|G| * GS) >> 24)
//   alpha[vi][gi], opaque[vi][gi] (first/last opaque), rgb[vi], ks[vi]
// One sample per clock, kLutLatency clocks.
#pragma once
#include <algorithm>
#include <cstdint>
#include <deque>
#include <string>
#include <systemc>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::vogue {

struct LutParams {
  int voxel_bits = 16, lut_value_bits = 10, lut_grad_bits = 6;
  void validate(const std::string& who) const;
};

struct LutFrame {
  int64_t grad_index_scale = 0;
  std::vector<uint16_t> alpha;
  std::vector<uint8_t> opaque;
  std::vector<uint16_t> rgb, ks;
};

struct LutStats {
  uint64_t lookups = 0, transparent = 0;  // transparent: alpha 0
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LutStats, lookups, transparent)

// The lookup (shared with the TLM unit model). In place: `s.r` is the REX sample and every
// other field of `s` is written (the light sums and colour cleared for COLOSSUS), so the unit
// pipeline reuses one sample without copying it per point.
inline void lut_classify_into(const LutParams& p, const LutFrame& f, ShadedSample& s) {
  const int ng = 1 << p.lut_grad_bits;
  const RexSample& r = s.r;
  s.vi = int32_t(r.S >> (p.voxel_bits - p.lut_value_bits));
  const int gi = int(std::min<uint64_t>(uint64_t(ng - 1), (uint64_t(r.mag) * uint64_t(f.grad_index_scale)) >> 24));
  const size_t li = size_t(s.vi) * size_t(ng) + size_t(gi);
  s.alpha = f.alpha[li];
  s.opaque = f.opaque[li] != 0;
  for (int q = 0; q < 3; ++q) s.rgb[q] = f.rgb[size_t(s.vi) * 3 + size_t(q)], s.c[q] = 0;
  s.ks = f.ks[size_t(s.vi)];
  s.diff = 0, s.spec = 0;
}
inline ShadedSample lut_classify(const LutParams& p, const LutFrame& f, const RexSample& r) {
  ShadedSample s;
  s.r = r;
  lut_classify_into(p, f, s);
  return s;
}

class LUTs : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<RexSample> in{"in"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<ShadedSample> out{"out"};

  LUTs(sc_core::sc_module_name name, const LutParams& p);
  void configure(LutFrame f);  // checks the table sizes
  const LutStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  LutParams p_;
  LutFrame f_;
  LutStats stats_;
  uint64_t edge_ = 0;
  std::deque<std::pair<uint64_t, ShadedSample>> q_;
  ShadedSample out_reg_;
};

}  // namespace vrw::rtl::vogue
