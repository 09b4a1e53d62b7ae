#include "models/passthrough/testbench/bench.h"

#include <algorithm>

#include "models/passthrough/tlm/host_interface.h"
#include "models/passthrough/tlm/timing.h"
#include "reference/error.h"
#include "testbench/common/host_driver.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::passthrough {

namespace {

class Host : public vrw::sc::HostDriver {
 public:
  SC_HAS_PROCESS(Host);
  Host(sc_core::sc_module_name n, const vrw::tlmc::AddressMap& map, const std::vector<uint16_t>& in,
       std::vector<uint32_t> regs, const sc_core::sc_event& done)
      : HostDriver(n), map_(map), in_(in), regs_(std::move(regs)), done_(done) {
    SC_THREAD(run);
  }
  std::vector<uint16_t> out;
  uint64_t frame_cycles = 0;
  bool finished = false;

 private:
  void run() {
    write(map_.base("input"), in_.data(), unsigned(in_.size() * 2));
    write(map_.base("registers"), regs_.data(), unsigned(regs_.size() * 4));
    sync();
    write32(map_.base("control"), 1);
    wait(done_);
    if (!(read32(map_.base("control") + 4) & 2u)) throw Error(kExitInternal, "passthrough host: no done status");
    frame_cycles = read64(map_.base("control") + 8);
    out.resize(in_.size());
    read(map_.base("output"), out.data(), unsigned(out.size() * 2));
    sync();
    finished = true;
    sc_core::sc_stop();
  }
  const vrw::tlmc::AddressMap& map_;
  const std::vector<uint16_t>& in_;
  std::vector<uint32_t> regs_;
  const sc_core::sc_event& done_;
};

Image to_image(const std::vector<uint16_t>& v, int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float g = float(v[size_t(y) * size_t(w) + size_t(x)]) / 65535.0f;
      float* p = im.px(x, y);
      p[0] = p[1] = p[2] = g, p[3] = 1;
    }
  return im;
}

}  // namespace

std::vector<uint16_t> golden_scale(const std::vector<uint16_t>& in, uint32_t gain, uint32_t shift) {
  std::vector<uint16_t> out(in.size());
  for (size_t i = 0; i < in.size(); ++i)
    out[i] = uint16_t(std::min<uint64_t>(65535, (uint64_t(in[i]) * gain) >> shift));
  return out;
}

PassthroughResult run_passthrough(const std::vector<uint16_t>& input, int width, int height,
                                  const PassthroughOptions& o) {
  if (width < 1 || height < 1 || width % o.lanes || input.size() != size_t(width) * size_t(height))
    throw param_error("passthrough: the image must be width x height with width a multiple of the lanes");
  vrw::sc::Simulation sim("passthrough bench", {o.vcd});
  rtl::passthrough::MachineParams mp;
  mp.lanes = o.lanes, mp.clock_mhz = o.clock_mhz;
  mp.max_words = int(input.size() / size_t(o.lanes));
  rtl::passthrough::Machine machine("passthrough", mp);
  vrw::tlmc::ResourceParams link;
  link.clock_mhz = 33, link.bytes_per_cycle = 4, link.latency = 2;
  vrw::tlmc::passthrough::HostInterface hif("host_if", machine, link);
  rtl::passthrough::MachineFrame f;
  f.scaler = {o.gain, o.shift};
  f.words = uint32_t(mp.max_words);
  Host host("host", hif.address_map(), input, rtl::passthrough::register_layout(mp).encode(f), machine.done_event());
  host.socket.bind(hif.socket);
  std::unique_ptr<vrw::tlmc::passthrough::PassthroughTiming> twin;
  if (o.with_timing)
    twin = std::make_unique<vrw::tlmc::passthrough::PassthroughTiming>(
        "tlm_twin", vrw::tlmc::passthrough::TimingParams{o.lanes, f.words, o.clock_mhz});
  if (sim.vcd()) machine.trace(sim.vcd());
  sim.run();
  if (!host.finished) throw Error(kExitInternal, "passthrough bench: the frame was not read back");
  PassthroughResult r;
  r.output = host.out;
  r.frame_cycles = host.frame_cycles;
  if (twin) r.tlm_frame_cycles = twin->frame_cycles();
  ModelRun& m = r.run;
  m.model = "passthrough-rtl";
  m.options = {{"lanes", o.lanes}, {"gain", o.gain}, {"shift", o.shift}, {"clock_mhz", o.clock_mhz}};
  m.frame.set(r.frame_cycles, o.clock_mhz);
  m.add_block("scaler", machine.scaler().stats());
  m.add_block("host_link", hif.stats());
  m.bottleneck = "scaler (one word per clock)";
  m.simulation.wall_seconds = sim.wall_seconds();
  m.simulation.simulated_cycles = uint64_t(sc_core::sc_time_stamp() / machine.clk.period());
  m.simulation.cycles_per_wall_second = double(r.frame_cycles) / std::max(1e-9, sim.wall_seconds());
  m.images = {{"image", to_image(r.output, width, height)}};
  m.vcd = sim.vcd_path();
  return r;
}

GoldenCheck check_against_golden(const std::vector<uint16_t>& input, int width, int height, const PassthroughOptions& o,
                                 const PassthroughResult& r) {
  const auto g = golden_scale(input, o.gain, o.shift);
  GoldenCheck c;
  c.golden = "plain C++ scaling";
  c.images.push_back(compare_integer_images("image", std::vector<int64_t>(r.output.begin(), r.output.end()),
                                            std::vector<int64_t>(g.begin(), g.end()), width, height, 1, 65535));
  return c;
}

}  // namespace vrw::bench::passthrough
