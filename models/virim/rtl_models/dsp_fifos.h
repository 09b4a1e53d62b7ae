// The DSP FIFOs (Section 3.3): "each DSP receives its values from a first-in-first-out (FIFO)
// buffer that can be accessed asynchronously", one per DSP, at pin level. n FIFOs are one
// clocked process over their states (docs/model-pattern.md: n lanes, one process), each with
// its own valid/ready pair on both sides; the bus's data lines are shared (broadcast). Per FIFO
// the kit SyncFifo's behaviour: a word moves at a rising edge where the sender's valid and the
// receiver's ready were both high; ready = not full, valid = not empty, the head on out_data.
// Simulation speed: at an edge the process reads every in_valid line and the non-empty FIFOs'
// out_ready lines into bit masks and visits only the FIFOs whose in_valid is high and the non-empty ones whose
// out_ready is high (no other can move); full and empty cycles are counted per stretch of
// unchanged occupancy. The counts and lines are those of a visit to every FIFO at every edge.
#pragma once
#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/sync_fifo.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

struct DspFifosParams {
  int fifos = 16;
  unsigned depth = 512;
  void validate(const std::string& who) const;
};

class DspFifos : public ClockedBlock {
 public:
  sc_core::sc_vector<sc_core::sc_in<bool>> in_valid;
  sc_core::sc_in<BusWord> in_data{"in_data"};
  sc_core::sc_vector<sc_core::sc_out<bool>> in_ready;
  sc_core::sc_vector<sc_core::sc_out<bool>> out_valid;
  sc_core::sc_vector<sc_core::sc_out<BusWord>> out_data;
  sc_core::sc_vector<sc_core::sc_in<bool>> out_ready;

  DspFifos(sc_core::sc_module_name name, const DspFifosParams& p);
  // FIFO d's occupancy register (as written at the last edge).
  unsigned occupancy(size_t d) const { return f_[d].count; }
  SyncFifoStats stats(size_t d) const;
  size_t fifos() const { return f_.size(); }
  // FIFO d's ports and occupancy, named `prefix`.in_valid ... `prefix`.occupancy.
  void trace(vrw::sc::VcdTrace& tf, size_t d, const std::string& prefix) const;

 private:
  struct Fifo {
    std::vector<BusWord> ring;
    unsigned head = 0, count = 0;
    bool in_ready = false, out_valid = false;  // what the outputs hold
    BusWord out_data;
    SyncFifoStats st;
    uint64_t since = 1;  // the first edge that saw the present count (full/empty counted up to it)
  };
  void tick();
  // FIFO d at this edge with its pre-edge count: pop and/or push, counts, outputs.
  void move(size_t d, bool pop, bool push);
  void account(Fifo& f, uint64_t to) const;                  // full/empty cycles of edges since .. to
  std::vector<const bool*> in_valid_pins_, out_ready_pins_;  // pin(in_valid[d]), pin(out_ready[d])
  std::vector<uint64_t> nonempty_;                           // bit masks of 64 FIFOs per word
  uint64_t edge_ = 0;                                        // edges counted (not in reset)
  DspFifosParams p_;
  std::vector<Fifo> f_;
  Pin<bool> rst_;  // the input lines, read without the port call
  Pin<BusWord> in_data_;
  bool primed_ = false;  // the outputs were written once
};

}  // namespace vrw::rtl::virim
