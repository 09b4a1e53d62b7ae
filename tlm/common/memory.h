// A TLM-2.0 memory target: byte-addressable storage behind a blocking
// transport with annotated time, and DMI for fast host loads where timing does
// not matter. Models' memories (CFB modules, VoluMem banks, local stores) and
// host-visible register files build on it.
//
// Timing: an access of N bytes costs latency + ceil(N / bytes_per_cycle)
// cycles of `clock`; the cost is added to the transaction's delay (loosely
// timed, for use with a quantum keeper).
#pragma once
#include <tlm_utils/simple_target_socket.h>
#include <cstdint>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "tlm/common/storage.h"

namespace vrw::tlmc {

struct MemoryParams {
  uint64_t size_bytes = 1 << 20;
  sc_core::sc_time clock = sc_core::sc_time(10, sc_core::SC_NS);
  unsigned read_latency = 1, write_latency = 1;  // cycles
  unsigned bytes_per_cycle = 8;
  bool dmi = true;
  void validate(const std::string& who) const;  // throws vrw::Error
};

struct MemoryStats {
  uint64_t reads = 0, writes = 0, bytes_read = 0, bytes_written = 0, errors = 0;
};

class Memory : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<Memory> socket;
  Memory(sc_core::sc_module_name name, const MemoryParams& p);
  const MemoryStats& stats() const { return stats_; }
  const MemoryParams& params() const { return p_; }
  // Untimed host-side view (the functional core, kept apart from transport).
  uint8_t* data() { return mem_.raw(); }
  const uint8_t* data() const { return mem_.raw(); }
  BankedStorage<uint8_t>& storage() { return mem_; }

 private:
  void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
  bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);
  unsigned debug_transport(tlm::tlm_generic_payload& tx);
  MemoryParams p_;
  BankedStorage<uint8_t> mem_;  // one bank of size_bytes
  MemoryStats stats_;
};

}  // namespace vrw::tlmc
