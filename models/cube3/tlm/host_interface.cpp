#include "models/cube3/tlm/host_interface.h"

#include <cmath>
#include <cstring>

#include "tlm/common/target_error.h"

namespace vrw::tlmc::cube3 {

HostInterface::HostInterface(sc_core::sc_module_name name, rtl::cube3::Cube3& machine, const HostLinkParams& p)
    : HostTarget(name, p), m_(machine) {
  const uint64_t n = uint64_t(machine.params().n), voxel_bytes = 2 * n * n * n;
  map_.add({"control", addr::kCtrl, 0x20, 4, true, true, "CTRL, STATUS, frame cycles, base size, n, register words"});
  map_.add({"registers", addr::kRegs, 4 * machine.register_count(), 4, true, true, "frame registers and LUTs"});
  map_.add({"volume", addr::kVolume, voxel_bytes, 2, true, true, "CFB voxel space (x,y,z), skewed by the CFB"});
  map_.add({"modules", addr::kModules, voxel_bytes, 2, true, true, "CFB module space (module, address)"});
  map_.add({"base", addr::kBase, addr::kRegionSize, 4, true, false, "base-plane image, R,G,B,A int32 per pixel"});
}

namespace {
uint32_t get32(const unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
void put32(unsigned char* p, uint32_t v) { std::memcpy(p, &v, 4); }
uint16_t get16(const unsigned char* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}
void put16(unsigned char* p, uint16_t v) { std::memcpy(p, &v, 2); }
}  // namespace

tlm::tlm_response_status HostInterface::access(tlm::tlm_generic_payload& tx) {
  if (tx.get_byte_enable_ptr()) return tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE;
  if (tx.get_streaming_width() < tx.get_data_length()) return tlm::TLM_BURST_ERROR_RESPONSE;
  const uint64_t a = tx.get_address();
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const bool wr = tx.is_write();
  const int n = m_.params().n;
  uint64_t off = 0;
  const int region = map_.decode(a, len, wr, off);
  if (region < 0)
    return wr && map_.decode(a, len, false, off) >= 0 ? tlm::TLM_COMMAND_ERROR_RESPONSE
                                                      : tlm::TLM_ADDRESS_ERROR_RESPONSE;
  const std::string& name = map_.region(size_t(region)).name;
  try {
    if (name == "control") {
      for (unsigned o = 0; o < len; o += 4) {
        const uint64_t r = a + o;
        if (wr) {
          if (r != addr::kCtrl) return tlm::TLM_COMMAND_ERROR_RESPONSE;  // the rest is read only
          if (get32(d + o) & 1u) m_.request_start();
        } else {
          const auto st = m_.stats();
          uint32_t v = 0;
          switch (r) {
            case addr::kCtrl:
              v = 0;
              break;
            case addr::kStatus:
              v = (m_.busy() ? 1u : 0u) | (m_.frame_done() ? 2u : 0u);
              break;
            case addr::kCyclesLo:
              v = uint32_t(st.frame_cycles);
              break;
            case addr::kCyclesHi:
              v = uint32_t(st.frame_cycles >> 32);
              break;
            case addr::kBaseWidth:
              v = uint32_t(m_.base_width());
              break;
            case addr::kBaseHeight:
              v = uint32_t(m_.base_height());
              break;
            case addr::kN:
              v = uint32_t(n);
              break;
            case addr::kRegWords:
              v = uint32_t(m_.register_count());
              break;
          }
          put32(d + o, v);
        }
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "registers") {
      for (unsigned o = 0; o < len; o += 4) {
        const size_t i = size_t(off / 4 + o / 4);
        if (wr)
          m_.write_register(i, get32(d + o));
        else
          put32(d + o, m_.read_register(i));
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "volume" || name == "modules") {
      if (m_.busy() && wr) return tlm::TLM_COMMAND_ERROR_RESPONSE;  // the volume is static during a frame
      for (unsigned o = 0; o < len; o += 2) {
        const uint64_t i = off / 2 + o / 2;
        if (name == "volume") {
          const int x = int(i % uint64_t(n)), y = int((i / uint64_t(n)) % uint64_t(n)), z = int(i / (uint64_t(n) * n));
          if (wr)
            m_.cfb().host_write(x, y, z, get16(d + o));
          else
            put16(d + o, m_.cfb().host_read(x, y, z));
        } else {
          const int k = int(i / (uint64_t(n) * n)), w = int(i % (uint64_t(n) * n));
          if (wr)
            m_.cfb().host_write_module(k, w, get16(d + o));
          else
            put16(d + o, m_.cfb().host_read_module(k, w));
        }
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "base") {
      const uint64_t words = uint64_t(m_.base_width()) * uint64_t(m_.base_height()) * 4;
      if (off / 4 + len / 4 > words) return tlm::TLM_ADDRESS_ERROR_RESPONSE;  // the frame's base plane only
      const int32_t* base = m_.base_width() > 0 ? m_.base_pixel(0, 0) : nullptr;
      for (unsigned o = 0; o < len; o += 4) put32(d + o, uint32_t(base[off / 4 + o / 4]));
      return tlm::TLM_OK_RESPONSE;
    }
  } catch (const Error& e) {
    return refuse(tx, e);  // the host sees the model's reason
  }
  return tlm::TLM_ADDRESS_ERROR_RESPONSE;
}



}  // namespace vrw::tlmc::cube3
