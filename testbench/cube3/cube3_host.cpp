#include "cube3_host.h"

#include <algorithm>

#include "error.h"
#include "cube3_host_interface.h"

namespace vrw::bench::cube3 {

namespace addr = vrw::tlmc::cube3::addr;

Cube3Host::Cube3Host(sc_core::sc_module_name name, const Volume& vol, int n, std::vector<uint32_t> registers,
                     const sc_core::sc_event& done)
    : sc_module(name), vol_(vol), n_(n), regs_(std::move(registers)), done_(done) {
  SC_THREAD(run);
}

void Cube3Host::access(tlm::tlm_command cmd, uint64_t a, void* data, unsigned len, sc_core::sc_time& delay) {
  tlm::tlm_generic_payload tx;
  tx.set_command(cmd);
  tx.set_address(a);
  tx.set_data_ptr(static_cast<unsigned char*>(data));
  tx.set_data_length(len);
  tx.set_streaming_width(len);
  tx.set_byte_enable_ptr(nullptr);
  tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(tx, delay);
  if (tx.is_response_error())
    throw Error(kExitInternal, "Cube-3 host: " + std::string(cmd == tlm::TLM_WRITE_COMMAND ? "write" : "read") +
                                   " at 0x" + [&] {
                                     char b[32];
                                     std::snprintf(b, sizeof b, "%llx", (unsigned long long)a);
                                     return std::string(b);
                                   }() + " failed: " + tx.get_response_string());
}

uint32_t Cube3Host::read32(uint64_t a, sc_core::sc_time& delay) {
  uint32_t v = 0;
  access(tlm::TLM_READ_COMMAND, a, &v, 4, delay);
  return v;
}

void Cube3Host::run() {
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  // Volume: one transaction per x-row of the data; the padding stays 0.
  std::vector<uint16_t> row(size_t(vol_.dims[0]));
  for (int z = 0; z < vol_.dims[2]; ++z) {
    for (int y = 0; y < vol_.dims[1]; ++y) {
      for (int x = 0; x < vol_.dims[0]; ++x) row[size_t(x)] = vol_.at(x, y, z);
      access(tlm::TLM_WRITE_COMMAND, addr::kVolume + 2ull * (uint64_t(n_) * (uint64_t(y) + uint64_t(n_) * z)),
             row.data(), unsigned(row.size() * 2), delay);
    }
    wait(delay);  // loosely timed: synchronise once per slice
    delay = sc_core::SC_ZERO_TIME;
  }
  // Frame registers and LUTs.
  const uint32_t words = read32(addr::kRegWords, delay);
  if (words != regs_.size()) throw Error(kExitInternal, "Cube-3 host: register file size mismatch");
  for (size_t i = 0; i < regs_.size(); i += 1024) {
    const size_t cnt = std::min<size_t>(1024, regs_.size() - i);
    access(tlm::TLM_WRITE_COMMAND, addr::kRegs + 4 * i, &regs_[i], unsigned(cnt * 4), delay);
  }
  wait(delay);
  delay = sc_core::SC_ZERO_TIME;
  load_time = sc_core::sc_time_stamp();
  uint32_t go = 1;
  access(tlm::TLM_WRITE_COMMAND, addr::kCtrl, &go, 4, delay);
  frame_start = sc_core::sc_time_stamp();
  wait(done_);  // the machine's done interrupt
  frame_end = sc_core::sc_time_stamp();
  const uint32_t status = read32(addr::kStatus, delay);
  if (!(status & 2u)) throw Error(kExitInternal, "Cube-3 host: done interrupt without the done status bit");
  frame_cycles = read32(addr::kCyclesLo, delay) | (uint64_t(read32(addr::kCyclesHi, delay)) << 32);
  base_width = int(read32(addr::kBaseWidth, delay));
  base_height = int(read32(addr::kBaseHeight, delay));
  base.assign(size_t(base_width) * size_t(base_height) * 4, 0);
  std::vector<int32_t> line(size_t(base_width) * 4);
  for (int b = 0; b < base_height; ++b) {
    access(tlm::TLM_READ_COMMAND, addr::kBase + 16ull * uint64_t(b) * uint64_t(base_width), line.data(),
           unsigned(line.size() * 4), delay);
    std::copy(line.begin(), line.end(), base.begin() + std::ptrdiff_t(size_t(b) * line.size()));
  }
  wait(delay);
  finished = true;
  sc_core::sc_stop();
}

}  // namespace vrw::bench::cube3
