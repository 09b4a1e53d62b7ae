#include "models/passthrough/tlm/host_interface.h"

#include <cmath>
#include <cstring>

#include "tlm/common/target_error.h"

namespace vrw::tlmc::passthrough {

HostInterface::HostInterface(sc_core::sc_module_name name, rtl::passthrough::Machine& m, const ResourceParams& link)
    : sc_module(name), m_(m), link_(link), map_(std::string(this->name())) {
  link_.validate(std::string(this->name()) + ".link");
  const uint64_t mem = 2ull * uint64_t(m.params().max_words) * uint64_t(m.params().lanes);
  map_.add({"control", 0x0, 0x10, 4, true, true, "CTRL, STATUS, frame cycles lo/hi"});
  map_.add({"registers", 0x1000, 4 * m.register_count(), 4, false, true, "frame registers (write only)"});
  map_.add({"input", 0x100000, mem, 2, true, true, "input memory"});
  map_.add({"output", 0x200000, mem, 2, true, false, "output memory"});
  socket.register_b_transport(this, &HostInterface::b_transport);
}

HostLinkStats HostInterface::stats() const {
  HostLinkStats s = stats_;
  s.wait_cycles = link_res_.stats().wait_cycles;
  return s;
}

tlm::tlm_response_status HostInterface::access(tlm::tlm_generic_payload& tx) {
  uint64_t off = 0;
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const bool wr = tx.is_write();
  const int r = map_.decode(tx.get_address(), len, wr, off);
  if (r < 0) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
  const std::string& name = map_.region(size_t(r)).name;
  try {
    if (name == "control") {
      for (unsigned o = 0; o < len; o += 4) {
        uint32_t v = 0;
        if (wr) {
          std::memcpy(&v, d + o, 4);
          if (off + o != 0) return tlm::TLM_COMMAND_ERROR_RESPONSE;
          if (v & 1u) m_.request_start();
          continue;
        }
        switch (off + o) {
          case 0x4:
            v = (m_.busy() ? 1u : 0u) | (m_.done() ? 2u : 0u);
            break;
          case 0x8:
            v = uint32_t(m_.frame_cycles());
            break;
          case 0xC:
            v = uint32_t(m_.frame_cycles() >> 32);
            break;
        }
        std::memcpy(d + o, &v, 4);
      }
    } else if (name == "registers") {
      for (unsigned o = 0; o < len; o += 4) {
        uint32_t v;
        std::memcpy(&v, d + o, 4);
        m_.write_register(size_t(off / 4 + o / 4), v);
      }
    } else if (name == "input") {
      if (m_.busy()) return tlm::TLM_COMMAND_ERROR_RESPONSE;
      wr ? m_.input().copy_in(off, d, len) : m_.input().copy_out(off, d, len);
    } else {
      m_.output().copy_out(off, d, len);
    }
  } catch (const Error& e) {
    return refuse(tx, e);  // the host sees the model's reason
  }
  return tlm::TLM_OK_RESPONSE;
}

void HostInterface::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
  const tlm::tlm_response_status st = access(tx);
  tx.set_response_status(st);
  ++stats_.transactions;
  if (st != tlm::TLM_OK_RESPONSE) {
    ++stats_.errors;
    return;
  }
  stats_.bytes += tx.get_data_length();
  // The link serves one transaction at a time from the host's local time on.
  const sc_core::sc_time T = link_.period(), now = sc_core::sc_time_stamp();
  const uint64_t ready = uint64_t(std::ceil((now + delay) / T - 1e-9));
  const uint64_t end =
      link_res_.acquire(ready, link_.service(tx.get_data_length())) + link_.service(tx.get_data_length());
  delay = T * double(end) - now;
}

}  // namespace vrw::tlmc::passthrough
