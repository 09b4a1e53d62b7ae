#include "models/cube3/rtl_models/fast_bus.h"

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

FastBus::FastBus(sc_core::sc_module_name name, const FastBusParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  latch_ = decltype(latch_)({LaneVec<uint16_t>(size_t(p_.n)), BeamTag{}});
  word_ = LaneVec<uint16_t>(size_t(p_.width));
  bus_data.initialize(word_);
  on_clock(&FastBus::tick);
}

void FastBus::tick() {
  if (rst.read()) {
    latch_.clear();
    pos_ = 0;
    beam_ready.write(false);
    bus_valid.write(false);
    return;
  }
  if (beam_valid.read() && beam_ready.read()) {
    TaggedBeam& slot = latch_.back_slot();
    slot.beam = beam.read();
    check_lanes(slot.beam, size_t(p_.n), name());
    slot.tag = beam_tag.read();
    latch_.push();
  }
  bool sent = false;
  if (!latch_.empty()) {
    const BeamTag& tag = latch_.front().tag;
    if (tag.discard || tag.prp <= wr_limit.read()) {
      const int cnt = std::min(p_.width, p_.n - pos_);
      const auto& src = latch_.front().beam.v;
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
        latch_.pop();
        ++stats_.beams;
      }
    } else {
      ++stats_.credit_stalls;
    }
  }
  bus_valid.write(sent);
  beam_ready.write(!latch_.full());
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
