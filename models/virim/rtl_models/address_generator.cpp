#include "models/virim/rtl_models/address_generator.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void AddressConfig::validate(const std::string& who) const {
  check_range(who, "image width", width, 1, 4096);
  check_range(who, "rows", rows, 3, 4098);
  check_range(who, "slices", slices, 1, 8192);
  check_range(who, "position fraction bits", pos_frac_bits, 8, 24);
  check_range(who, "weight fraction bits", weight_frac_bits, 1, pos_frac_bits - 1);
  for (int a = 0; a < 3; ++a) check_range(who, "volume dimension", dims[a], 1, 1 << 14);
}

AddressGenerator::AddressGenerator(sc_core::sc_module_name name) : ClockedBlock(name) {
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&AddressGenerator::tick);
}

void AddressGenerator::configure(const AddressConfig& c) {
  c.validate(name());
  c_ = c;
  rays_.resize(size_t(c.width + 2) * size_t(c.rows));
}

Location AddressGenerator::split(const int64_t P[3], const AddressConfig& c) {
  const int F = c.pos_frac_bits, b = c.weight_frac_bits;
  const int64_t half = int64_t(1) << (F - b - 1), fmask = (int64_t(1) << F) - 1;
  Location l;
  int32_t base[3];
  for (int a = 0; a < 3; ++a) {
    const int64_t R = P[a] + half;
    base[a] = int32_t(R >> F);
    l.waddr = (l.waddr << b) | uint32_t((R & fmask) >> (F - b));
  }
  l.i = base[0], l.j = base[1], l.k = base[2];
  if (c.centres)
    for (int a = 0; a < 3; ++a)
      if (P[a] < 0 || P[a] > (int64_t(c.dims[a] - 1) << F)) l.zero = true;
  return l;
}

void AddressGenerator::advance() {
  if (++u_ > c_.width) {
    u_ = -1;
    if (++r_ == c_.rows) {
      r_ = 0;
      if (++k_ > c_.slices) running_ = false;
    }
  }
}

void AddressGenerator::skip() {
  if (!c_.clip) return;
  while (running_) {
    const size_t ray = this->ray();
    const RayRegisters& ry = rays_[ray];
    if (k_ >= ry.gen_lo && k_ <= ry.gen_hi) return;
    int64_t* P = &pos_[ray * 3];
    for (int a = 0; a < 3; ++a) P[a] += ry.dp[a];  // the register steps all the same
    advance();
  }
}

void AddressGenerator::tick() {
  if (rst_(rst)) {
    running_ = false;
    q_.clear();
  } else {
    ++st_.cycles;
    if (valid_ && out_ready_(out_ready)) q_.pop();
    if (start_(start) && !running_) {
      // Load the position registers from the ray memory.
      pos_.resize(rays_.size() * 3);
      for (size_t r = 0; r < rays_.size(); ++r)
        for (int a = 0; a < 3; ++a) pos_[r * 3 + size_t(a)] = rays_[r].p0[a];
      running_ = true;
      u_ = -1, r_ = 0, k_ = -1;
      skip();
    } else if (running_) {
      if (q_.full()) {
        ++st_.output_stall_cycles;
      } else {
        const size_t ray = this->ray();
        int64_t* P = &pos_[ray * 3];
        q_.push(split(P, c_));
        ++st_.locations;
        for (int a = 0; a < 3; ++a) P[a] += rays_[ray].dp[a];  // fixed-point step to slice k+1
        advance();
        skip();
      }
    } else {
      ++st_.idle_cycles;
    }
  }
  drive(out_valid, valid_, !q_.empty());
  if (!q_.empty()) drive(out_data, data_, q_.front());
}

void AddressGenerator::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(start, n + ".start");
  tf.trace(out_valid, n + ".out_valid");
  tf.trace(out_ready, n + ".out_ready");
  tf.trace(out_data, n + ".out_data");
  tf.trace(u_, n + ".u");
  tf.trace(r_, n + ".row");
  tf.trace(k_, n + ".k");
}

}  // namespace vrw::rtl::virim
