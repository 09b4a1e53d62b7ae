#include "models/vogue/testbench/host.h"

#include <algorithm>

#include "models/vogue/tlm/host_interface.h"
#include "reference/error.h"

namespace vrw::bench::vogue {

namespace ctrl = vrw::tlmc::vogue::ctrl;

VogueHost::VogueHost(sc_core::sc_module_name name, const Volume& vol, const tlmc::AddressMap& map,
                     std::vector<uint32_t> registers, std::vector<uint32_t> rays, const sc_core::sc_event& done)
    : HostDriver(name), vol_(vol), map_(map), regs_(std::move(registers)), rays_(std::move(rays)), done_(done) {
  SC_THREAD(run);
}

void VogueHost::write_words(uint64_t base, const std::vector<uint32_t>& w) {
  for (size_t i = 0; i < w.size(); i += 1024) {
    const size_t cnt = std::min<size_t>(1024, w.size() - i);
    write(base + 4 * i, &w[i], unsigned(cnt * 4));
  }
}

void VogueHost::run() {
  const uint64_t c = map_.base("ctrl");
  const uint32_t nx = read32(c + ctrl::kDimX), ny = read32(c + ctrl::kDimY), nz = read32(c + ctrl::kDimZ);
  if (int(nx) != vol_.dims[0] || int(ny) != vol_.dims[1] || int(nz) != vol_.dims[2])
    throw Error(kExitInternal, "vogue host: VoluMem holds another volume shape");
  if (read32(c + ctrl::kRegWords) != regs_.size() || read32(c + ctrl::kRayWords) < rays_.size())
    throw Error(kExitInternal, "vogue host: register file or ray table size mismatch");
  // Volume: one transaction per x-row.
  const uint64_t vbase = map_.base("volume");
  std::vector<uint16_t> row(size_t(vol_.dims[0]));
  for (int z = 0; z < vol_.dims[2]; ++z) {
    for (int y = 0; y < vol_.dims[1]; ++y) {
      for (int x = 0; x < vol_.dims[0]; ++x) row[size_t(x)] = vol_.at(x, y, z);
      write(vbase + 2ull * (uint64_t(nx) * (uint64_t(y) + uint64_t(ny) * uint64_t(z))), row.data(),
            unsigned(row.size() * 2));
    }
    sync();  // loosely timed: synchronise once per slice
  }
  write_words(map_.base("regs"), regs_);
  write_words(map_.base("rays"), rays_);
  sync();
  load_time = sc_core::sc_time_stamp();
  write32(c + ctrl::kCtrl, 1);
  sync();
  frame_start = sc_core::sc_time_stamp();
  wait(done_);
  frame_end = sc_core::sc_time_stamp();
  if (!(read32(c + ctrl::kStatus) & 2u)) throw Error(kExitInternal, "vogue host: done interrupt without the done bit");
  frame_cycles = read64(c + ctrl::kCyclesLo);
  width = int(read32(c + ctrl::kFbWidth));
  height = int(read32(c + ctrl::kFbHeight));
  pixels.assign(size_t(width) * size_t(height) * 4, 0);
  std::vector<int32_t> line(size_t(width) * 4);
  const uint64_t fb = map_.base("fb");
  for (int y = 0; y < height; ++y) {
    read(fb + 16ull * uint64_t(y) * uint64_t(width), line.data(), unsigned(line.size() * 4));
    std::copy(line.begin(), line.end(), pixels.begin() + std::ptrdiff_t(size_t(y) * line.size()));
  }
  sync();
  finished = true;
  sc_core::sc_stop();
}

}  // namespace vrw::bench::vogue
