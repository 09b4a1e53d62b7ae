// The bus from the geometry unit to the ray-casting unit (Section 3.3): "a peak transfer rate
// of 240MBytes per second at 40MHz" - one 6-byte word (density and two gradients, 16 bits
// each) per clock, broadcast on shared data lines with one valid line per DSP FIFO; the FIFO
// whose valid is high and whose registered ready is high takes the word at the edge.
// Words arrive in the geometry unit's order (slice k, plane p, column u), each with its plane
// from the Sobel; plane p of the module belongs to DSP p mod n ("one or more scanlines per
// DSP"). A word for a full FIFO waits on the bus and stalls the geometry unit behind it
// (back-pressure).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

struct BusParams {
  int dsps = 16;
  void validate(const std::string& who) const;
};

struct BusStats {
  uint64_t cycles = 0, transfers = 0, bytes = 0, full_stall_cycles = 0, idle_cycles = 0;
  double utilisation = 0;  // transfers per clock (1 = 240 MB/s at 40 MHz)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BusStats, cycles, transfers, bytes, full_stall_cycles, idle_cycles, utilisation)

class Bus : public ClockedBlock {
 public:
  static constexpr unsigned kWordBytes = 6;
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_out<bool> in_ready{"in_ready"};
  sc_core::sc_in<PlaneWord> in_data{"in_data"};
  sc_core::sc_vector<sc_core::sc_out<bool>> out_valid;
  sc_core::sc_vector<sc_core::sc_in<bool>> out_ready;
  sc_core::sc_out<BusWord> out_data{"out_data"};

  Bus(sc_core::sc_module_name name, const BusParams& p);
  void configure(int width, int planes);
  // Drop every `drop_every`-th word instead of delivering it (fault injection; 0 = never).
  void inject_drop(uint64_t drop_every) { drop_every_ = drop_every; }
  BusStats stats() const;
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  struct Slot {
    BusWord w;
    int dsp = 0;
  };
  void tick();
  BusParams p_;
  int W_ = 1, P_ = 1;
  uint64_t drop_every_ = 0, accepted_ = 0;
  OutputQueue<Slot, 2> q_;
  // What the outputs hold: the one valid line that is high (-1: none; also the traced register
  // `target`, the DSP the word on the bus is for), in_ready and the data lines.
  int target_ = -1;
  bool ready_ = false;
  BusWord data_;
  Pin<bool> rst_, in_valid_;                 // the input lines, read without the port call
  std::vector<const bool*> out_ready_pins_;  // pin(out_ready[d])
  Pin<PlaneWord> in_data_;
  BusStats st_;
};

}  // namespace vrw::rtl::virim
