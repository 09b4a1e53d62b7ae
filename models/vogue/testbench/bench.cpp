#include "models/vogue/testbench/bench.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "models/vogue/testbench/host.h"
#include "models/vogue/tlm/volumem_target.h"
#include "reference/error.h"
#include "reference/image_order_fixed.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::vogue {

using namespace vrw::rtl::vogue;
using nlohmann::json;

VogueParams VogueOptions::unit_params(const Volume& vol, const RenderParams& p) const {
  VogueParams up;
  up.widths = p.fixed;
  up.memory.dims = vol.dims;
  up.memory.capacity_bytes = capacity_bytes;
  up.memory.bank_cycle = bank_cycle;
  up.memory.mapping = mapping;
  up.width = p.view.width;
  up.height = p.view.height;
  up.colossus_units = colossus_units;
  up.rex_windows = rex_windows;
  up.stencil_corners_per_clock = stencil_corners_per_clock;
  up.clock_mhz = clock_mhz;
  up.trace_bank = trace_bank;
  up.validate("vogue");
  if (int(p.lights.size()) > colossus_units)
    throw param_error("vogue: " + std::to_string(p.lights.size()) + " lights need as many cascaded COLOSSUS units, " +
                      "the unit has " + std::to_string(colossus_units));
  host.validate("vogue host link");
  return up;
}

json VogueOptions::to_json() const {
  return {{"mapping", to_string(mapping)},
          {"bank_cycle", bank_cycle},
          {"capacity_bytes", capacity_bytes},
          {"colossus_units", colossus_units},
          {"rex_windows", rex_windows},
          {"stencil_corners_per_clock", stencil_corners_per_clock},
          {"clock_mhz", clock_mhz},
          {"host_link_mhz", host.clock_mhz},
          {"host_link_bytes_per_cycle", host.bytes_per_cycle}};
}

namespace {

std::string bottleneck(const VogueStats& s, GradientMode mode) {
  const double f = double(std::max<uint64_t>(1, s.frame_cycles));
  const double mem = double(s.volumem.busy_cycles) / f, rex = double(s.rex.busy_cycles) / f;
  const double setup = double(s.asq.setup_cycles) / f;
  char b[256];
  if (rex > mem)
    std::snprintf(b, sizeof b, "REX stencil unit (%s: %.1f%% busy; VoluMem %.1f%%, ray setup %.1f%%)", to_string(mode),
                  100 * rex, 100 * mem, 100 * setup);
  else
    std::snprintf(b, sizeof b,
                  "VoluMem (%d access%s per point: %.1f%% busy, %llu conflict cycles; REX %.1f%%, ray "
                  "setup %.1f%%)",
                  gradient_accesses(mode), gradient_accesses(mode) > 1 ? "es" : "", 100 * mem,
                  (unsigned long long)s.volumem.conflict_cycles, 100 * rex, 100 * setup);
  return b;
}

// Host load of a VoluMem target, one x-row per transaction, untimed (the frame is what is timed).
void load_untimed(tlmc::vogue::VoluMemTarget& mem, const Volume& vol) {
  std::vector<uint16_t> row(size_t(vol.dims[0]));
  for (int z = 0; z < vol.dims[2]; ++z)
    for (int y = 0; y < vol.dims[1]; ++y) {
      for (int x = 0; x < vol.dims[0]; ++x) row[size_t(x)] = vol.at(x, y, z);
      tlm::tlm_generic_payload tx;
      tx.set_command(tlm::TLM_WRITE_COMMAND);
      tx.set_address(tlmc::vogue::kVoxels +
                     2ull * uint64_t(vol.dims[0]) * (uint64_t(y) + uint64_t(vol.dims[1]) * uint64_t(z)));
      tx.set_data_ptr(reinterpret_cast<unsigned char*>(row.data()));
      tx.set_data_length(unsigned(row.size() * 2));
      tx.set_streaming_width(unsigned(row.size() * 2));
      sc_core::sc_time d = sc_core::SC_ZERO_TIME;
      mem.b_transport(tx, d);
      if (tx.is_response_error()) throw Error(kExitInternal, "vogue bench: VoluMem target load failed");
    }
}

}  // namespace

VogueRtlResult run_vogue_rtl(const Volume& vol, const RenderParams& p, const VogueOptions& opt) {
  if (!p.bit_accurate) throw param_error("vogue: the model is the bit-accurate datapath (set bit_accurate)");
  p.validate();
  const VogueParams up = opt.unit_params(vol, p);
  VogueRtlResult r;
  r.setup = make_vogue_setup(vol, p);
  vrw::sc::SimulationOptions so;
  so.vcd = opt.vcd;
  vrw::sc::Simulation sim("VOGUE RTL bench", so);
  Vogue unit("vogue", [&] {
    VogueParams q = up;
    q.max_count = std::max(q.max_count, r.setup.max_count);
    return q;
  }());
  tlmc::vogue::HostInterface hif("host_if", unit, opt.host);
  std::vector<uint32_t> rays;
  rays.reserve(r.setup.rays.size() * unit.ray_entry_words());
  for (const auto& e : r.setup.rays) {
    const auto w = unit.ray_entry_layout().encode(e);
    rays.insert(rays.end(), w.begin(), w.end());
  }
  VogueHost host("host", vol, hif.map(), unit.layout().encode(r.setup.frame), std::move(rays), unit.done_event());
  host.socket.bind(hif.socket);
  // The loosely-timed model of the same frame, elaborated beside the pin-level one.
  std::unique_ptr<tlmc::vogue::VoluMemTarget> tmem;
  std::unique_ptr<tlmc::vogue::UnitModel> tunit;
  if (opt.with_timing_model) {
    tmem = std::make_unique<tlmc::vogue::VoluMemTarget>("tlm_volumem", up.memory, up.clock_mhz);
    tunit = std::make_unique<tlmc::vogue::UnitModel>("tlm_vogue", unit.params());
    tunit->bind(*tmem);
    load_untimed(*tmem, vol);
    tunit->configure(r.setup.frame, r.setup.rays);
  }
  if (sim.vcd()) unit.trace(sim.vcd());
  sim.run();
  if (tunit) {
    if (!tunit->done()) throw Error(kExitInternal, "vogue bench: the TLM unit model did not finish");
    r.have_timing = true;
    r.timing = tunit->stats();
    r.timing_pixels.assign(tunit->frame_buffer().begin(), tunit->frame_buffer().end());
  }
  if (!host.finished) throw Error(kExitInternal, "vogue bench: the simulation ended before the frame was read back");
  r.stats = unit.stats();
  if (host.frame_cycles != r.stats.frame_cycles) throw Error(kExitInternal, "vogue bench: cycle register mismatch");
  r.pixels = host.pixels;
  ModelRun& m = r.run;
  m.model = "vogue-rtl";
  m.options = opt.to_json();
  m.volume = {{"name", vol.name}, {"dims", vol.dims}, {"checksum", vol.checksum()}};
  m.params = p.to_json();
  m.frame.set(r.stats.frame_cycles, opt.clock_mhz);
  m.add_block("asq", r.stats.asq);
  m.add_block("volumem", r.stats.volumem);
  m.add_block("rex", r.stats.rex);
  m.add_block("luts", r.stats.luts);
  for (size_t i = 0; i < r.stats.colossus.size(); ++i) m.add_block("colossus" + std::to_string(i), r.stats.colossus[i]);
  m.add_block("comet", r.stats.comet);
  m.add_block("host_link", hif.stats());
  const double fc = double(std::max<uint64_t>(1, r.stats.frame_cycles));
  m.details["rays"] = r.setup.rays.size();
  m.details["samples_defined"] = r.setup.samples;
  m.details["utilisation"] = {{"volumem", double(r.stats.volumem.busy_cycles) / fc},
                              {"rex", double(r.stats.rex.busy_cycles) / fc},
                              {"luts", double(r.stats.luts.lookups) / fc},
                              {"comet", double(r.stats.comet.samples) / fc}};
  m.details["stalls"] = {{"credit_rex_bound", r.stats.asq.credit_stall_cycles},
                         {"memory_busy", r.stats.asq.memory_stall_cycles},
                         {"ray_setup", r.stats.asq.setup_cycles}};
  m.details["points_per_clock"] = double(r.stats.asq.points) / fc;
  m.details["load_seconds_modelled"] = host.load_time.to_seconds();
  m.bottleneck = bottleneck(r.stats, p.gradient);
  m.simulation.wall_seconds = sim.wall_seconds();
  m.simulation.simulated_cycles = uint64_t(std::llround(sc_core::sc_time_stamp() / unit.clk.period()));
  m.simulation.cycles_per_wall_second = m.simulation.wall_seconds > 0 ? fc / m.simulation.wall_seconds : 0;
  m.vcd = sim.vcd_path();
  m.images.push_back({"image", pixels_to_image(r.pixels, p.view.width, p.view.height, p)});
  if (r.have_timing)
    m.details["tlm_unit_model"] = {{"frame_cycles", r.timing.frame_cycles},
                                   {"difference_vs_rtl", double(r.timing.frame_cycles) / fc - 1.0},
                                   {"frame_buffer_equal", r.timing_pixels == r.pixels}};
  return r;
}

VogueTlmResult run_vogue_tlm(const Volume& vol, const RenderParams& p, const VogueOptions& opt) {
  if (!p.bit_accurate) throw param_error("vogue: the model is the bit-accurate datapath (set bit_accurate)");
  p.validate();
  VogueParams up = opt.unit_params(vol, p);
  VogueTlmResult r;
  const VogueSetup setup = make_vogue_setup(vol, p);
  up.max_count = std::max(up.max_count, setup.max_count);
  vrw::sc::Simulation sim("VOGUE TLM bench");
  tlmc::vogue::VoluMemTarget mem("volumem", up.memory, up.clock_mhz);
  tlmc::vogue::UnitModel unit("vogue_tlm", up);
  unit.bind(mem);
  load_untimed(mem, vol);
  unit.configure(setup.frame, setup.rays);
  sim.run();
  if (!unit.done()) throw Error(kExitInternal, "vogue TLM bench: the frame did not finish");
  r.stats = unit.stats();
  r.volumem = mem.stats();
  r.pixels.assign(unit.frame_buffer().begin(), unit.frame_buffer().end());
  ModelRun& m = r.run;
  m.model = "vogue-tlm";
  m.options = opt.to_json();
  m.volume = {{"name", vol.name}, {"dims", vol.dims}, {"checksum", vol.checksum()}};
  m.params = p.to_json();
  m.frame.set(r.stats.frame_cycles, opt.clock_mhz);
  m.add_block("unit", r.stats);
  m.add_block("volumem", r.volumem);
  m.add_block("comet", unit.comet_stats());
  m.details["samples_defined"] = setup.samples;
  m.details["rays"] = setup.rays.size();
  m.simulation.wall_seconds = sim.wall_seconds();
  m.simulation.simulated_cycles = r.stats.frame_cycles;
  m.simulation.cycles_per_wall_second =
      m.simulation.wall_seconds > 0 ? double(r.stats.frame_cycles) / m.simulation.wall_seconds : 0;
  m.details["points_per_wall_second"] =
      m.simulation.wall_seconds > 0 ? double(r.stats.points) / m.simulation.wall_seconds : 0;
  m.details["frame_cpu_seconds"] = r.stats.cpu_seconds;
  m.details["points_per_cpu_second"] = r.stats.cpu_seconds > 0 ? double(r.stats.points) / r.stats.cpu_seconds : 0;
  m.images.push_back({"image", pixels_to_image(r.pixels, p.view.width, p.view.height, p)});
  return r;
}

std::vector<int64_t> golden_pixels(const Volume& vol, const RenderParams& p) {
  RenderParams gp = p;
  gp.bit_accurate = true;
  const FrameSetup fs(vol, gp);
  const FixedFrame ff(vol, gp, fs);
  std::vector<int64_t> px(size_t(gp.view.width) * size_t(gp.view.height) * 4, 0);
  RenderStats st;
  for (int y = 0; y < gp.view.height; ++y)
    for (int x = 0; x < gp.view.width; ++x) {
      const RaySegment seg = setup_ray(vol, fs.camera.ray(x, y), fs.step_world);
      const FixedPixel g = fixed_datapath_ray(ff, vol, make_fixed_ray(ff, fs, seg), st);
      for (int q = 0; q < 4; ++q) px[(size_t(y) * size_t(gp.view.width) + size_t(x)) * 4 + size_t(q)] = g.rgba[q];
    }
  return px;
}

GoldenCheck check_against_golden(const Volume& vol, const RenderParams& p, const std::vector<int64_t>& pixels) {
  GoldenCheck c;
  c.golden = "image-order bit-accurate";
  const double peak = double(int64_t(1) << p.fixed.accum_bits);
  c.images.push_back(
      compare_integer_images("image", pixels, golden_pixels(vol, p), p.view.width, p.view.height, 4, peak));
  return c;
}

}  // namespace vrw::bench::vogue
