// The skeleton's one block: per lane out = min(2^16 - 1, (in * gain) >> shift), one word of
// `lanes` voxels per clock, valid/ready on both sides behind a two-entry output register.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>

#include "models/passthrough/rtl_models/latency.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/lanes.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::passthrough {

struct ScalerParams {
  int lanes = 4;
  void validate(const std::string& who) const;
};

struct ScalerFrame {
  uint32_t gain = 1, shift = 0;
};

struct ScalerStats {
  uint64_t words = 0, output_full_cycles = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScalerStats, words, output_full_cycles)

class Scaler : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_out<bool> in_ready{"in_ready"};
  sc_core::sc_in<LaneVec<uint16_t>> in_data{"in_data"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_in<bool> out_ready{"out_ready"};
  sc_core::sc_out<LaneVec<uint16_t>> out_data{"out_data"};

  Scaler(sc_core::sc_module_name name, const ScalerParams& p);
  void configure(const ScalerFrame& f) { f_ = f; }
  const ScalerStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  ScalerParams p_;
  ScalerFrame f_;
  ScalerStats stats_;
  OutputQueue<LaneVec<uint16_t>> q_;
  LaneVec<uint16_t> out_reg_;  // the word on out_data (traced)
};

}  // namespace vrw::rtl::passthrough
