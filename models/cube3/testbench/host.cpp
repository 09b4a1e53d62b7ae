#include "models/cube3/testbench/host.h"

#include <algorithm>

#include "models/cube3/tlm/host_interface.h"
#include "reference/error.h"

namespace vrw::bench::cube3 {

namespace addr = vrw::tlmc::cube3::addr;

Cube3Host::Cube3Host(sc_core::sc_module_name name, const vrw::tlmc::AddressMap& map, const Volume& vol, int n,
                     std::vector<uint32_t> registers, const sc_core::sc_event& done)
    : HostDriver(name), map_(map), vol_(vol), n_(n), regs_(std::move(registers)), done_(done) {
  SC_THREAD(run);
}

void Cube3Host::run() {
  const uint64_t volume = map_.base("volume"), regs = map_.base("registers"), basemem = map_.base("base");
  // Volume: one transaction per x-row of the data; the padding stays 0.
  std::vector<uint16_t> row(size_t(vol_.dims[0]));
  for (int z = 0; z < vol_.dims[2]; ++z) {
    for (int y = 0; y < vol_.dims[1]; ++y) {
      for (int x = 0; x < vol_.dims[0]; ++x) row[size_t(x)] = vol_.at(x, y, z);
      write(volume + 2ull * (uint64_t(n_) * (uint64_t(y) + uint64_t(n_) * z)), row.data(), unsigned(row.size() * 2));
    }
    sync();  // loosely timed: synchronise once per slice
  }
  // Frame registers and LUTs.
  if (read32(addr::kRegWords) != regs_.size()) throw Error(kExitInternal, "Cube-3 host: register file size mismatch");
  for (size_t i = 0; i < regs_.size(); i += 1024) {
    const size_t cnt = std::min<size_t>(1024, regs_.size() - i);
    write(regs + 4 * i, &regs_[i], unsigned(cnt * 4));
  }
  sync();
  load_time = sc_core::sc_time_stamp();
  write32(addr::kCtrl, 1);
  frame_start = sc_core::sc_time_stamp();
  wait(done_);  // the machine's done interrupt
  frame_end = sc_core::sc_time_stamp();
  if (!(read32(addr::kStatus) & 2u))
    throw Error(kExitInternal, "Cube-3 host: done interrupt without the done status bit");
  frame_cycles = read64(addr::kCyclesLo);
  base_width = int(read32(addr::kBaseWidth));
  base_height = int(read32(addr::kBaseHeight));
  base.assign(size_t(base_width) * size_t(base_height) * 4, 0);
  std::vector<int32_t> line(size_t(base_width) * 4);
  for (int b = 0; b < base_height; ++b) {
    read(basemem + 16ull * uint64_t(b) * uint64_t(base_width), line.data(), unsigned(line.size() * 4));
    std::copy(line.begin(), line.end(), base.begin() + std::ptrdiff_t(size_t(b) * line.size()));
  }
  sync();
  finished = true;
  sc_core::sc_stop();
}

}  // namespace vrw::bench::cube3
