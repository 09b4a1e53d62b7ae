#include "reference/object_order/weight_memory.h"

#include <cmath>

#include "reference/error.h"

namespace vrw::oo {

void filter_taps(ResampleFilter filter, double f, double w[2]) {
  if (filter == ResampleFilter::kTrilinear) {
    w[0] = 1.0 - f;
    w[1] = f;
    return;
  }
  const double a = (1.0 - f) * (1.0 - f), b = f * f;
  w[0] = a / (a + b);
  w[1] = 1.0 - w[0];
}

void filter_weights(ResampleFilter filter, double fx, double fy, double fz, double w[8]) {
  double x[2], y[2], z[2];
  filter_taps(filter, fx, x);
  filter_taps(filter, fy, y);
  filter_taps(filter, fz, z);
  for (int n = 0; n < 8; ++n) w[n] = x[n & 1] * y[(n >> 1) & 1] * z[n >> 2];
}

WeightMemory::WeightMemory(ResampleFilter filter, int frac_bits, int weight_bits)
    : filter_(filter), b_(frac_bits), wb_(weight_bits) {
  if (b_ < 1 || b_ > 10) throw param_error("weight fraction bits must be in [1, 10]");
  if (wb_ < 4 || wb_ > 16) throw param_error("weight bits must be in [4, 16]");
  const int n = 1 << b_;
  taps_.resize(size_t(n) * 2);
  for (int i = 0; i < n; ++i) filter_taps(filter_, double(i) / n, &taps_[size_t(i) * 2]);
  if (b_ <= kStoredMaxBits) {
    table_.resize(size_t(entries()) * 8);
    for (uint32_t a = 0; a < entries(); ++a) compute(a, &table_[size_t(a) * 8]);
  }
}

void WeightMemory::compute(uint32_t a, uint16_t w[8]) const {
  const uint32_t m = (1u << b_) - 1;
  const double* x = &taps_[size_t((a >> (2 * b_)) & m) * 2];
  const double* y = &taps_[size_t((a >> b_) & m) * 2];
  const double* z = &taps_[size_t(a & m) * 2];
  const int64_t one = int64_t(1) << (wb_ - 1);
  int64_t sum = 0;
  int big = 0;
  for (int n = 0; n < 8; ++n) {
    const int64_t v = std::llround(double(one) * x[n & 1] * y[(n >> 1) & 1] * z[n >> 2]);
    w[n] = uint16_t(v);
    sum += v;
    if (w[n] > w[big]) big = n;
  }
  w[big] = uint16_t(int64_t(w[big]) + (one - sum));
}

std::vector<uint16_t> WeightMemory::memory(int n) const {
  std::vector<uint16_t> m(entries());
  uint16_t w[8];
  for (uint32_t a = 0; a < entries(); ++a) {
    read(a, w);
    m[a] = w[n];
  }
  return m;
}

}  // namespace vrw::oo
