#include "models/passthrough/rtl_models/machine.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::passthrough {

void MachineParams::validate(const std::string& who) const {
  ScalerParams{lanes}.validate(who + ".Scaler");
  check_range(who, "memory words", max_words, 1, 1 << 20);
  check_range(who, "clock MHz", clock_mhz, 1e-3, 1e5);
}

RegisterLayout<MachineFrame> register_layout(const MachineParams& p) {
  RegisterLayout<MachineFrame> l("passthrough registers");
  l.constant("magic", 0x5CA1E001u);
  l.field(
      "scaler.gain", [](auto& f) -> auto& { return f.scaler.gain; }, 0, 65535);
  l.field(
      "scaler.shift", [](auto& f) -> auto& { return f.scaler.shift; }, 0, 16);
  l.field(
      "words", [](auto& f) -> auto& { return f.words; }, 1, p.max_words);
  return l;
}

namespace {
sc_core::sc_time validated_period(const MachineParams& p, const std::string& who) {
  p.validate(who);
  return sc_core::sc_time(1e6 / p.clock_mhz, sc_core::SC_PS);
}
}  // namespace

Machine::Machine(sc_core::sc_module_name name, const MachineParams& p)
    : sc_module(name),
      clk("clk", validated_period(p, std::string(name))),
      p_(p),
      in_(std::string(name) + ".input", 1, size_t(p.max_words) * size_t(p.lanes)),
      out_(std::string(name) + ".output", 1, size_t(p.max_words) * size_t(p.lanes)),
      word_(size_t(p.lanes)) {
  regs_ = RegisterWords("passthrough registers", register_layout(p_).words());
  scaler_ = std::make_unique<Scaler>("Scaler", ScalerParams{p_.lanes});
  scaler_->clk(clk), scaler_->rst(rst_);
  to_scaler_.data.write(word_);
  to_scaler_.bind_consumer(scaler_->in_valid, scaler_->in_ready, scaler_->in_data);
  from_scaler_.bind_producer(scaler_->out_valid, scaler_->out_ready, scaler_->out_data);
  // One clocked process for control, writer and reader: they share the frame counters, and
  // separate processes at one edge would run in an order SystemC does not define.
  SC_METHOD(tick);
  sensitive << clk.posedge_event();
  dont_initialize();
}

void Machine::write_register(size_t i, uint32_t v) { regs_.write(i, v, busy()); }

void Machine::request_start() {
  if (busy()) throw param_error("passthrough: start while a frame is running");
  register_layout(p_).decode(regs_.words(), f_);  // a bad register file is reported to the host at once
  scaler_->configure(f_.scaler);
  done_ = false;
  start_req_ = true;
}

void Machine::tick() {
  control();
  writer();
  reader();
}

void Machine::control() {
  ++cycle_;
  if (start_req_) {
    start_req_ = false;
    running_ = reading_ = true;
    start_cycle_ = cycle_;
    next_read_ = written_ = 0;
  }
}

void Machine::reader() {
  if (!reading_) return;
  if (to_scaler_.fires()) ++next_read_;  // the word on the wires was taken at this edge
  if (cycle_ == start_cycle_) {          // the start edge: the first word goes out at the next
    to_scaler_.valid.write(false);
    return;
  }
  const bool more = next_read_ < f_.words;
  if (more) {
    for (int l = 0; l < p_.lanes; ++l) word_[size_t(l)] = in_.at(0, size_t(next_read_) * size_t(p_.lanes) + size_t(l));
    to_scaler_.data.write(word_);
  } else {
    reading_ = false;
  }
  to_scaler_.valid.write(more);
}

void Machine::writer() {
  from_scaler_.ready.write(true);  // the output memory takes a word every clock
  if (!running_ || !from_scaler_.fires()) return;
  const auto& w = from_scaler_.data.read();
  for (int l = 0; l < p_.lanes; ++l) out_.at(0, size_t(written_) * size_t(p_.lanes) + size_t(l)) = w[size_t(l)];
  if (++written_ == f_.words) {
    running_ = false;
    done_ = true;
    frame_cycles_ = cycle_ - start_cycle_ + 1;
    done_ev_.notify(sc_core::SC_ZERO_TIME);
  }
}

void Machine::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(clk, n + ".clk");
  to_scaler_.trace(tf, n + ".to_scaler");
  scaler_->trace(tf);
}

}  // namespace vrw::rtl::passthrough
