// Cube-3's Fast Bus: the global bus that carries the beams of every PRP from
// the CFB to the discrete ray buffers of the TRILIN units (Section 5.2). It is
// the machine's bottleneck: "achievable frame rates are limited only by the
// data-transfer rate on the Fast Bus" (Section 5.3).
//
// Width (voxels per cycle) and clock are parameters. A beam of n voxels takes
// ceil(n / width) bus cycles; the bus holds up to two beams (the one on the
// wires and the next, so the CFB's next access overlaps the transfer). A word
// for PRP p is only sent once the ray buffers grant p (wr_limit >= p): the
// ray buffers are a ring of a few PRP slots and the bus must not overrun them.
// Each word carries the beam's tag and the beam position of its first lane.
//
// Statistics: busy cycles (a word on the bus), voxels and bytes carried, and
// cycles a beam waited for a free ray buffer; utilisation = busy / cycles of
// the frame (the machine divides by its frame cycles).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>

#include "models/cube3/rtl_models/beam_tag.h"
#include "models/cube3/rtl_models/latency.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct FastBusParams {
  int n = 16;            // beam length (the CFB edge)
  int width = 1;         // voxels per bus cycle, 1..n
  double clock_mhz = 8;  // bus clock (the machine's clock)
  int voxel_bits = 16;   // bits per voxel on the bus (bytes counted from it)
  void validate(const std::string& who) const;
  sc_core::sc_time period() const { return sc_core::sc_time(1e6 / clock_mhz, sc_core::SC_PS); }
};

struct FastBusStats {
  uint64_t busy_cycles = 0, words = 0, voxels = 0, beams = 0;
  uint64_t credit_stalls = 0;  // a beam was ready but its PRP had no ray buffer yet
  double bytes(int voxel_bits) const { return double(voxels) * voxel_bits / 8.0; }
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FastBusStats, busy_cycles, words, voxels, beams, credit_stalls)

class FastBus : public ClockedBlock {
 public:
  // Beams from the CFB.
  sc_core::sc_in<bool> beam_valid{"beam_valid"};
  sc_core::sc_out<bool> beam_ready{"beam_ready"};
  sc_core::sc_in<LaneVec<uint16_t>> beam{"beam"};
  sc_core::sc_in<BeamTag> beam_tag{"beam_tag"};
  // Credit from the ray buffers: the highest PRP that may be written.
  sc_core::sc_in<int> wr_limit{"wr_limit"};
  // The bus wires.
  sc_core::sc_out<bool> bus_valid{"bus_valid"};
  sc_core::sc_out<LaneVec<uint16_t>> bus_data{"bus_data"};
  sc_core::sc_out<BeamTag> bus_tag{"bus_tag"};
  sc_core::sc_out<int> bus_pos{"bus_pos"};      // beam position of lane 0
  sc_core::sc_out<int> bus_count{"bus_count"};  // valid lanes in this word

  FastBus(sc_core::sc_module_name name, const FastBusParams& p);
  const FastBusParams& params() const { return p_; }
  const FastBusStats& stats() const { return stats_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  FastBusParams p_;
  FastBusStats stats_;
  // Two beam latches: the one on the wires and the next, so the CFB's next access overlaps the transfer.
  OutputQueue<TaggedBeam, latency::kBusLatchEntries> latch_;
  int pos_ = 0;
  LaneVec<uint16_t> word_;
};

}  // namespace vrw::rtl::cube3
