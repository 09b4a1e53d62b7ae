#include "tlm/common/memory.h"

#include <cstring>

#include "reference/error.h"

namespace vrw::tlmc {

void MemoryParams::validate(const std::string& who) const {
  if (size_bytes == 0 || size_bytes > (uint64_t(16) << 30))
    throw param_error(who + ": memory size must be between 1 byte and 16 GiB");
  if (clock <= sc_core::SC_ZERO_TIME) throw param_error(who + ": clock period must be positive");
  if (bytes_per_cycle == 0) throw param_error(who + ": bytes_per_cycle must be at least 1");
}

Memory::Memory(sc_core::sc_module_name name, const MemoryParams& p) : sc_module(name), socket("socket"), p_(p) {
  p_.validate(this->name());
  mem_ = BankedStorage<uint8_t>(this->name(), 1, size_t(p_.size_bytes));
  socket.register_b_transport(this, &Memory::b_transport);
  socket.register_get_direct_mem_ptr(this, &Memory::get_direct_mem_ptr);
  socket.register_transport_dbg(this, &Memory::debug_transport);
}

void Memory::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const uint64_t addr = tx.get_address();
  const unsigned len = tx.get_data_length();
  if (tx.get_byte_enable_ptr()) {
    tx.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    ++stats_.errors;
    return;
  }
  if (addr >= p_.size_bytes || len > p_.size_bytes - addr) {
    tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    ++stats_.errors;
    return;
  }
  const unsigned beats = (len + p_.bytes_per_cycle - 1) / p_.bytes_per_cycle;
  if (tx.is_read()) {
    mem_.copy_out(addr, tx.get_data_ptr(), len);
    ++stats_.reads;
    stats_.bytes_read += len;
    delay += p_.clock * double(p_.read_latency + beats);
  } else if (tx.is_write()) {
    mem_.copy_in(addr, tx.get_data_ptr(), len);
    ++stats_.writes;
    stats_.bytes_written += len;
    delay += p_.clock * double(p_.write_latency + beats);
  }
  tx.set_dmi_allowed(p_.dmi);
  tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool Memory::get_direct_mem_ptr(tlm::tlm_generic_payload&, tlm::tlm_dmi& dmi) {
  if (!p_.dmi) return false;
  dmi.allow_read_write();
  dmi.set_dmi_ptr(mem_.raw());
  dmi.set_start_address(0);
  dmi.set_end_address(p_.size_bytes - 1);
  dmi.set_read_latency(p_.clock * double(p_.read_latency));
  dmi.set_write_latency(p_.clock * double(p_.write_latency));
  return true;
}

unsigned Memory::debug_transport(tlm::tlm_generic_payload& tx) {
  const uint64_t addr = tx.get_address();
  if (addr >= p_.size_bytes) return 0;
  const unsigned len = unsigned(std::min<uint64_t>(tx.get_data_length(), p_.size_bytes - addr));
  if (tx.is_read())
    mem_.copy_out(addr, tx.get_data_ptr(), len);
  else if (tx.is_write())
    mem_.copy_in(addr, tx.get_data_ptr(), len);
  return len;
}

}  // namespace vrw::tlmc
