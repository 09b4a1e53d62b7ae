#include "models/virim/rtl_models/dsp_fifos.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void DspFifosParams::validate(const std::string& who) const {
  check_range(who, "FIFOs", fifos, 1, 256);
  check_range(who, "FIFO depth", depth, 1u, 1u << 20);
}

DspFifos::DspFifos(sc_core::sc_module_name name, const DspFifosParams& p)
    : ClockedBlock(name),
      in_valid("in_valid"),
      in_ready("in_ready"),
      out_valid("out_valid"),
      out_data("out_data"),
      out_ready("out_ready"),
      p_(p) {
  p_.validate(this->name());
  const size_t n = size_t(p.fifos);
  in_valid.init(n), in_ready.init(n), out_valid.init(n), out_data.init(n), out_ready.init(n);
  f_.resize(n);
  for (auto& f : f_) f.ring.resize(p.depth);
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&DspFifos::tick);
}

void DspFifos::tick() {
  if (!f_[0].in_valid_pin)
    for (size_t d = 0; d < f_.size(); ++d)
      f_[d].in_valid_pin = pin(in_valid[d]), f_[d].out_ready_pin = pin(out_ready[d]);
  const bool reset = rst_(rst);
  for (size_t d = 0; d < f_.size(); ++d) {
    Fifo& f = f_[d];
    bool moved = reset || !primed_;  // the outputs follow head and count only
    if (reset) {
      f.head = f.count = 0;
    } else {
      // Handshakes sampled at this edge: the outputs reflect the count after the previous edge
      // (out_valid = count > 0, in_ready = count < depth), so only those lines are read.
      const bool pop = f.count > 0 && *f.out_ready_pin;
      const bool push = f.count < p_.depth && *f.in_valid_pin;
      if (f.count == p_.depth) ++f.st.full_cycles;
      if (f.count == 0) ++f.st.empty_cycles;
      if (pop) {
        f.head = f.head + 1 == p_.depth ? 0 : f.head + 1;
        --f.count;
        ++f.st.pops;
      }
      if (push) {
        const unsigned tail = f.head + f.count;
        f.ring[tail >= p_.depth ? tail - p_.depth : tail] = in_data_(in_data);
        ++f.count;
        ++f.st.pushes;
      }
      f.st.max_occupancy = std::max(f.st.max_occupancy, f.count);
      moved = moved || pop || push;
    }
    if (!moved) continue;
    drive(in_ready[d], f.in_ready, f.count < p_.depth);
    drive(out_valid[d], f.out_valid, f.count > 0);
    if (f.count > 0) drive(out_data[d], f.out_data, f.ring[f.head]);
  }
  primed_ = true;
}

void DspFifos::trace(vrw::sc::VcdTrace& tf, size_t d, const std::string& n) const {
  tf.trace(in_valid[d], n + ".in_valid");
  tf.trace(in_data, n + ".in_data");
  tf.trace(in_ready[d], n + ".in_ready");
  tf.trace(out_valid[d], n + ".out_valid");
  tf.trace(out_data[d], n + ".out_data");
  tf.trace(out_ready[d], n + ".out_ready");
  tf.trace(f_[d].count, n + ".occupancy");
}

}  // namespace vrw::rtl::virim
