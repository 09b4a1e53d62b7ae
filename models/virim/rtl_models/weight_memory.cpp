#include "models/virim/rtl_models/weight_memory.h"

#include <sys/mman.h>

#include <new>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void* huge_page_alloc(size_t bytes) {
  constexpr size_t kHuge = size_t(2) << 20;
  if (bytes < kHuge) {
    if (void* p = std::malloc(bytes ? bytes : 1)) return p;
    throw std::bad_alloc();
  }
  void* p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: ordinary pages if refused
#endif
  return p;
}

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
