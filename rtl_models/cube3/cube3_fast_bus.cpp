#include "cube3_fast_bus.h"

#include <algorithm>
#include <cmath>

namespace vrw::rtl::cube3 {

void FastBusParams::validate(const std::string& who) const {
  if (n < 1) throw param_error(who + ": beam length n must be positive");
  if (width < 1 || width > n)
    throw param_error(who + ": bus width " + std::to_string(width) + " must be between 1 and n = " + std::to_string(n) +
                      " voxels per cycle");
  if (!(clock_mhz > 0) || !std::isfinite(clock_mhz) || clock_mhz > 1e5)
    throw param_error(who + ": bus clock must be a positive frequency in MHz (at most 100000)");
  if (voxel_bits < 1 || voxel_bits > 16) throw param_error(who + ": voxel_bits must be 1..16");
}

FastBus::FastBus(sc_core::sc_module_name name, const FastBusParams& p) : sc_module(name), p_(p) {
  p_.validate(this->name());
  latch_[0] = latch_[1] = LaneVec<uint16_t>(size_t(p_.n));
  word_ = LaneVec<uint16_t>(size_t(p_.width));
  bus_data.initialize(word_);
  SC_METHOD(tick);
  sensitive << clk.pos();
  dont_initialize();
}

void FastBus::tick() {
  if (rst.read()) {
    head_ = count_ = pos_ = 0;
    beam_ready.write(false);
    bus_valid.write(false);
    return;
  }
  if (beam_valid.read() && beam_ready.read()) {
    const int slot = (head_ + count_) & 1;
    latch_[slot] = beam.read();
    check_lanes(latch_[slot], size_t(p_.n), name());
    latch_tag_[slot] = beam_tag.read();
    ++count_;
  }
  bool sent = false;
  if (count_ > 0) {
    const BeamTag& tag = latch_tag_[head_];
    if (tag.prp <= wr_limit.read()) {
      const int cnt = std::min(p_.width, p_.n - pos_);
      const auto& src = latch_[head_].v;
      std::copy(src.begin() + pos_, src.begin() + pos_ + cnt, word_.v.begin());
      std::fill(word_.v.begin() + cnt, word_.v.end(), uint16_t(0));
      bus_data.write(word_);
      bus_tag.write(tag);
      bus_pos.write(pos_);
      bus_count.write(cnt);
      sent = true;
      ++stats_.busy_cycles;
      ++stats_.words;
      stats_.voxels += uint64_t(cnt);
      pos_ += cnt;
      if (pos_ >= p_.n) {
        pos_ = 0;
        head_ ^= 1;
        --count_;
        ++stats_.beams;
      }
    } else {
      ++stats_.credit_stalls;
    }
  }
  bus_valid.write(sent);
  beam_ready.write(count_ < 2);
}

void FastBus::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(beam_valid, n + ".beam_valid");
  tf.trace(beam_ready, n + ".beam_ready");
  tf.trace(wr_limit, n + ".wr_limit");
  tf.trace(bus_valid, n + ".bus_valid");
  trace_lanes(tf, word_, n + ".bus_data");
  tf.trace(bus_tag, n + ".bus_tag");
  tf.trace(bus_pos, n + ".bus_pos");
  tf.trace(bus_count, n + ".bus_count");
}

}  // namespace vrw::rtl::cube3
