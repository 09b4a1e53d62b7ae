// Occupancy of every DSP FIFO over the frame, as a sampled series (the issue's "FIFO occupancy
// over time per DSP"): sample s is the occupancy after edge (s+1) x interval of the frame. At
// most max_samples are kept: when full, every other sample is dropped and the interval doubles,
// so a frame of any length gives a series of the same size. The pin-level machine samples its
// FIFOs' occupancy; the loosely-timed module feeds the same sampler from its push and pop
// times, so the two series line up sample for sample.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace vrw::rtl::virim {

struct FifoSeries {
  uint64_t interval_cycles = 0;
  std::vector<std::vector<unsigned>> dsp;  // dsp[d][s]
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FifoSeries, interval_cycles, dsp)

class FifoSampler {
 public:
  static constexpr uint64_t kBaseInterval = 256;
  static constexpr size_t kMaxSamples = 128;
  void reset(int dsps) {
    s_.interval_cycles = kBaseInterval;
    s_.dsp.assign(size_t(dsps), {});
    next_ = kBaseInterval;
  }
  // The edge (from the frame start) of the next sample.
  uint64_t next_edge() const { return next_; }
  // Occupancy of each FIFO after edge next_edge().
  template <typename Occ>
  void sample(Occ occupancy) {
    for (size_t d = 0; d < s_.dsp.size(); ++d) s_.dsp[d].push_back(occupancy(d));
    if (!s_.dsp.empty() && s_.dsp[0].size() == kMaxSamples) {
      for (auto& v : s_.dsp) {
        for (size_t i = 1; i < v.size(); i += 2) v[i / 2] = v[i];
        v.resize(v.size() / 2);
      }
      s_.interval_cycles *= 2;
    }
    next_ = (s_.dsp.empty() ? 1 : s_.dsp[0].size() + 1) * s_.interval_cycles;
  }
  const FifoSeries& series() const { return s_; }

 private:
  FifoSeries s_;
  uint64_t next_ = kBaseInterval;
};

}  // namespace vrw::rtl::virim
