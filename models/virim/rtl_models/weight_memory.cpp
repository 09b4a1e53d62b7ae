#include "models/virim/rtl_models/weight_memory.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

WeightMemory::WeightMemory(sc_core::sc_module_name name, int b) : PipeStage(name) {
  check_range(this->name(), "weight fraction bits", b, 1, 8);
  mem_ = tlmc::BankedStorage<uint16_t>(this->name(), 8, size_t(1) << (3 * b));
}

bool WeightMemory::process(const Cell& in, Weighted& out) {
  ++count_;
  const uint32_t a = fault_every_ && count_ % fault_every_ == 0 ? in.waddr ^ 1u : in.waddr;
  if (stale_) {
    words_.resize(mem_.words());
    for (size_t w = 0; w < words_.size(); ++w)
      for (size_t n = 0; n < 8; ++n) words_[w][n] = mem_.at(n, w);
    stale_ = false;
  }
  if (a >= words_.size()) {
    fetch(mem_, in, a, out);  // refuses the address with the memory's own line
    return true;
  }
  out.d = in.v;
  out.zero = in.zero;
  out.w = words_[a];
  return true;
}

}  // namespace vrw::rtl::virim
