// The Element Interconnect Bus's data network: four 16-byte rings, two each way, at half the
// core clock, twelve ring stops in their physical order ([HB] ch.1, [EIB]). The data arbiter
// grants a packet (at most 128 bytes) a ring going the short way round (never more than half
// way, max_hops), when the ring has fewer than three transfers in flight and none of them uses
// a ring segment this packet needs; the source's write ramp and the destination's read ramp
// each carry 16 bytes per bus cycle. Untimed core in bus cycles: the bus target calls it with
// the cycle a packet is ready and gets the cycles it starts and ends.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/cell/tlm/params.h"
#include "tlm/common/resource.h"

namespace vrw::cellbe {

struct RingStats {
  uint64_t grants = 0, bytes = 0, wait_bus_cycles = 0, beat_bus_cycles = 0, segment_bus_cycles = 0;
  int max_concurrent = 0;
  double utilisation = 0;  // segment-cycles used / (elapsed bus cycles x 12 segments), set by Eib::stats
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RingStats, grants, bytes, wait_bus_cycles, beat_bus_cycles, segment_bus_cycles,
                                   max_concurrent, utilisation)

struct EibStats {
  std::vector<RingStats> rings;
  uint64_t packets = 0, bytes = 0, elapsed_bus_cycles = 0, ramp_wait_bus_cycles = 0;
  double gbytes_per_s = 0;  // bytes over the elapsed time
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EibStats, rings, packets, bytes, elapsed_bus_cycles, ramp_wait_bus_cycles,
                                   gbytes_per_s)

struct EibGrant {
  uint64_t start = 0, end = 0;  // bus cycles: first beat on the ring, last beat delivered
  int ring = -1, hops = 0;
  bool clockwise = true;
};

class Eib {
 public:
  Eib(const EibParams& p, double core_mhz);
  const EibParams& params() const { return p_; }
  // One packet (<= packet_bytes) from stop src to stop dst, ready at bus cycle `ready`.
  EibGrant packet(int src, int dst, uint32_t bytes, uint64_t ready);
  // A transfer of any size: split into packets, each arbitrated; returns the last packet's
  // end (and the first's start).
  EibGrant transfer(int src, int dst, uint64_t bytes, uint64_t ready);
  // Number of transfers on ring r at bus cycle t (for the waveform).
  int occupancy(int ring, uint64_t t) const;
  EibStats stats() const;

 private:
  struct Busy {
    uint64_t start, end;
    uint32_t segments;  // bit k: the segment from stop k to stop k+1 (either direction)
  };
  bool fits(const std::vector<Busy>& ring, uint64_t s, uint64_t e, uint32_t seg) const;
  EibParams p_;
  double core_mhz_;
  std::vector<std::vector<Busy>> busy_;  // per ring, reservations not yet known to be over
  std::vector<RingStats> rs_;
  std::vector<tlmc::Resource> out_ramp_, in_ramp_;
  std::vector<uint64_t> cand_;  // scratch: candidate start cycles (kept to save an allocation per packet)
  uint64_t packets_ = 0, bytes_ = 0, first_ = UINT64_MAX, last_ = 0, ramp_wait_ = 0;
};

}  // namespace vrw::cellbe
