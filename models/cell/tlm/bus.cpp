#include "models/cell/tlm/bus.h"

#include <cstdlib>
#include <cstring>

#include "reference/error.h"

namespace vrw::cellbe {

sc_core::sc_time cycles_to_time(uint64_t cycles, double core_mhz) {
  return sc_core::sc_time(double(cycles) * 1e6 / core_mhz, sc_core::SC_PS);
}
uint64_t time_to_cycles(const sc_core::sc_time& t, double core_mhz) {
  return uint64_t(t.to_seconds() * core_mhz * 1e6 + 0.5);
}

CellBus::CellBus(sc_core::sc_module_name name, const CellParams& p) : sc_module(name), p_(p), eib_(p.eib, p.core_mhz) {
  p_.validate();
  socket.register_b_transport(this, &CellBus::b_transport);
  // calloc: the OS hands out zero pages lazily, so 256 MB costs what the mesh uses.
  mem_ = static_cast<uint8_t*>(std::calloc(size_t(p_.mic.memory_bytes), 1));
  if (!mem_) throw Error(kExitInternal, "cell: cannot allocate the modelled main memory");
}

CellBus::~CellBus() { std::free(mem_); }

uint64_t CellBus::allocate(const std::string& name, uint64_t bytes, const std::string& what) {
  const uint64_t base = (next_free_ + 127) & ~uint64_t(127);  // [PAPER] VI: everything 128-byte aligned
  const uint64_t size = std::max<uint64_t>(128, (bytes + 127) & ~uint64_t(127));
  if (base + size > p_.mic.memory_bytes)
    throw param_error("cell: " + name + " (" + std::to_string(bytes) + " bytes) does not fit in the " +
                      std::to_string(p_.mic.memory_bytes >> 20) + " MB main memory (" + std::to_string(base) +
                      " bytes already used)");
  map_.add({name, base, size, 1, true, true, what});
  next_free_ = base + size;
  return base;
}

void CellBus::b_transport(int, tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  BusStamp* st = nullptr;
  tx.get_extension(st);
  if (!st) throw Error(kExitInternal, "cell bus: transaction without a BusStamp");
  const uint64_t addr = tx.get_address(), len = tx.get_data_length();
  const bool write = tx.is_write();
  uint64_t off = 0;
  if (map_.decode(addr, len, write, off) < 0) {
    tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  const double bpc = p_.mic.gbytes_per_s * 1e3 / p_.core_mhz;  // bytes per core cycle
  const uint64_t a = uint64_t(p_.mic.access_bytes);
  // Accesses touch whole 128-byte lines of XDR memory.
  const uint64_t first = addr & ~(a - 1), last = (addr + len + a - 1) & ~(a - 1);
  const uint64_t lines = (last - first) / a;
  const uint64_t service = uint64_t(double(last - first) / bpc + 0.999999);
  const int cpb = p_.eib.core_cycles_per_bus_cycle;
  if (!write) {
    const uint64_t cmd = st->ready + uint64_t(p_.mic.command_core_cycles);
    const uint64_t m = mic_.acquire(cmd, service, len);
    const uint64_t data = m + uint64_t(p_.mic.latency_core_cycles) + service;
    const EibGrant g = eib_.transfer(kStopMic, st->stop, len, (data + uint64_t(cpb) - 1) / uint64_t(cpb));
    st->start = g.start * uint64_t(cpb);
    st->end = g.end * uint64_t(cpb);
    std::memcpy(tx.get_data_ptr(), mem_ + addr, size_t(len));
    ++reads_;
  } else {
    const uint64_t cmd = st->ready + uint64_t(p_.mic.command_core_cycles);
    const EibGrant g = eib_.transfer(st->stop, kStopMic, len, (cmd + uint64_t(cpb) - 1) / uint64_t(cpb));
    const uint64_t m = mic_.acquire(g.end * uint64_t(cpb), service, len);
    st->start = g.start * uint64_t(cpb);
    st->end = m + service;
    std::memcpy(mem_ + addr, tx.get_data_ptr(), size_t(len));
    ++writes_;
  }
  bytes_ += len;
  accesses_ += lines;
  const sc_core::sc_time end = cycles_to_time(st->end, p_.core_mhz);
  const sc_core::sc_time now = sc_core::sc_time_stamp() + delay;
  if (end > now) delay += end - now;
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

MicStats CellBus::mic_stats(uint64_t frame_cycles) const {
  MicStats s;
  s.reads = reads_;
  s.writes = writes_;
  s.bytes = bytes_;
  s.accesses = accesses_;
  s.busy_cycles = mic_.stats().busy_cycles;
  s.wait_cycles = mic_.stats().wait_cycles;
  s.max_wait = mic_.stats().max_wait;
  const double secs = double(frame_cycles) / (p_.core_mhz * 1e6);
  s.gbytes_per_s = secs > 0 ? double(bytes_) / secs / 1e9 : 0;
  s.utilisation = frame_cycles ? double(s.busy_cycles) / double(frame_cycles) : 0;
  return s;
}

}  // namespace vrw::cellbe
