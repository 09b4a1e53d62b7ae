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
  nonempty_.assign((n + 63) / 64, 0);
  for (auto& f : f_) f.ring.resize(p.depth);
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&DspFifos::tick);
}

void DspFifos::account(Fifo& f, uint64_t to) const {
  if (to < f.since) return;
  if (f.count == p_.depth) f.st.full_cycles += to - f.since + 1;
  if (f.count == 0) f.st.empty_cycles += to - f.since + 1;
}

SyncFifoStats DspFifos::stats(size_t d) const {
  Fifo f = f_[d];
  account(f, edge_);
  return f.st;
}

void DspFifos::move(size_t d, bool pop, bool push) {
  Fifo& f = f_[d];
  account(f, edge_);  // the edges that saw the count before this one
  f.since = edge_ + 1;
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
    f.st.max_occupancy = std::max(f.st.max_occupancy, f.count);
  }
  const uint64_t bit = uint64_t(1) << (d % 64);
  nonempty_[d / 64] = f.count > 0 ? nonempty_[d / 64] | bit : nonempty_[d / 64] & ~bit;
  drive(in_ready[d], f.in_ready, f.count < p_.depth);
  drive(out_valid[d], f.out_valid, f.count > 0);
  if (f.count > 0) drive(out_data[d], f.out_data, f.ring[f.head]);
}

void DspFifos::tick() {
  if (in_valid_pins_.empty())
    for (size_t d = 0; d < f_.size(); ++d)
      in_valid_pins_.push_back(pin(in_valid[d])), out_ready_pins_.push_back(pin(out_ready[d]));
  if (rst_(rst)) {
    for (size_t d = 0; d < f_.size(); ++d) {
      Fifo& f = f_[d];
      account(f, edge_);
      f.since = edge_ + 1;
      f.head = f.count = 0;
      nonempty_[d / 64] = 0;
      drive(in_ready[d], f.in_ready, true);
      drive(out_valid[d], f.out_valid, false);
    }
    return;
  }
  ++edge_;
  if (!primed_) {  // the outputs written once
    for (size_t d = 0; d < f_.size(); ++d) {
      drive(in_ready[d], f_[d].in_ready, f_[d].count < p_.depth);
      drive(out_valid[d], f_[d].out_valid, f_[d].count > 0);
    }
    primed_ = true;
  }
  // Handshakes sampled at this edge: the outputs reflect the count after the previous edge
  // (out_valid = count > 0, in_ready = count < depth), so only the other sides' lines are read.
  const size_t n = f_.size();
  for (size_t w = 0; w < n; w += 64) {
    const size_t m = std::min<size_t>(64, n - w);
    uint64_t push = 0, pop = 0;
    for (size_t b = 0; b < m; ++b) push |= uint64_t(*in_valid_pins_[w + b] & (f_[w + b].count < p_.depth)) << b;
    for (uint64_t r = nonempty_[w / 64]; r; r &= r - 1) {
      const unsigned b = unsigned(__builtin_ctzll(r));
      pop |= uint64_t(*out_ready_pins_[w + b]) << b;
    }
    for (uint64_t any = push | pop; any; any &= any - 1) {
      const unsigned b = unsigned(__builtin_ctzll(any));
      move(w + b, (pop >> b) & 1, (push >> b) & 1);
    }
  }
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
