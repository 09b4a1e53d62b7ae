#include "models/virim/rtl_models/dsp_array.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void DspArrayParams::validate(const std::string& who) const {
  check_range(who, "DSPs", dsps, 1, 256);
  check_range(who, "cycles per element", cycles_per_element, 1u, 10000u);
  check_range(who, "light pass cycles per column", light_pass_cycles, 0u, 10000u);
}

DspArray::DspArray(sc_core::sc_module_name name, const DspArrayParams& p)
    : ClockedBlock(name), in_valid("in_valid"), in_data("in_data"), in_ready("in_ready"), p_(p) {
  p_.validate(this->name());
  in_valid.init(size_t(p.dsps));
  in_data.init(size_t(p.dsps));
  in_ready.init(size_t(p.dsps));
  dsp_.resize(size_t(p.dsps));
  ready_.assign(size_t(p.dsps), 0);
  valid_pins_.assign(size_t(p.dsps), nullptr);
  data_pins_.assign(size_t(p.dsps), nullptr);
  words_n_ = (size_t(p.dsps) + 63) / 64;
  wake_.assign(size_t(p.dsps), kNever);
  ready_mask_.assign(words_n_, 0), far_mask_.assign(words_n_, 0), ring_.assign(kRing * words_n_, 0);
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&DspArray::tick);
}

void DspArray::configure(int width, int slices, int planes, std::vector<WordRange> words, uint16_t outside) {
  check_range(name(), "width", width, 1, 4096);
  check_range(name(), "slices", slices, 1, 8192);
  check_range(name(), "planes", planes, 1, 4096);
  prog_.validate(name(), slices);
  W_ = width, K_ = slices, P_ = planes;
  if (!words.empty() && words.size() != size_t(width) * size_t(planes))
    throw param_error(std::string(name()) + ": the word table holds " + std::to_string(words.size()) +
                      " entries, the frame needs " + std::to_string(size_t(width) * size_t(planes)));
  words_ = std::move(words), outside_ = outside;
  run_ = std::make_unique<HeidelbergProgram>(prog_, W_, K_);
  pixels_.assign(size_t(P_) * size_t(W_) * 4, 0);
  const int64_t one = int64_t(1) << prog_.accum_bits;
  cycle_ = 0;
  // The in_ready lines (ready_, ready_mask_) keep their values into the frame.
  wake_.assign(size_t(p_.dsps), kNever);
  far_mask_.assign(words_n_, 0), ring_.assign(kRing * words_n_, 0);
  finished_ = 0;
  last_free_ = 0;
  for (int i = 0; i < p_.dsps; ++i) {
    Dsp& d = dsp_[size_t(i)];
    d = Dsp{};
    valid_pins_[size_t(i)] = pin(in_valid[size_t(i)]);
    data_pins_[size_t(i)] = pin(in_data[size_t(i)]);
    for (int pl = i; pl < P_; pl += p_.dsps) d.planes.push_back(pl);
    d.state.resize(d.planes.size());
    for (auto& s : d.state) s.reset(W_, one);
    d.finished = d.planes.empty();
    d.st.planes = int(d.planes.size());
    advance(d);                                                  // rows with no words before the first
    if (d.busy_until > 1) d.st.busy_cycles += d.busy_until - 1;  // edges 1 .. busy_until-1
    schedule(size_t(i));
  }
  running_ = true;
}

void DspArray::schedule(size_t i) {
  Dsp& d = dsp_[i];
  if (d.finished) {
    ++finished_;
    last_free_ = std::max(last_free_, d.busy_until);
    d.finished_at = cycle_;
  } else {
    const uint64_t e = std::max<uint64_t>(cycle_ + 1, d.busy_until > 0 ? d.busy_until - 1 : 0);
    const uint64_t bit = uint64_t(1) << (i % 64);
    if (e - cycle_ < kRing) {
      ring_[(e % kRing) * words_n_ + i / 64] |= bit;
    } else {
      wake_[i] = e;
      far_mask_[i / 64] |= bit;
    }
  }
}

void DspArray::receive(Dsp& d, const BusWord& w) {
  d.state[size_t(d.pi)].store(d.k, d.u, w.rho, w.gx, w.gy);
  ++d.st.elements;
  d.busy_until = cycle_ + p_.cycles_per_element;
  ++d.u;
  advance(d);
}

void DspArray::advance(Dsp& d) {
  while (!d.finished) {
    if (d.u == W_) {
      row_end(d);
      continue;
    }
    if (words_.empty()) return;
    const WordRange& r = words_[size_t(d.planes[size_t(d.pi)]) * size_t(W_) + size_t(d.u)];
    if (d.k >= r.lo && d.k <= r.hi) return;  // this element comes over the FIFO
    d.state[size_t(d.pi)].store(d.k, d.u, outside_, 0, 0);
    ++d.u;
  }
}

void DspArray::row_end(Dsp& d) {
  PlaneState& s = d.state[size_t(d.pi)];
  d.u = 0;
  // Slice d.k of this plane is complete: shade slice d.k - 1.
  const int k = d.k - 1;
  if (k >= 0 && k < K_) {
    if (run_->slice(s, k)) {
      const uint64_t extra = uint64_t(p_.light_pass_cycles) * uint64_t(W_);
      d.busy_until += extra;
      d.st.light_pass_cycles += extra;
    }
    if (k == K_ - 1) {
      run_->pixels(s, &pixels_[size_t(d.planes[size_t(d.pi)]) * size_t(W_) * 4]);
      d.st.shaded += s.shaded;
      d.st.early_terminated += s.early_terminated;
    }
  }
  if (++d.pi == int(d.planes.size())) {
    d.pi = 0;
    if (++d.k > K_) d.finished = true;
  }
}

void DspArray::tick() {
  bool all = true;
  if (!rst_(rst) && running_) {
    ++cycle_;
    uint64_t* ring = &ring_[(cycle_ % kRing) * words_n_];
    for (size_t w = 0; w < words_n_; ++w) {
      uint64_t take = 0;  // ready as written at the last edge, and valid
      for (uint64_t r = ready_mask_[w]; r; r &= r - 1) {
        const unsigned b = unsigned(__builtin_ctzll(r));
        take |= uint64_t(*valid_pins_[w * 64 + b]) << b;
      }
      uint64_t wake = ring[w];
      ring[w] = 0;
      for (uint64_t f = far_mask_[w]; f; f &= f - 1) {
        const unsigned b = unsigned(__builtin_ctzll(f));
        if (wake_[w * 64 + b] == cycle_) wake |= uint64_t(1) << b, far_mask_[w] &= ~(uint64_t(1) << b);
      }
      for (; take; take &= take - 1) {
        const unsigned b = unsigned(__builtin_ctzll(take));
        const size_t i = w * 64 + b;
        Dsp& d = dsp_[i];
        receive(d, *data_pins_[i]);
        d.st.busy_cycles += d.busy_until - cycle_;                // edges cycle_ .. busy_until-1
        if (!d.finished && cycle_ + 1 >= d.busy_until) continue;  // ready again at the next edge
        drive(in_ready[i], ready_[i], uint8_t(0));
        ready_mask_[w] &= ~(uint64_t(1) << b);
        schedule(i);
      }
      // Those whose element ends by the next edge: ready for it (as written at this edge).
      ready_mask_[w] |= wake;
      for (; wake; wake &= wake - 1) {
        const size_t i = w * 64 + unsigned(__builtin_ctzll(wake));
        drive(in_ready[i], ready_[i], uint8_t(1));
      }
    }
    all = finished_ == p_.dsps && cycle_ + 1 >= last_free_;
  } else {
    all = false;
    for (int i = 0; i < p_.dsps; ++i) {
      const Dsp& d = dsp_[size_t(i)];
      drive(in_ready[size_t(i)], ready_[size_t(i)], uint8_t(running_ && !d.finished && cycle_ + 1 >= d.busy_until));
    }
    for (size_t w = 0; w < words_n_; ++w) ready_mask_[w] = 0;
    for (size_t i = 0; i < ready_.size(); ++i) ready_mask_[i / 64] |= uint64_t(ready_[i] != 0) << (i % 64);
  }
  busy0_ = running_ && cycle_ < dsp_[0].busy_until;
  if (all) running_ = false;
  drive(done, done_, all || (done_ && !running_));
}

DspArrayStats DspArray::stats() const {
  DspArrayStats s;
  s.cycles = cycle_;
  for (const auto& d : dsp_) {
    DspStats t = d.st;
    // Not computing from max(busy_until, 1) on: idle once finished, starved before.
    if (d.finished) {
      const uint64_t from = std::max<uint64_t>({d.busy_until, d.finished_at, 1});
      t.idle_cycles = cycle_ >= from ? cycle_ - from + 1 : 0;
    }
    t.starved_cycles = cycle_ - std::min(cycle_, t.busy_cycles + t.idle_cycles);
    s.dsp.push_back(t);
    s.elements += t.elements;
    s.busy_cycles += t.busy_cycles;
    s.idle_cycles += t.idle_cycles;
    s.starved_cycles += t.starved_cycles;
  }
  s.busy_fraction = s.cycles && !dsp_.empty() ? double(s.busy_cycles) / double(s.cycles * dsp_.size()) : 0.0;
  return s;
}

void DspArray::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(done, n + ".done");
  tf.trace(busy0_, n + ".dsp0.busy");
}

}  // namespace vrw::rtl::virim
