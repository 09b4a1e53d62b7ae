#include "models/virim/rtl_models/bus.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void BusParams::validate(const std::string& who) const { check_range(who, "DSPs", dsps, 1, 256); }

Bus::Bus(sc_core::sc_module_name name, const BusParams& p)
    : ClockedBlock(name), out_valid("out_valid"), out_ready("out_ready"), p_(p) {
  p_.validate(this->name());
  out_valid.init(size_t(p.dsps));
  out_ready.init(size_t(p.dsps));
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&Bus::tick);
}

void Bus::configure(int width, int planes) {
  check_range(name(), "width", width, 1, 4096);
  check_range(name(), "planes", planes, 1, 4096);
  W_ = width, P_ = planes;
}

void Bus::tick() {
  if (rst_(rst)) {
    q_.clear();
  } else {
    ++st_.cycles;
    if (!q_.empty()) {
      const int d = q_.front().dsp;
      const bool valid = d == target_;  // out_valid[d] as written at the previous edge
      if (out_ready_pins_.empty())
        for (auto& r : out_ready) out_ready_pins_.push_back(pin(r));
      if (valid && *out_ready_pins_[size_t(d)]) {
        q_.pop();
        ++st_.transfers;
        st_.bytes += kWordBytes;
      } else if (valid) {
        ++st_.full_stall_cycles;
      }
    } else {
      ++st_.idle_cycles;
    }
    if (ready_ && in_valid_(in_valid)) {
      const PlaneWord& in = in_data_(in_data);
      const Slot s{in.w, in.plane % p_.dsps};
      ++accepted_;
      if (!(drop_every_ && accepted_ % drop_every_ == 0)) q_.push(s);
    }
  }
  const int d = q_.empty() ? -1 : q_.front().dsp;
  if (d != target_) {  // one valid line per FIFO: only the two that change are written
    if (target_ >= 0) out_valid[size_t(target_)].write(false);
    if (d >= 0) out_valid[size_t(d)].write(true);
    target_ = d;
  }
  if (d >= 0) drive(out_data, data_, q_.front().w);
  drive(in_ready, ready_, !q_.full());
}

BusStats Bus::stats() const {
  BusStats s = st_;
  s.utilisation = s.cycles ? double(s.transfers) / double(s.cycles) : 0.0;
  return s;
}

void Bus::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(in_ready, n + ".in_ready");
  tf.trace(out_data, n + ".data");
  tf.trace(target_, n + ".target");
}

}  // namespace vrw::rtl::virim
