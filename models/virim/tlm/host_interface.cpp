#include "models/virim/tlm/host_interface.h"

#include <cmath>
#include <cstring>

#include "tlm/common/target_error.h"

namespace vrw::tlmc::virim {

HostInterface::HostInterface(sc_core::sc_module_name name, rtl::virim::ModuleHostSide& machine, const HostLinkParams& p)
    : HostTarget(name, p, /*debug_writes=*/true), m_(machine) {  // bulk loads through the debug path
  map_.add({"control", addr::kCtrl, 0x24, 4, true, true, "CTRL, STATUS, frame cycles, shape, register words"});
  map_.add({"dims", addr::kDims, 12, 4, true, true, "volume nx, ny, nz"});
  map_.add({"registers", addr::kRegs, addr::kRegionSize - addr::kRegs, 4, true, true, "frame registers, DSP tables"});
  map_.add({"volume", addr::kVolume, addr::kRegionSize, 2, true, true, "voxels (x,y,z), 16 bits"});
  map_.add({"dlut", addr::kDlut, addr::kRegionSize, 2, true, true, "density LUT"});
  map_.add({"weights", addr::kWeights, addr::kRegionSize, 2, true, true, "8 weight memories"});
  map_.add({"rays", addr::kRays, addr::kRegionSize, 8, true, true, "ray start and step, int64 x 6"});
  map_.add({"image", addr::kImage, addr::kRegionSize, 4, true, false, "frame buffer RGBA int32"});
}

namespace {
template <typename T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename T>
void put(unsigned char* p, T v) {
  std::memcpy(p, &v, sizeof v);
}
}  // namespace

tlm::tlm_response_status HostInterface::access(tlm::tlm_generic_payload& tx) {
  if (tx.get_byte_enable_ptr()) return tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE;
  if (tx.get_streaming_width() < tx.get_data_length()) return tlm::TLM_BURST_ERROR_RESPONSE;
  const uint64_t a = tx.get_address();
  const unsigned len = tx.get_data_length();
  unsigned char* d = tx.get_data_ptr();
  const bool wr = tx.is_write();
  uint64_t off = 0;
  const int region = map_.decode(a, len, wr, off);
  if (region < 0) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
  const std::string& name = map_.region(size_t(region)).name;
  if (wr && m_.busy() && name != "control") return tlm::TLM_COMMAND_ERROR_RESPONSE;  // static during a frame
  try {
    if (name == "control") {
      for (unsigned o = 0; o < len; o += 4) {
        const uint64_t r = off + o;
        if (wr) {
          const uint32_t v = get<uint32_t>(d + o);
          if (r == addr::kCtrl) {
            if (v & 1u) m_.request_start();
          } else if (r >= addr::kLutBits && r <= addr::kRayPlanes) {
            shape_[(r - addr::kLutBits) / 4] = v;
            m_.set_shape(int(shape_[0]), int(shape_[1]));
            if (r == addr::kRayPlanes) m_.set_ray_shape(int(shape_[2]), int(shape_[3]));
            if (r == addr::kSlices || r == addr::kLutBits) m_.register_words().assign(m_.register_word_count(), 0);
          } else {
            return tlm::TLM_COMMAND_ERROR_RESPONSE;
          }
        } else {
          uint32_t v = 0;
          switch (r) {
            case addr::kStatus:
              v = (m_.busy() ? 1u : 0u) | (m_.frame_done() ? 2u : 0u);
              break;
            case addr::kCyclesLo:
              v = uint32_t(m_.frame_cycles());
              break;
            case addr::kCyclesHi:
              v = uint32_t(m_.frame_cycles() >> 32);
              break;
            case addr::kRegWords:
              v = uint32_t(m_.register_word_count());
              break;
            default:
              if (r >= addr::kLutBits && r <= addr::kRayPlanes) v = shape_[(r - addr::kLutBits) / 4];
          }
          put(d + o, v);
        }
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "dims") {
      for (unsigned o = 0; o < len; o += 4) {
        const size_t i = size_t((off + o) / 4);
        if (wr)
          dims_[i] = int(get<uint32_t>(d + o));
        else
          put(d + o, uint32_t(dims_[i]));
      }
      if (wr) m_.dram().set_dims(dims_[0], dims_[1], dims_[2]);
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "registers") {
      auto& w = m_.register_words();
      if (off / 4 + len / 4 > w.size()) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 4) {
        const size_t i = size_t(off / 4 + o / 4);
        if (wr)
          w[i] = get<uint32_t>(d + o);
        else
          put(d + o, w[i]);
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "volume") {
      const uint64_t nx = uint64_t(dims_[0]), ny = uint64_t(dims_[1]), nz = uint64_t(dims_[2]);
      if (off / 2 + len / 2 > nx * ny * nz) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 2) {
        const uint64_t i = off / 2 + o / 2;
        const int x = int(i % nx), y = int((i / nx) % ny), z = int(i / (nx * ny));
        if (wr)
          m_.dram().write_voxel(x, y, z, get<uint16_t>(d + o));
        else
          put(d + o, m_.dram().read_voxel(x, y, z));
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "dlut") {
      auto& t = m_.density_table();
      if (off / 2 + len / 2 > t.size()) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 2) {
        uint16_t& e = t[size_t(off / 2 + o / 2)];
        if (wr)
          e = get<uint16_t>(d + o);
        else
          put(d + o, e);
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "weights") {
      auto& m = m_.weight_memories();
      const uint64_t per = m.words();
      if (off / 2 + len / 2 > per * 8) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 2) {
        const uint64_t i = off / 2 + o / 2;
        if (wr)
          m.write(size_t(i / per), size_t(i % per), get<uint16_t>(d + o));
        else
          put(d + o, m.read(size_t(i / per), size_t(i % per)));
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "rays") {
      auto& rays = m_.ray_memory();
      if (off / 8 + len / 8 > rays.size() * 8) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 8) {
        const uint64_t i = off / 8 + o / 8;
        auto& r = rays[size_t(i / 8)];
        const int f = int(i % 8);
        if (f < 6) {
          int64_t& e = f < 3 ? r.p0[f] : r.dp[f - 3];
          if (wr)
            e = get<int64_t>(d + o);
          else
            put(d + o, e);
          continue;
        }
        int32_t& lo = f == 6 ? r.gen_lo : r.word_lo;
        int32_t& hi = f == 6 ? r.gen_hi : r.word_hi;
        if (wr) {
          const uint64_t v = get<uint64_t>(d + o);
          lo = int32_t(uint32_t(v)), hi = int32_t(uint32_t(v >> 32));
        } else {
          put(d + o, uint64_t(uint32_t(lo)) | uint64_t(uint32_t(hi)) << 32);
        }
      }
      return tlm::TLM_OK_RESPONSE;
    }
    if (name == "image") {
      const auto& img = m_.frame_buffer();
      if (off / 4 + len / 4 > img.size()) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
      for (unsigned o = 0; o < len; o += 4) put(d + o, int32_t(img[size_t(off / 4 + o / 4)]));
      return tlm::TLM_OK_RESPONSE;
    }
  } catch (const Error& e) {
    last_error_ = e.what();
    return refuse(tx, e);  // the host rethrows the model's one line
  }
  return tlm::TLM_ADDRESS_ERROR_RESPONSE;
}

}  // namespace vrw::tlmc::virim
