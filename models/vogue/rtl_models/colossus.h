// COLOSSUS, the cascadable shading unit (Section 4.1): "implements the unrestricted Phong
// illumination model (non-parallel light, perspective projection) for a single point light
// source and performs depth-cueing". Up to four lights are four cascaded units (Table 4): unit
// i adds light i's diffuse and specular terms to the sums it passes on; the last unit of the
// cascade combines them with the LUT colour and applies the depth cue. Golden stage 8:
//   N = -G*2^NB/|G| (truncating); V = view vector (orthographic) or unit(eye - P) (perspective);
//   two-sided (N flipped toward V); L = unit(light - P) with per-axis spacing; N.L, N.H >> NB
//   clamped to [0, 2^NB]; (N.H)^n from the 1024-entry power table; sums weighted by intensity;
//   F = KA + KD*diff >> NB; c = rgb*F >> NB + ks*spec >> NB, clamped; c = c*cue >> NB.
// |G| = 0: fully lit, no highlight. One sample per clock, kColossusLatency clocks per unit.
#pragma once
#include <array>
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

struct ColossusParams {
  int index = 0;     // position in the cascade: applies light `index`
  bool last = true;  // combines and depth-cues
  int normal_bits = 12, accum_bits = 16, color_bits = 8, ks_bits = 8;
  void validate(const std::string& who) const;
};

struct ColossusFrame {
  bool shading = true;
  int64_t ka = 0, kd = 0;
  int num_lights = 0;
  std::array<int64_t, 12> light_pos{};
  std::array<int64_t, 4> light_intensity{};
  bool perspective = false;
  std::array<int64_t, 3> view_vec{}, eye_pos{}, world_scale{1 << 14, 1 << 14, 1 << 14};
  bool depth_cue = false;
  std::vector<uint32_t> spec_pow;  // 1024 entries
};

struct ColossusStats {
  uint64_t samples = 0, lit = 0;  // lit: this unit's light contributed
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ColossusStats, samples, lit)

// One unit's arithmetic (shared with the TLM unit model); returns whether its light lit the sample.
bool colossus_shade(const ColossusParams& p, const ColossusFrame& f, ShadedSample& s);

class COLOSSUS : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<ShadedSample> in{"in"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<ShadedSample> out{"out"};

  COLOSSUS(sc_core::sc_module_name name, const ColossusParams& p);
  void configure(const ColossusFrame& f);
  const ColossusStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  ColossusParams p_;
  ColossusFrame f_;
  ColossusStats stats_;
  uint64_t edge_ = 0;
  std::deque<std::pair<uint64_t, ShadedSample>> q_;
  ShadedSample out_reg_;
};

}  // namespace vrw::rtl::vogue
