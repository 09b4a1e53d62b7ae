// Contention points for loosely-timed models: a resource serves one transaction at a time
// (a bus, a memory bank, a network link), so a transaction that arrives while it is busy waits.
// The models' TLM time then comes from their units annotating their own delay and from these
// targets adding the wait and the service time, not from a schedule written by hand.
//
// Resource is the untimed core, in cycles of the resource's clock: acquire(ready, service)
// grants the earliest start at or after `ready` when the resource is free and holds it for
// `service` cycles. ResourceTarget wraps it as a TLM-2.0 target: the service time of a
// transaction is latency + ceil(bytes / bytes_per_cycle) cycles; the initiator's ready cycle is
// its local time (sc_time_stamp() + delay), or the `ready` of a CycleStamp extension when the
// initiator counts cycles itself; the target writes start/end into the extension and returns
// the delay to the end. BankedResource is N resources behind one socket, the bank chosen from
// the address (memory banks: VoluMem, DRAM banks).
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <cstdint>
#include <functional>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "reference/error.h"

namespace vrw::tlmc {

struct ResourceStats {
  uint64_t grants = 0, busy_cycles = 0, wait_cycles = 0, bytes = 0, max_wait = 0;
  double utilisation(uint64_t cycles) const { return cycles ? double(busy_cycles) / double(cycles) : 0.0; }
};

class Resource {
 public:
  // Returns the start cycle: max(ready, free), and holds the resource for `service` cycles.
  uint64_t acquire(uint64_t ready, uint64_t service, uint64_t bytes = 0) {
    const uint64_t start = ready > free_ ? ready : free_;
    const uint64_t wait = start - ready;
    stats_.wait_cycles += wait;
    if (wait > stats_.max_wait) stats_.max_wait = wait;
    stats_.busy_cycles += service;
    stats_.bytes += bytes;
    ++stats_.grants;
    free_ = start + service;
    return start;
  }
  uint64_t free_at() const { return free_; }
  const ResourceStats& stats() const { return stats_; }
  void reset() { free_ = 0, stats_ = {}; }

 private:
  uint64_t free_ = 0;
  ResourceStats stats_;
};

// Cycle stamps for initiators that keep their own cycle count (set `ready`; read `start`, `end`).
struct CycleStamp : tlm::tlm_extension<CycleStamp> {
  uint64_t ready = 0, start = 0, end = 0;
  tlm::tlm_extension_base* clone() const override { return new CycleStamp(*this); }
  void copy_from(const tlm::tlm_extension_base& e) override { *this = static_cast<const CycleStamp&>(e); }
};

struct ResourceParams {
  double clock_mhz = 100;
  unsigned bytes_per_cycle = 4;  // service: latency + ceil(bytes / bytes_per_cycle)
  unsigned latency = 0;          // cycles per transaction before its first beat
  void validate(const std::string& who) const;
  sc_core::sc_time period() const { return sc_core::sc_time(1e6 / clock_mhz, sc_core::SC_PS); }
  uint64_t service(uint64_t bytes) const { return latency + (bytes + bytes_per_cycle - 1) / bytes_per_cycle; }
};

class ResourceTarget : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<ResourceTarget> socket{"socket"};
  ResourceTarget(sc_core::sc_module_name name, const ResourceParams& p, size_t banks = 1,
                 std::function<size_t(uint64_t)> bank_of = nullptr);
  const ResourceParams& params() const { return p_; }
  size_t banks() const { return res_.size(); }
  const Resource& bank(size_t i) const { return res_.at(i); }
  ResourceStats total() const;  // summed over banks (max_wait: the largest)
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

 private:
  ResourceParams p_;
  std::vector<Resource> res_;
  std::function<size_t(uint64_t)> bank_of_;
};

}  // namespace vrw::tlmc
