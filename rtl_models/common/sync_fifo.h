// A clocked, pin-level FIFO with a valid/ready handshake on both sides: the
// decoupling element between units running at different rates (VIRIM's DSP
// FIFOs, ray buffers). A word moves at a rising edge where the sender's valid
// and the receiver's ready were both high. Ports and occupancy are traceable.
#pragma once
#include <algorithm>
#include <string>
#include <systemc>
#include <vector>

#include "reference/error.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl {

struct SyncFifoParams {
  unsigned depth = 4;
  void validate(const std::string& who) const {
    if (depth == 0 || depth > (1u << 24)) throw param_error(who + ": FIFO depth must be between 1 and 2^24");
  }
};

struct SyncFifoStats {
  uint64_t pushes = 0, pops = 0, full_cycles = 0, empty_cycles = 0;
  unsigned max_occupancy = 0;
};

template <typename T>
class SyncFifo : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"}, rst{"rst"};
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<T> in_data{"in_data"};
  sc_core::sc_out<bool> in_ready{"in_ready"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_out<T> out_data{"out_data"};
  sc_core::sc_in<bool> out_ready{"out_ready"};
  sc_core::sc_signal<unsigned> occupancy{"occupancy"};

  SC_HAS_PROCESS(SyncFifo);
  SyncFifo(sc_core::sc_module_name name, const SyncFifoParams& p) : sc_module(name), p_(p), ring_(p.depth) {
    p_.validate(this->name());
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }

  const SyncFifoStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const {
    const std::string n = name();
    tf.trace(in_valid, n + ".in_valid");
    tf.trace(in_data, n + ".in_data");
    tf.trace(in_ready, n + ".in_ready");
    tf.trace(out_valid, n + ".out_valid");
    tf.trace(out_data, n + ".out_data");
    tf.trace(out_ready, n + ".out_ready");
    tf.trace(occupancy, n + ".occupancy");
  }

 private:
  void tick() {
    if (rst.read()) {
      head_ = count_ = 0;
    } else {
      // Handshakes sampled at this edge: the outputs reflect the count after the previous edge.
      const bool pop = out_ready.read() && count_ > 0;
      const bool push = in_valid.read() && count_ < p_.depth;
      if (count_ == p_.depth) ++stats_.full_cycles;
      if (count_ == 0) ++stats_.empty_cycles;
      if (pop) {
        head_ = (head_ + 1) % p_.depth;
        --count_;
        ++stats_.pops;
      }
      if (push) {
        ring_[(head_ + count_) % p_.depth] = in_data.read();
        ++count_;
        ++stats_.pushes;
      }
      stats_.max_occupancy = std::max(stats_.max_occupancy, count_);
    }
    in_ready.write(count_ < p_.depth);
    out_valid.write(count_ > 0);
    if (count_ > 0) out_data.write(ring_[head_]);
    occupancy.write(count_);
  }

  SyncFifoParams p_;
  std::vector<T> ring_;
  unsigned head_ = 0, count_ = 0;
  SyncFifoStats stats_;
};

}  // namespace vrw::rtl
