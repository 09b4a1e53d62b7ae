#include "testbench/common/host_driver.h"

#include <cstdio>

#include "reference/error.h"
#include "tlm/common/target_error.h"

namespace vrw::sc {

void HostDriver::access(tlm::tlm_command cmd, uint64_t a, void* data, unsigned len) {
  tlm::tlm_generic_payload tx;
  tx.set_command(cmd);
  tx.set_address(a);
  tx.set_data_ptr(static_cast<unsigned char*>(data));
  tx.set_data_length(len);
  tx.set_streaming_width(len);
  tx.set_byte_enable_ptr(nullptr);
  tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(tx, delay_);
  ++stats_.transactions;
  vrw::tlmc::TargetError* why = nullptr;
  tx.get_extension(why);
  if (why) {
    const Error e(why->code, why->message);
    tx.clear_extension(why);
    delete why;
    throw e;  // the model's own reason for refusing the access
  }
  (cmd == tlm::TLM_WRITE_COMMAND ? stats_.bytes_written : stats_.bytes_read) += len;
  if (tx.is_response_error()) {
    char where[64];
    std::snprintf(where, sizeof where, "0x%llx (%u bytes)", (unsigned long long)a, len);
    throw Error(kExitInternal, std::string(name()) + ": " + (cmd == tlm::TLM_WRITE_COMMAND ? "write" : "read") +
                                   " at " + where + " failed: " + tx.get_response_string());
  }
}

void HostDriver::write(uint64_t a, const void* data, unsigned len) {
  access(tlm::TLM_WRITE_COMMAND, a, const_cast<void*>(data), len);
}

void HostDriver::read(uint64_t a, void* data, unsigned len) { access(tlm::TLM_READ_COMMAND, a, data, len); }

uint32_t HostDriver::read32(uint64_t a) {
  uint32_t v = 0;
  read(a, &v, 4);
  return v;
}

uint64_t HostDriver::read64(uint64_t a) { return read32(a) | (uint64_t(read32(a + 4)) << 32); }

void HostDriver::sync() {
  wait(delay_);
  delay_ = sc_core::SC_ZERO_TIME;
}

}  // namespace vrw::sc
