#include "models/virim/rtl_models/dsp_array.h"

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
  for (int i = 0; i < p_.dsps; ++i) {
    Dsp& d = dsp_[size_t(i)];
    const bool ready = d.ready;  // the in_ready line keeps its value into the frame
    d = Dsp{};
    d.ready = ready;
    d.valid_pin = pin(in_valid[size_t(i)]);
    for (int pl = i; pl < P_; pl += p_.dsps) d.planes.push_back(pl);
    d.state.resize(d.planes.size());
    for (auto& s : d.state) s.reset(W_, one);
    d.finished = d.planes.empty();
    d.st.planes = int(d.planes.size());
    advance(d);  // rows with no words before the first
  }
  running_ = true;
  cycle_ = 0;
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
    for (int i = 0; i < p_.dsps; ++i) {
      Dsp& d = dsp_[size_t(i)];
      const bool took = d.ready && *d.valid_pin;
      if (took) receive(d, in_data[size_t(i)].read());
      const bool computing = cycle_ < d.busy_until;
      if (computing)
        ++d.st.busy_cycles;
      else if (!d.finished)
        ++d.st.starved_cycles;
      else
        ++d.st.idle_cycles;
      const bool free_next = cycle_ + 1 >= d.busy_until;
      all = all && d.finished && free_next;
      // Ready for the next edge: idle by then and expecting words.
      drive(in_ready[size_t(i)], d.ready, !d.finished && free_next);
    }
  } else {
    all = false;
    for (int i = 0; i < p_.dsps; ++i) {
      Dsp& d = dsp_[size_t(i)];
      drive(in_ready[size_t(i)], d.ready, running_ && !d.finished && cycle_ + 1 >= d.busy_until);
    }
  }
  busy0_ = running_ && cycle_ < dsp_[0].busy_until;
  if (all) running_ = false;
  drive(done, done_, all || (done_ && !running_));
}

DspArrayStats DspArray::stats() const {
  DspArrayStats s;
  s.cycles = cycle_;
  for (const auto& d : dsp_) {
    s.dsp.push_back(d.st);
    s.elements += d.st.elements;
    s.busy_cycles += d.st.busy_cycles;
    s.idle_cycles += d.st.idle_cycles;
    s.starved_cycles += d.st.starved_cycles;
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
