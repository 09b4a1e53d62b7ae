#include "models/virim/rtl_models/neighbour_memory.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

NeighbourMemory::NeighbourMemory(sc_core::sc_module_name name, const NeighbourMemoryParams& p, int trace_bank)
    : ClockedBlock(name), trace_bank_(trace_bank), core_(this->name(), p, trace_bank) {
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&NeighbourMemory::tick);
}

void NeighbourMemory::tick() {
  int event = 0;
  if (rst_(rst)) {
    q_.clear();
    pending_ = false;
  } else {
    ++cycle_;
    ++cycles_;
    if (valid_ && out_ready_(out_ready)) q_.pop();
    if (pending_ && cycle_ >= done_cycle_ && !q_.full()) q_.push(pending_cell_), pending_ = false;
    if (ready_ && in_valid_(in_valid)) {
      const Location& l = in_data_(in_data);
      if (hint_) hint_(l.waddr);
      const unsigned cost = core_.access(l, pending_cell_);
      event = core_.traced_event();
      pending_ = true;
      done_cycle_ = cycle_ + cost;
    }
  }
  drive(out_valid, valid_, !q_.empty());
  if (!q_.empty()) drive(out_data, data_, q_.front());
  // Ready for the next edge: the pending read completes by then and the output register has room.
  drive(in_ready, ready_, (!pending_ || done_cycle_ <= cycle_ + 1) && q_.size() < 2);
  bank_page_ = core_.open_row(trace_bank_);
  bank_hit_ = event == 1;
  bank_miss_ = event == 2;
}

NeighbourMemoryStats NeighbourMemory::stats() const {
  NeighbourMemoryStats s = core_.stats();
  s.cycles = cycles_;
  s.locations_per_cycle = s.cycles ? double(s.locations) / double(s.cycles) : 0.0;
  return s;
}

void NeighbourMemory::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(in_ready, n + ".in_ready");
  tf.trace(in_data, n + ".in_data");
  tf.trace(out_valid, n + ".out_valid");
  tf.trace(out_ready, n + ".out_ready");
  tf.trace(bank_page_, n + ".bank" + std::to_string(trace_bank_) + ".open_page");
  tf.trace(bank_hit_, n + ".bank" + std::to_string(trace_bank_) + ".page_hit");
  tf.trace(bank_miss_, n + ".bank" + std::to_string(trace_bank_) + ".page_miss");
}

}  // namespace vrw::rtl::virim
