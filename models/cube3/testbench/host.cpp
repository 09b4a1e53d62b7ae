#include "models/cube3/testbench/host.h"

#include <algorithm>

#include "models/cube3/tlm/host_interface.h"
#include "reference/error.h"

namespace vrw::bench::cube3 {

namespace addr = vrw::tlmc::cube3::addr;

Cube3Host::Cube3Host(sc_core::sc_module_name name, const vrw::tlmc::AddressMap& map, const Volume& vol, int n,
                     std::vector<uint32_t> registers, const sc_core::sc_event& done)
    : Cube3Host(name, map, std::vector<Frame>{Frame{&vol, std::move(registers)}}, n, done) {}

Cube3Host::Cube3Host(sc_core::sc_module_name name, const vrw::tlmc::AddressMap& map, std::vector<Frame> frames, int n,
                     const sc_core::sc_event& done)
    : HostDriver(name), map_(map), frames_(std::move(frames)), n_(n), done_(done) {
  SC_THREAD(run);
}

void Cube3Host::run() {
  const uint64_t volume = map_.base("volume"), regs = map_.base("registers"), basemem = map_.base("base");
  for (const Frame& fr : frames_) {
    const Volume& vol = *fr.vol;
    Readback rb;
    rb.load_start = sc_core::sc_time_stamp();
    // Volume: one transaction per x-row of the data; the padding stays 0.
    std::vector<uint16_t> row(size_t(vol.dims[0]));
    for (int z = 0; z < vol.dims[2]; ++z) {
      for (int y = 0; y < vol.dims[1]; ++y) {
        for (int x = 0; x < vol.dims[0]; ++x) row[size_t(x)] = vol.at(x, y, z);
        write(volume + 2ull * (uint64_t(n_) * (uint64_t(y) + uint64_t(n_) * z)), row.data(), unsigned(row.size() * 2));
      }
      sync();  // loosely timed: synchronise once per slice
    }
    // Frame registers and LUTs.
    if (read32(addr::kRegWords) != fr.registers.size())
      throw Error(kExitInternal, "Cube-3 host: register file size mismatch");
    for (size_t i = 0; i < fr.registers.size(); i += 1024) {
      const size_t cnt = std::min<size_t>(1024, fr.registers.size() - i);
      write(regs + 4 * i, &fr.registers[i], unsigned(cnt * 4));
    }
    sync();
    rb.load_end = sc_core::sc_time_stamp();
    write32(addr::kCtrl, 1);
    rb.frame_start = sc_core::sc_time_stamp();
    wait(done_);  // the machine's done interrupt
    rb.frame_end = sc_core::sc_time_stamp();
    if (!(read32(addr::kStatus) & 2u))
      throw Error(kExitInternal, "Cube-3 host: done interrupt without the done status bit");
    rb.frame_cycles = read64(addr::kCyclesLo);
    rb.base_width = int(read32(addr::kBaseWidth));
    rb.base_height = int(read32(addr::kBaseHeight));
    rb.base.assign(size_t(rb.base_width) * size_t(rb.base_height) * 4, 0);
    std::vector<int32_t> line(size_t(rb.base_width) * 4);
    for (int b = 0; b < rb.base_height; ++b) {
      read(basemem + 16ull * uint64_t(b) * uint64_t(rb.base_width), line.data(), unsigned(line.size() * 4));
      std::copy(line.begin(), line.end(), rb.base.begin() + std::ptrdiff_t(size_t(b) * line.size()));
    }
    sync();
    readback.push_back(std::move(rb));
  }
  const Readback& f = readback.front();
  base = f.base, base_width = f.base_width, base_height = f.base_height, frame_cycles = f.frame_cycles;
  load_time = f.load_end, frame_start = f.frame_start, frame_end = f.frame_end;
  finished = true;
  sc_core::sc_stop();
}

}  // namespace vrw::bench::cube3
