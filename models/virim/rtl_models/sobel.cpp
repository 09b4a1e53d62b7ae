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
  rays_ = nullptr;
  reset_state();
}

void Sobel::clip(const std::vector<RayRegisters>& rays, int slices, uint16_t outside) {
  check_range(name(), "slices", slices, 1, 8192);
  if (rays.size() != size_t(W_ + 2) * size_t(R_))
    throw param_error(std::string(name()) + ": the ray memory holds " + std::to_string(rays.size()) +
                      " rays, the frame needs " + std::to_string(size_t(W_ + 2) * size_t(R_)));
  rays_ = &rays, K_ = slices, outside_ = outside;
  reset_state();
  skip();  // positions before the frame's first location
}

void Sobel::window(const int32_t d[3][3], int db, int gb, int16_t& gx, int16_t& gy) {
  const int e = db - gb;
  const int32_t hi = (1 << (gb - 1)) - 1, lo = -(1 << (gb - 1));
  auto finish = [&](int32_t s) { return int16_t(std::min(hi, std::max(lo, (s + (1 << (2 + e))) >> (3 + e)))); };
  gx = finish((d[0][2] + 2 * d[1][2] + d[2][2]) - (d[0][0] + 2 * d[1][0] + d[2][0]));
  gy = finish((d[2][0] + 2 * d[2][1] + d[2][2]) - (d[0][0] + 2 * d[0][1] + d[0][2]));
}

bool Sobel::due() const {
  if (r_ < 2 || u_ < 2) return false;
  if (!rays_) return true;
  const RayRegisters& c = (*rays_)[size_t(r_ - 1) * size_t(W_ + 2) + size_t(u_ - 1)];  // the centre's ray
  return k_ >= c.word_lo && k_ <= c.word_hi;
}

void Sobel::emit(PlaneWord& out) const {
  int32_t d[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) d[a][b] = lines_[size_t((r_ - 2 + a) % 3)][size_t(u_ - 2 + b)];
  out.w.rho = uint16_t(d[1][1]);
  window(d, db_, gb_, out.w.gx, out.w.gy);
  out.plane = r_ - 2;
}

void Sobel::step() {
  if (++u_ == W_ + 2) {
    u_ = 0;
    if (++r_ == R_) r_ = 0, ++k_;
  }
}

void Sobel::skip() {
  if (!rays_) return;
  while (k_ <= K_) {
    const RayRegisters& ry = (*rays_)[size_t(r_) * size_t(W_ + 2) + size_t(u_)];
    if (k_ >= ry.gen_lo && k_ <= ry.gen_hi) return;  // the next input is this position's
    lines_[size_t(r_ % 3)][size_t(u_)] = outside_;
    if (due()) {
      owes_ = true;
      return;
    }
    step();
  }
}

bool Sobel::process(const uint16_t& in, PlaneWord& out) {
  lines_[size_t(r_ % 3)][size_t(u_)] = in;
  const bool word = due();
  if (word) emit(out);
  step();
  skip();
  return word;
}

bool Sobel::own(PlaneWord& out) {
  emit(out);
  owes_ = false;
  step();
  skip();
  return true;
}

}  // namespace vrw::rtl::virim
