// A one-cycle pipeline stage of the geometry unit with valid/ready on both sides: at each
// rising edge it takes one input (when in_valid and its registered in_ready were high), runs
// the block's function and queues the result in a two-entry output register (OutputQueue), so
// it streams one item per clock behind a registered ready (docs/model-pattern.md). The density
// LUT, weight memory and interpolator are stages; the Sobel is one that may emit nothing, or
// owe an output of its own (owes_: a word of a position with no input, under per-ray clipping),
// which it emits at the next edges with room (own()) while its in_ready stays low.
#pragma once
#include <string>
#include <systemc>

#include "models/virim/rtl_models/clock_group.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

struct StageStats {
  uint64_t cycles = 0, items_in = 0, items_out = 0, output_stall_cycles = 0;
};

template <typename In, typename Out>
class PipeStage : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_out<bool> in_ready{"in_ready"};
  sc_core::sc_in<In> in_data{"in_data"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_in<bool> out_ready{"out_ready"};
  sc_core::sc_out<Out> out_data{"out_data"};

  const StageStats& stage_stats() const { return st_; }
  void trace_ports(vrw::sc::VcdTrace& tf, const std::string& n) const {
    tf.trace(in_valid, n + ".in_valid");
    tf.trace(in_ready, n + ".in_ready");
    tf.trace(out_valid, n + ".out_valid");
    tf.trace(out_ready, n + ".out_ready");
    tf.trace(out_data, n + ".out_data");
  }

 protected:
  explicit PipeStage(sc_core::sc_module_name name) : ClockedBlock(name) {
    if (!ClockGroup::adopt([this] { tick(); })) on_clock(&PipeStage::tick);
  }
  // The block's function: returns false when the input produces no output.
  virtual bool process(const In& in, Out& out) = 0;
  // Called at an edge while owes_ (no input is taken then); returns true with an output.
  virtual bool own(Out&) { return false; }
  virtual void reset_state() {}
  bool owes_ = false;  // the block has work of its own: in_ready low until it is done

 private:
  void tick() {
    if (rst_(rst)) {
      q_.clear();
      reset_state();
    } else {
      ++st_.cycles;
      // valid_ and ready_ are what out_valid and in_ready hold at this edge.
      if (valid_ && out_ready_(out_ready))
        q_.pop();
      else if (!q_.empty())
        ++st_.output_stall_cycles;
      if (ready_ && in_valid_(in_valid)) {
        ++st_.items_in;
        Out o{};
        if (process(in_data_(in_data), o)) q_.push(o), ++st_.items_out;
      } else if (owes_ && !q_.full()) {
        Out o{};
        if (own(o)) q_.push(o), ++st_.items_out;
      }
    }
    drive(out_valid, valid_, !q_.empty());
    if (!q_.empty()) drive(out_data, data_, q_.front());
    drive(in_ready, ready_, !q_.full() && !owes_);
  }
  OutputQueue<Out, 2> q_;
  bool valid_ = false, ready_ = false;  // what out_valid, in_ready and out_data hold
  Out data_{};
  Pin<bool> rst_, in_valid_, out_ready_;  // the input lines, read without the port call
  Pin<In> in_data_;
  StageStats st_;
};

}  // namespace vrw::rtl::virim
