// Base of a bench's host: a TLM-2.0 initiator that drives a machine's host interface as host
// software would (load memories, write registers, start, wait for done, read results). The
// derived host writes its program as an SC_THREAD with these calls; loosely timed: each access
// adds its annotated delay to the host's local time, and sync() waits it off.
//
//   class Cube3Host : public HostDriver {
//     void run() { write(map.base("volume") + off, row.data(), bytes); sync(); ... }
//   };
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <cstdint>
#include <string>
#include <systemc>
#include <tlm>

namespace vrw::sc {

struct HostDriverStats {
  uint64_t transactions = 0, bytes_written = 0, bytes_read = 0;
};

class HostDriver : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<HostDriver> socket{"socket"};
  const HostDriverStats& driver_stats() const { return stats_; }

 protected:
  explicit HostDriver(sc_core::sc_module_name name) : sc_module(name) {}
  // A failed access is an internal error naming the host, the address and the response.
  void write(uint64_t addr, const void* data, unsigned len);
  void read(uint64_t addr, void* data, unsigned len);
  void write32(uint64_t addr, uint32_t v) { write(addr, &v, 4); }
  uint32_t read32(uint64_t addr);
  uint64_t read64(uint64_t lo_addr);  // two words, low first
  void sync();                        // wait for the local time the accesses have accumulated
  sc_core::sc_time local_time() const { return delay_; }

 private:
  void access(tlm::tlm_command cmd, uint64_t addr, void* data, unsigned len);
  sc_core::sc_time delay_ = sc_core::SC_ZERO_TIME;
  HostDriverStats stats_;
};

}  // namespace vrw::sc
