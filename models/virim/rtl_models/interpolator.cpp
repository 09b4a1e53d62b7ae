#include "models/virim/rtl_models/interpolator.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

Interpolator::Interpolator(sc_core::sc_module_name name, int weight_bits, int density_bits)
    : PipeStage(name), wb_(weight_bits), db_(density_bits) {
  check_range(this->name(), "weight bits", weight_bits, 4, 16);
  check_range(this->name(), "density bits", density_bits, 8, 16);
}

uint16_t Interpolator::interpolate(const Weighted& in, int wb, int db) {
  if (in.zero) return 0;
  int64_t s = 0;
  for (int n = 0; n < 8; ++n) s += int64_t(in.w[size_t(n)]) * int64_t(in.d[size_t(n)]);
  const int wf = wb - 1;
  s = (s + (int64_t(1) << (wf - 1))) >> wf;
  return uint16_t(std::min<int64_t>(s, (int64_t(1) << db) - 1));
}

bool Interpolator::process(const Weighted& in, uint16_t& out) {
  out = interpolate(in, wb_, db_);
  return true;
}

}  // namespace vrw::rtl::virim
