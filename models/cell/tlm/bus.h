// The Cell's memory side as one TLM-2.0 target: the EIB (ring arbitration, eib.h), the MIC
// with its XDR memory as a contention point (tlm/common/resource.h), and main memory itself.
// Every initiator (the PPE's cache, each SPE's MFC) binds to the multi-socket and names its
// ring stop and the core cycle its request is ready in a BusStamp; the target arbitrates the
// ring and the MIC, moves the bytes, writes the start and end cycles back into the stamp and
// annotates the delay to the end.
//
// Read from memory:  command phase -> MIC (queue, 128-byte accesses at 25.6 GB/s) -> XDR
//                    latency -> packets MIC -> requester over the rings.
// Write to memory:   packets requester -> MIC over the rings -> MIC write.
#pragma once
#include <tlm_utils/multi_passthrough_target_socket.h>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>

#include "models/cell/tlm/eib.h"
#include "models/cell/tlm/params.h"
#include "tlm/common/address_map.h"
#include "tlm/common/resource.h"

namespace vrw::cellbe {

struct BusStamp : tlm::tlm_extension<BusStamp> {
  int stop = kStopPpe;          // the initiator's ring stop
  uint64_t ready = 0;           // core cycle the request is ready
  uint64_t start = 0, end = 0;  // core cycles: first data moved, transfer complete
  tlm::tlm_extension_base* clone() const override { return new BusStamp(*this); }
  void copy_from(const tlm::tlm_extension_base& e) override { *this = static_cast<const BusStamp&>(e); }
};

struct MicStats {
  uint64_t reads = 0, writes = 0, bytes = 0, accesses = 0, busy_cycles = 0, wait_cycles = 0, max_wait = 0;
  double gbytes_per_s = 0, utilisation = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MicStats, reads, writes, bytes, accesses, busy_cycles, wait_cycles, max_wait,
                                   gbytes_per_s, utilisation)

class CellBus : public sc_core::sc_module {
 public:
  tlm_utils::multi_passthrough_target_socket<CellBus> socket{"socket"};
  CellBus(sc_core::sc_module_name name, const CellParams& p);
  ~CellBus() override;
  // Main memory, as the host software lays it out (regions named for messages).
  tlmc::AddressMap& map() { return map_; }
  uint8_t* memory() { return mem_; }
  uint64_t memory_bytes() const { return p_.mic.memory_bytes; }
  // A 128-byte aligned region of `bytes` at the next free address; error naming it when
  // main memory is full.
  uint64_t allocate(const std::string& name, uint64_t bytes, const std::string& what);
  Eib& eib() { return eib_; }
  MicStats mic_stats(uint64_t frame_cycles) const;
  void b_transport(int id, tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

 private:
  CellParams p_;
  Eib eib_;
  tlmc::Resource mic_;
  tlmc::AddressMap map_{"cell main memory"};
  uint8_t* mem_ = nullptr;
  uint64_t next_free_ = 0x10000;  // page 0 left unmapped: a null effective address is an error
  uint64_t reads_ = 0, writes_ = 0, bytes_ = 0, accesses_ = 0;
};

// Core cycles <-> SystemC time at the core clock (3.2 GHz: 312.5 ps, kept exact in fs).
sc_core::sc_time cycles_to_time(uint64_t cycles, double core_mhz);
uint64_t time_to_cycles(const sc_core::sc_time& t, double core_mhz);

}  // namespace vrw::cellbe
