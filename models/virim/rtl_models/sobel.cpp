#include "models/virim/rtl_models/sobel.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

Sobel::Sobel(sc_core::sc_module_name name, int density_bits, int grad_bits)
    : PipeStage(name), db_(density_bits), gb_(grad_bits) {
  check_range(this->name(), "density bits", density_bits, 8, 16);
  check_range(this->name(), "gradient bits", grad_bits, 6, density_bits);
  configure(1, 3);
}

void Sobel::configure(int width, int rows) {
  check_range(name(), "width", width, 1, 4096);
  check_range(name(), "rows", rows, 3, 4098);
  W_ = width, R_ = rows;
  for (auto& l : lines_) l.assign(size_t(width + 2), 0);
  r_ = u_ = 0;
}

void Sobel::window(const int32_t d[3][3], int db, int gb, int16_t& gx, int16_t& gy) {
  const int e = db - gb;
  const int32_t hi = (1 << (gb - 1)) - 1, lo = -(1 << (gb - 1));
  auto finish = [&](int32_t s) { return int16_t(std::min(hi, std::max(lo, (s + (1 << (2 + e))) >> (3 + e)))); };
  gx = finish((d[0][2] + 2 * d[1][2] + d[2][2]) - (d[0][0] + 2 * d[1][0] + d[2][0]));
  gy = finish((d[2][0] + 2 * d[2][1] + d[2][2]) - (d[0][0] + 2 * d[0][1] + d[0][2]));
}

bool Sobel::process(const uint16_t& in, BusWord& out) {
  const int r = r_, u = u_;
  lines_[size_t(r % 3)][size_t(u)] = in;
  if (++u_ == W_ + 2) {
    u_ = 0;
    if (++r_ == R_) r_ = 0;
  }
  if (r < 2 || u < 2) return false;
  int32_t d[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) d[a][b] = lines_[size_t((r - 2 + a) % 3)][size_t(u - 2 + b)];
  out.rho = uint16_t(d[1][1]);
  window(d, db_, gb_, out.gx, out.gy);
  return true;
}

}  // namespace vrw::rtl::virim
