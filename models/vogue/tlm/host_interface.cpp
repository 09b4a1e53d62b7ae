#include "models/vogue/tlm/host_interface.h"

#include <cmath>
#include <cstring>

#include "rtl_models/common/params.h"
#include "tlm/common/target_error.h"

namespace vrw::tlmc::vogue {

AddressMap address_map(const rtl::vogue::VogueParams& p, size_t register_words, size_t ray_words) {
  AddressMap m("vogue host interface");
  const auto& d = p.memory.dims;
  m.add({"ctrl", 0x00000000, ctrl::kSize, 4, true, true, "control and status words"});
  m.add({"regs", 0x01000000, 4 * register_words, 4, true, true, "frame registers and LUTs (32-bit words)"});
  m.add({"rays", 0x02000000, 4 * ray_words, 4, true, true, "ray table (32-bit words, one entry per ray)"});
  m.add({"volume", 0x10000000, 2ull * uint64_t(d[0]) * uint64_t(d[1]) * uint64_t(d[2]), 2, true, true,
         "VoluMem: voxel (x,y,z) at 2*(x + nx*(y + ny*z)), 16 bits"});
  m.add({"fb", 0x30000000, 16ull * uint64_t(p.width) * uint64_t(p.height), 4, true, false,
         "frame buffer: pixel p channel q at 4*(4p + q), signed 32-bit"});
  return m;
}

AddressMap address_map(const rtl::vogue::Vogue& m) {
  return address_map(m.params(), m.register_count(), m.ray_table_words());
}

HostInterface::HostInterface(sc_core::sc_module_name name, rtl::vogue::Vogue& machine, const HostLinkParams& p)
    : HostTarget(name, p), m_(machine) {
  map_ = vrw::tlmc::vogue::address_map(machine);
}

namespace {
uint32_t get32(const unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
void put32(unsigned char* p, uint32_t v) { std::memcpy(p, &v, 4); }
}  // namespace

tlm::tlm_response_status HostInterface::access(tlm::tlm_generic_payload& tx) {
  if (tx.get_byte_enable_ptr()) return tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE;
  if (tx.get_streaming_width() < tx.get_data_length()) return tlm::TLM_BURST_ERROR_RESPONSE;
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const bool wr = tx.is_write();
  uint64_t off = 0;
  const int r = map_.decode(tx.get_address(), len, wr, off);
  if (r < 0) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
  const std::string& region = map_.region(size_t(r)).name;
  try {
    if (region == "ctrl") {
      for (unsigned o = 0; o < len; o += 4) {
        const uint64_t a = off + o;
        if (wr) {
          if (a != ctrl::kCtrl) return tlm::TLM_COMMAND_ERROR_RESPONSE;  // the rest is read only
          if (get32(d + o) & 1u) m_.request_start();
          continue;
        }
        uint32_t v = 0;
        const auto& dims = m_.params().memory.dims;
        switch (a) {
          case ctrl::kStatus:
            v = (m_.busy() ? 1u : 0u) | (m_.frame_done() ? 2u : 0u);
            break;
          case ctrl::kCyclesLo:
            v = uint32_t(m_.frame_cycles());
            break;
          case ctrl::kCyclesHi:
            v = uint32_t(m_.frame_cycles() >> 32);
            break;
          case ctrl::kRegWords:
            v = uint32_t(m_.register_count());
            break;
          case ctrl::kRayEntryWords:
            v = uint32_t(m_.ray_entry_words());
            break;
          case ctrl::kRayWords:
            v = uint32_t(m_.ray_table_words());
            break;
          case ctrl::kDimX:
            v = uint32_t(dims[0]);
            break;
          case ctrl::kDimY:
            v = uint32_t(dims[1]);
            break;
          case ctrl::kDimZ:
            v = uint32_t(dims[2]);
            break;
          case ctrl::kFbWidth:
            v = uint32_t(m_.fb_width());
            break;
          case ctrl::kFbHeight:
            v = uint32_t(m_.fb_height());
            break;
          default:
            v = 0;
        }
        put32(d + o, v);
      }
    } else if (region == "regs" || region == "rays") {
      const bool regs = region == "regs";
      for (unsigned o = 0; o < len; o += 4) {
        const size_t i = size_t((off + o) / 4);
        if (wr)
          regs ? m_.write_register(i, get32(d + o)) : m_.write_ray_word(i, get32(d + o));
        else
          put32(d + o, regs ? m_.read_register(i) : m_.read_ray_word(i));
      }
    } else if (region == "volume") {
      if (wr && m_.busy()) return tlm::TLM_COMMAND_ERROR_RESPONSE;  // the volume is static during a frame
      const auto& dims = m_.params().memory.dims;
      const uint64_t nx = uint64_t(dims[0]), nxy = nx * uint64_t(dims[1]);
      for (unsigned o = 0; o < len; o += 2) {
        const uint64_t i = (off + o) / 2;
        const int x = int(i % nx), y = int((i / nx) % uint64_t(dims[1])), z = int(i / nxy);
        uint16_t v;
        if (wr)
          std::memcpy(&v, d + o, 2), m_.volumem().host_write(x, y, z, v);
        else
          v = m_.volumem().host_read(x, y, z), std::memcpy(d + o, &v, 2);
      }
    } else if (region == "fb") {
      const auto& fb = m_.frame_buffer();
      for (unsigned o = 0; o < len; o += 4) {
        const size_t i = size_t((off + o) / 4);
        put32(d + o, i < fb.size() ? uint32_t(fb[i]) : 0u);
      }
    }
  } catch (const Error& e) {
    return refuse(tx, e);  // the host rethrows the unit's one-line reason
  }
  return tlm::TLM_OK_RESPONSE;
}

}  // namespace vrw::tlmc::vogue
