#include "models/virim/testbench/host.h"

#include <algorithm>

namespace vrw::bench::virim {

namespace a = tlmc::virim::addr;

VirimHost::VirimHost(sc_core::sc_module_name name, const Volume& vol, const HostSetup& setup, int module,
                     const sc_core::sc_event& irq, std::function<void()> on_done)
    : HostDriver(name), vol_(vol), h_(setup), module_(module), irq_(irq), on_done_(std::move(on_done)) {
  SC_HAS_PROCESS(VirimHost);
  SC_THREAD(run);
}

void VirimHost::bulk(tlm::tlm_command cmd, uint64_t base, void* data, size_t bytes) {
  auto* p = static_cast<unsigned char*>(data);
  for (size_t o = 0; o < bytes; o += 4096) {
    const unsigned len = unsigned(std::min<size_t>(4096, bytes - o));
    tlm::tlm_generic_payload tx;
    tx.set_command(cmd);
    tx.set_address(base + o);
    tx.set_data_ptr(p + o);
    tx.set_data_length(len);
    tx.set_streaming_width(len);
    if (socket->transport_dbg(tx) != len)
      throw Error(kExitInternal, std::string(name()) + ": bulk access at " + std::to_string(base + o) + " failed");
    bulk_bytes += len;
  }
}

void VirimHost::run() {
  const ModuleSetup& m = h_.modules[size_t(module_)];
  const uint32_t dims[3] = {uint32_t(vol_.dims[0]), uint32_t(vol_.dims[1]), uint32_t(vol_.dims[2])};
  write(a::kDims, dims, 12);
  // The volume, one x row per transaction (the volume is replicated in every module).
  // Bulk loads go through the debug path in zero simulated time (the module's clock would
  // otherwise tick through seconds of host-link time before every frame); their host-link time
  // is modelled from the bytes moved (load_bytes / link bandwidth), not simulated.
  auto burst = [&](uint64_t base, const void* data, size_t bytes) {
    bulk(tlm::TLM_WRITE_COMMAND, base, const_cast<void*>(data), bytes);
  };
  burst(a::kVolume, vol_.data.data(), vol_.data.size() * 2);
  burst(a::kDlut, h_.dlut.data(), h_.dlut.size() * 2);
  burst(a::kWeights, h_.weights.data(), h_.weights.size() * 2);
  write32(a::kLutBits, uint32_t(h_.lut_value_bits));
  write32(a::kSlices, uint32_t(h_.slices));
  write32(a::kRayWidth, uint32_t(h_.width));
  write32(a::kRayPlanes, uint32_t(m.frame.planes));
  std::vector<int64_t> rays;
  auto pack = [](int32_t lo, int32_t hi) { return int64_t(uint64_t(uint32_t(lo)) | uint64_t(uint32_t(hi)) << 32); };
  for (const auto& r : m.rays)
    rays.insert(rays.end(), {r.p0[0], r.p0[1], r.p0[2], r.dp[0], r.dp[1], r.dp[2], pack(r.gen_lo, r.gen_hi),
                             pack(r.word_lo, r.word_hi)});
  burst(a::kRays, rays.data(), rays.size() * 8);
  burst(a::kRegs, m.words.data(), m.words.size() * 4);
  write32(a::kCtrl, 1);
  sync();
  frame_start = sc_core::sc_time_stamp();
  if (!(read32(a::kStatus) & 2u)) wait(irq_);  // the done interrupt
  frame_cycles = read64(a::kCyclesLo);
  pixels.resize(size_t(h_.width) * size_t(m.frame.planes) * 4);
  std::vector<int32_t> buf(pixels.size());
  bulk(tlm::TLM_READ_COMMAND, a::kImage, buf.data(), buf.size() * 4);  // the master CPU timed this transfer
  sync();
  for (size_t i = 0; i < buf.size(); ++i) pixels[i] = buf[i];
  on_done_();
}

}  // namespace vrw::bench::virim
