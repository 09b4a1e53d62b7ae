#include "models/cube3/testbench/bench.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "models/cube3/testbench/host.h"
#include "models/cube3/tlm/cfb_target.h"
#include "reference/error.h"
#include "testbench/common/sc_support.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::cube3 {

using namespace vrw::rtl::cube3;
using nlohmann::json;

int default_bus_width(int n) { return std::max(1, n / 16); }
double default_bus_mhz(int n) { return n <= 128 ? 8.0 : n <= 256 ? 33.0 : 125.0; }

void Cube3Options::resolve(const Volume& vol) {
  if (n == -1) n = cfb_size_for(vol);
  if (bus_width == -1) bus_width = default_bus_width(n);
  if (bus_mhz == -1) bus_mhz = default_bus_mhz(n);
  Cube3Params cp;
  cp.n = n, cp.bus_width = bus_width, cp.bus_mhz = bus_mhz, cp.mapping = mapping,
  cp.ray_buffer_slots = ray_buffer_slots;
  cp.trace_module = trace_module, cp.trace_lane = trace_lane;
  cp.validate("cube3");
  host.validate("cube3 host link");
}

json Cube3Options::to_json() const {
  return {{"n", n},
          {"bus_width_voxels", bus_width},
          {"bus_mhz", bus_mhz},
          {"cfb_mapping", to_string(mapping)},
          {"ray_buffer_slots", ray_buffer_slots},
          {"fetch_region", to_string(fetch)},
          {"tlm_fast_bus", fast_bus_at ? "approximately timed" : "loosely timed"},
          {"host_link_mhz", host.clock_mhz},
          {"host_link_bytes_per_cycle", host.bytes_per_cycle}};
}

namespace {
// The block that bounds the frame: the busiest of the Fast Bus, the CFB and the RPC.
std::string bottleneck(uint64_t frame, uint64_t bus, uint64_t cfb, uint64_t rpc) {
  const double b = frame ? double(bus) / double(frame) : 0, c = frame ? double(cfb) / double(frame) : 0,
               r = frame ? double(rpc) / double(frame) : 0;
  char line[160];
  const char* who = b >= c && b >= r ? "fast_bus" : c >= r ? "cfb" : "rpc";
  std::snprintf(line, sizeof line, "%s (busy %.1f%% of the frame; Fast Bus %.1f%%, CFB %.1f%%, RPC %.1f%%)", who,
                100 * std::max({b, c, r}), 100 * b, 100 * c, 100 * r);
  return line;
}
int ceil_div(int a, int b) { return (a + b - 1) / b; }
// Which fetch region ran, for the summary line.
std::string fetch_note(const Cube3Options& o, uint64_t beams, uint64_t discarded) {
  char line[200];
  if (o.fetch == FetchRegion::kCfb)
    std::snprintf(line, sizeof line, "; fetch region cfb: the whole CFB, %llu beams (%llu used by no ray)",
                  (unsigned long long)beams, (unsigned long long)discarded);
  else
    std::snprintf(line, sizeof line, "; fetch region data: %llu beams inside the data box", (unsigned long long)beams);
  return line;
}
}  // namespace

namespace {
// The pin-level bench over a sequence of volumes of one size (one: a single frame). Frame 0's
// result is returned; the later frames' go to `later`.
Cube3RtlResult run_rtl(const std::vector<const Volume*>& vols, const HybridParams& p, Cube3Options opt,
                       std::vector<Cube3RtlResult>* later) {
  const Volume& vol = *vols.front();
  opt.resolve(vol);
  for (const Volume* v : vols)
    if (v->dims != vol.dims)
      throw param_error("Cube-3 4D: every volume of the sequence must have the first one's dims (" +
                        std::to_string(vol.dims[0]) + "x" + std::to_string(vol.dims[1]) + "x" +
                        std::to_string(vol.dims[2]) + "); '" + v->name + "' has " + std::to_string(v->dims[0]) + "x" +
                        std::to_string(v->dims[1]) + "x" + std::to_string(v->dims[2]));
  Cube3RtlResult r;
  r.options = opt;
  r.setup = make_cube3_setup(vol, p, opt.n, opt.fetch);
  std::vector<Cube3Host::Frame> frames{{&vol, encode_registers(r.setup.frame, opt.n, r.setup.widths)}};
  std::vector<Cube3Setup> setups{r.setup};
  for (size_t k = 1; k < vols.size(); ++k) {
    setups.push_back(make_cube3_setup(*vols[k], p, opt.n, opt.fetch));
    frames.push_back({vols[k], encode_registers(setups.back().frame, opt.n, setups.back().widths)});
  }
  vrw::sc::Simulation sim("Cube-3 RTL bench", {opt.vcd});
  Cube3Params cp;
  cp.n = opt.n, cp.bus_width = opt.bus_width, cp.bus_mhz = opt.bus_mhz, cp.mapping = opt.mapping;
  cp.ray_buffer_slots = opt.ray_buffer_slots, cp.widths = r.setup.widths;
  cp.trace_module = opt.trace_module, cp.trace_lane = opt.trace_lane;
  auto machine = std::make_unique<Cube3>("cube3", cp);
  auto hif = std::make_unique<tlmc::cube3::HostInterface>("host_if", *machine, opt.host);
  auto host = std::make_unique<Cube3Host>("host", hif->address_map(), std::move(frames), opt.n, machine->done_event());
  host->socket.bind(hif->socket);
  // The loosely-timed model of the same frame, elaborated beside the pin-level one (one elaboration).
  std::unique_ptr<tlmc::cube3::CfbTarget> tcfb;
  std::unique_ptr<tlmc::cube3::Cube3Timing> tmodel;
  if (opt.with_timing_model) {
    tcfb = std::make_unique<tlmc::cube3::CfbTarget>("tlm_cfb",
                                                    tlmc::cube3::CfbTargetParams{opt.n, opt.mapping, opt.bus_mhz});
    tlmc::cube3::TimingParams tp;
    tp.n = opt.n, tp.bus_width = opt.bus_width, tp.bus_mhz = opt.bus_mhz, tp.mapping = opt.mapping;
    tp.ray_buffer_slots = opt.ray_buffer_slots;
    tp.fast_bus_at = opt.fast_bus_at;
    tmodel = std::make_unique<tlmc::cube3::Cube3Timing>("tlm_cube3", tp);
    tmodel->cfb.bind(tcfb->socket);
    tlmc::cube3::TimingFrame tf;
    tf.seq = r.setup.frame.seq;
    tf.rays = r.setup.frame.abc.rays;
    tmodel->configure(tf);
  }
  if (sim.vcd()) machine->trace(sim.vcd());
  sim.run();
  r.vcd_path = sim.vcd_path();
  if (!host->finished) throw Error(kExitInternal, "Cube-3 bench: the simulation ended before the frame was read back");
  r.stats = machine->stats();  // a sequence: the block counts are totals, frame_cycles the last frame's
  if (host->readback.back().frame_cycles != r.stats.frame_cycles)
    throw Error(kExitInternal, "Cube-3 bench: cycle register mismatch");
  r.stats.frame_cycles = host->frame_cycles;
  r.stats.frame_seconds = double(r.stats.frame_cycles) / (opt.bus_mhz * 1e6);
  r.stats.frame_rate_hz = 1.0 / r.stats.frame_seconds;
  r.host = hif->stats();
  if (tmodel) {
    if (!tmodel->done()) throw Error(kExitInternal, "Cube-3 bench: the TLM timing model did not finish");
    r.have_timing = true;
    r.timing = tmodel->stats();
    r.timing.cfb_conflicts = tcfb->conflicts;
  }
  r.base = host->base;
  r.load_seconds_modelled = host->load_time.to_seconds();
  r.wall_seconds = sim.wall_seconds();
  r.simulated_cycles = uint64_t(std::llround(sc_core::sc_time_stamp() / machine->clk.period()));
  // Clock edges while the frame ran are what the model's processes work on; the load phase idles.
  r.sim_cycles_per_second = r.wall_seconds > 0 ? double(r.stats.frame_cycles) / r.wall_seconds : 0;
  const auto& g = r.setup.geometry;
  const ViewParams& v = p.render.view;
  r.image = g.perspective ? host_warp_projective(r.base, host->base_width, host->base_height, g.warp_h, v.width,
                                                 v.height, p.fixed.warp_frac_bits, p.fixed.warp_weight_bits)
                          : host_warp(r.base, host->base_width, host->base_height, g.warp, v.width, v.height,
                                      p.fixed.warp_frac_bits, p.fixed.warp_weight_bits);
  r.base_image = pixels_to_image(r.base, host->base_width, host->base_height, p.render.projection, p.fixed);
  r.final_image = pixels_to_image(r.image, v.width, v.height, p.render.projection, p.fixed);

  ModelRun& m = r.run;
  m.model = "cube3-rtl";
  m.options = opt.to_json();
  m.params = p.to_json();
  m.frame.set(r.stats.frame_cycles, opt.bus_mhz);
  const uint64_t F = r.stats.frame_cycles;
  m.add_block("cfb", machine->cfb().stats());
  m.add_block("fast_bus", machine->fast_bus().stats());
  m.blocks["fast_bus"]["bytes"] = r.stats.bus_bytes;
  m.blocks["fast_bus"]["utilisation"] = r.stats.bus_utilisation;
  m.add_block("ray_buffers", machine->ray_buffers().stats());
  m.blocks["trilin"] = {{"samples", r.stats.samples}};
  m.add_block("rpc", machine->rpc().stats());
  m.blocks["rpc"]["pixels_per_active_clock"] = r.stats.rpc_pixels_per_clock;
  m.add_block("host_link", r.host);
  m.bottleneck =
      bottleneck(F, r.stats.bus_busy_cycles, machine->cfb().stats().busy_cycles, machine->rpc().stats().cycles_active) +
      fetch_note(opt, r.stats.beams,
                 machine->ray_buffers().stats().words_discarded / uint64_t(ceil_div(opt.n, opt.bus_width)));
  m.details["fetch"] = {{"region", to_string(opt.fetch)}, {"beams", r.stats.beams}};
  m.details["geometry"] = {
      {"major_axis", g.major()}, {"traversal_axes", g.vol_axis}, {"flip", g.flip}, {"DU", g.DU}, {"DW", g.DW},
      {"base_width", g.width()}, {"base_height", g.height()}};
  m.details["host_load_seconds_modelled"] = r.load_seconds_modelled;
  if (r.have_timing)
    m.details["tlm_timing_model"] = {{"frame_cycles", r.timing.frame_cycles},
                                     {"difference_vs_rtl", double(r.timing.frame_cycles) / double(F) - 1.0}};
  m.simulation.wall_seconds = r.wall_seconds;
  m.simulation.simulated_cycles = r.simulated_cycles;
  m.simulation.cycles_per_wall_second = r.sim_cycles_per_second;
  m.images = {{"image", r.final_image}, {"base", r.base_image}};
  m.vcd = r.vcd_path;
  // The later frames of a sequence: read back, warped on the host like the first.
  for (size_t k = 1; later && k < vols.size(); ++k) {
    const Cube3Host::Readback& rb = host->readback[k];
    Cube3RtlResult f;
    f.options = opt;
    f.setup = setups[k];
    f.base = rb.base;
    f.stats.frame_cycles = rb.frame_cycles;
    f.stats.frame_seconds = double(rb.frame_cycles) / (opt.bus_mhz * 1e6);
    f.stats.frame_rate_hz = 1.0 / f.stats.frame_seconds;
    f.load_seconds_modelled = (rb.load_end - rb.load_start).to_seconds();
    const auto& gk = f.setup.geometry;
    f.image = gk.perspective ? host_warp_projective(f.base, rb.base_width, rb.base_height, gk.warp_h, v.width, v.height,
                                                    p.fixed.warp_frac_bits, p.fixed.warp_weight_bits)
                             : host_warp(f.base, rb.base_width, rb.base_height, gk.warp, v.width, v.height,
                                         p.fixed.warp_frac_bits, p.fixed.warp_weight_bits);
    f.base_image = pixels_to_image(f.base, rb.base_width, rb.base_height, p.render.projection, p.fixed);
    f.final_image = pixels_to_image(f.image, v.width, v.height, p.render.projection, p.fixed);
    later->push_back(std::move(f));
  }
  return r;
}
}  // namespace

Cube3RtlResult run_cube3_rtl(const Volume& vol, const HybridParams& p, Cube3Options opt) {
  return run_rtl({&vol}, p, std::move(opt), nullptr);
}

Cube3SequenceResult run_cube3_rtl_sequence(const std::vector<Volume>& vols, const HybridParams& p, Cube3Options opt) {
  if (vols.empty()) throw param_error("Cube-3 4D: the sequence has no volume");
  std::vector<const Volume*> ptrs;
  for (const Volume& v : vols) ptrs.push_back(&v);
  Cube3SequenceResult s;
  std::vector<Cube3RtlResult> later;
  s.frames.push_back(run_rtl(ptrs, p, std::move(opt), &later));
  for (auto& f : later) s.frames.push_back(std::move(f));
  ModelRun& m = s.run;
  m = s.frames.front().run;
  m.model = "cube3-rtl-4d";
  // Host-link time per volume against frame time: which one bounds the 4D rate. The host
  // reloads the CFB between frames (one CFB: no loading while a frame reads it).
  nlohmann::json seq = nlohmann::json::array();
  double load = 0, frame = 0;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    const Cube3RtlResult& f = s.frames[k];
    seq.push_back({{"volume", vols[k].name},
                   {"frame_cycles", f.stats.frame_cycles},
                   {"frame_seconds", f.stats.frame_seconds},
                   {"host_load_seconds", f.load_seconds_modelled}});
    load += f.load_seconds_modelled, frame += f.stats.frame_seconds;
    if (k > 0) {
      m.images.push_back({"f" + std::to_string(k), f.final_image});
      m.images.push_back({"f" + std::to_string(k) + "_base", f.base_image});
    }
  }
  // The blocks' counts are totals over the sequence: their shares are of all frames' cycles.
  uint64_t cycles = 0;
  for (const auto& f : s.frames) cycles += f.stats.frame_cycles;
  const auto busy = [&](const char* block, const char* field) { return m.blocks[block][field].get<uint64_t>(); };
  m.bottleneck =
      bottleneck(cycles, busy("fast_bus", "busy_cycles"), busy("cfb", "busy_cycles"), busy("rpc", "cycles_active")) +
      fetch_note(s.frames.front().options, busy("fast_bus", "beams"),
                 busy("ray_buffers", "words_discarded") /
                     uint64_t(ceil_div(s.frames.front().options.n, s.frames.front().options.bus_width)));
  m.blocks["fast_bus"]["utilisation"] = double(busy("fast_bus", "busy_cycles")) / double(cycles);
  load /= double(s.frames.size()), frame /= double(s.frames.size());
  s.host_load_seconds = load, s.frame_seconds = frame, s.rate_hz = 1.0 / (load + frame);
  m.details["sequence"] = {{"frames", seq},
                           {"mean_host_load_seconds", load},
                           {"mean_frame_seconds", frame},
                           {"rate_hz", s.rate_hz},
                           {"bound_by", load > frame ? "host link" : "machine"}};
  char line[240];
  std::snprintf(line, sizeof line,
                "; 4D, %zu volumes: host link %.3f ms per volume, frame %.3f ms: the %s bounds the 4D rate "
                "(%.2f volumes/s = 1/(load + frame))",
                s.frames.size(), load * 1e3, frame * 1e3, load > frame ? "host link" : "machine", s.rate_hz);
  m.bottleneck += line;
  return s;
}

namespace {
tlmc::cube3::TimingFrame timing_frame(const Cube3Setup& s) {
  tlmc::cube3::TimingFrame tf;
  tf.seq = s.frame.seq;
  tf.rays = s.frame.abc.rays;
  return tf;
}
}  // namespace

Cube3TlmResult run_cube3_tlm(const Volume& vol, const HybridParams& p, Cube3Options opt, bool load) {
  opt.resolve(vol);
  Cube3TlmResult r;
  r.options = opt;
  const Cube3Setup s = make_cube3_setup(vol, p, opt.n, opt.fetch);
  vrw::sc::Simulation sim("Cube-3 TLM bench");
  tlmc::cube3::CfbTargetParams cp{opt.n, opt.mapping, opt.bus_mhz};
  tlmc::cube3::CfbTarget cfb("cfb", cp);
  tlmc::cube3::TimingParams tp;
  tp.n = opt.n, tp.bus_width = opt.bus_width, tp.bus_mhz = opt.bus_mhz, tp.mapping = opt.mapping;
  tp.ray_buffer_slots = opt.ray_buffer_slots;
  tp.fast_bus_at = opt.fast_bus_at;
  tlmc::cube3::Cube3Timing model("cube3_tlm", tp);
  model.cfb.bind(cfb.socket);
  model.configure(timing_frame(s));
  if (load) {
    // Host load through the CFB target's debug-free path (untimed: the frame time is what is modelled).
    std::vector<uint16_t> row(size_t(vol.dims[0]));
    for (int z = 0; z < vol.dims[2]; ++z)
      for (int y = 0; y < vol.dims[1]; ++y) {
        for (int x = 0; x < vol.dims[0]; ++x) row[size_t(x)] = vol.at(x, y, z);
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_WRITE_COMMAND);
        tx.set_address(tlmc::cube3::kCfbVoxels + 2ull * uint64_t(opt.n) * (uint64_t(y) + uint64_t(opt.n) * z));
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(row.data()));
        tx.set_data_length(unsigned(row.size() * 2));
        tx.set_streaming_width(unsigned(row.size() * 2));
        sc_core::sc_time d = sc_core::SC_ZERO_TIME;
        cfb.b_transport(tx, d);
      }
  }
  sim.run();
  if (!model.done()) throw Error(kExitInternal, "Cube-3 TLM bench: the frame did not finish");
  r.stats = model.stats();
  r.stats.cfb_conflicts = cfb.conflicts;
  r.wall_seconds = sim.wall_seconds();
  ModelRun& m = r.run;
  m.model = "cube3-tlm";
  m.options = opt.to_json();
  m.frame.set(r.stats.frame_cycles, opt.bus_mhz);
  m.blocks["cfb"] = {{"beams", cfb.beams}, {"conflicts", cfb.conflicts}, {"conflict_cycles", cfb.conflict_cycles}};
  const auto bus = model.bus_stats();
  m.blocks["fast_bus"] = {{"grants", bus.grants},
                          {"busy_cycles", bus.busy_cycles},
                          {"wait_cycles", bus.wait_cycles},
                          {"bytes", bus.bytes},
                          {"utilisation", r.stats.bus_utilisation},
                          {"credit_stall_cycles", r.stats.credit_stall_cycles}};
  m.blocks["reader"] = {{"wait_cycles", r.stats.reader_wait_cycles}};
  m.details["transactions"] = r.stats.transactions;
  m.details["quantum_syncs"] = r.stats.syncs;
  m.bottleneck = bottleneck(r.stats.frame_cycles, r.stats.bus_busy_cycles, 0, 0) +
                 fetch_note(opt, r.stats.beams, r.stats.discarded_beams);
  m.details["fetch"] = {{"region", to_string(opt.fetch)}, {"beams", r.stats.beams}};
  m.simulation.wall_seconds = r.wall_seconds;
  m.simulation.simulated_cycles = r.stats.frame_cycles;
  m.simulation.cycles_per_wall_second = r.wall_seconds > 0 ? double(r.stats.frame_cycles) / r.wall_seconds : 0;
  return r;
}

GoldenCheck check_against_golden(const Volume& vol, const HybridParams& p, const Cube3RtlResult& r) {
  HybridParams gp = p;
  gp.render.bit_accurate = true;
  const HybridResult g = render_hybrid(vol, gp);
  // The integer range of a channel: accum_bits (MIP: the voxel range).
  const double peak = double((int64_t(1) << std::max(p.fixed.accum_bits, p.fixed.voxel_bits)) - 1);
  GoldenCheck c;
  c.golden = "hybrid bit-accurate";
  c.images.push_back(compare_integer_images("base plane", r.base, g.base_fixed.rgba, r.setup.geometry.width(),
                                            r.setup.geometry.height(), 4, peak));
  const ViewParams& v = p.render.view;
  c.images.push_back(compare_integer_images("final image", r.image, g.image_fixed.rgba, v.width, v.height, 4, peak));
  return c;
}

std::vector<Table3Row> paper_table3() {
  return {{8, 128, 30, 0, {}}, {33, 256, 30, 0, {}}, {66, 512, 15, 0, {}}, {125, 512, 30, 0, {}}};
}

std::vector<Table3Row> run_table3(std::vector<Table3Row> rows, const HybridParams& p, int bus_width) {
  vrw::sc::Simulation sim("Cube-3 Table 3");
  std::vector<std::unique_ptr<tlmc::cube3::CfbTarget>> cfbs;
  std::vector<std::unique_ptr<tlmc::cube3::Cube3Timing>> models;
  for (size_t i = 0; i < rows.size(); ++i) {
    Table3Row& row = rows[i];
    row.bus_width = bus_width == -1 ? default_bus_width(row.n) : bus_width;
    // The frame of an n^3 volume (its data do not change the timing; the CFB stays zero).
    Volume shape;
    shape.dims = {row.n, row.n, row.n};
    const Cube3Setup s = make_cube3_setup(shape, p, row.n);
    const std::string tag = "row" + std::to_string(i);
    cfbs.push_back(std::make_unique<tlmc::cube3::CfbTarget>(
        (tag + "_cfb").c_str(), tlmc::cube3::CfbTargetParams{row.n, CfbMapping::kSkewed, row.bus_mhz}));
    tlmc::cube3::TimingParams tp;
    tp.n = row.n, tp.bus_width = row.bus_width, tp.bus_mhz = row.bus_mhz;
    models.push_back(std::make_unique<tlmc::cube3::Cube3Timing>((tag + "_cube3").c_str(), tp));
    models.back()->cfb.bind(cfbs.back()->socket);
    models.back()->configure(timing_frame(s));
  }
  sim.run();
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!models[i]->done()) throw Error(kExitInternal, "Table 3: a row's frame did not finish");
    rows[i].stats = models[i]->stats();
  }
  return rows;
}

std::string format_table3(const std::vector<Table3Row>& rows) {
  std::string out = "Cube-3 Table 3 from simulated cycles (TLM timing model, skewed CFB)\n";
  out += "bus MHz  dataset  width vox/cyc  frame cycles  simulated Hz  paper Hz  error\n";
  char line[160];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%7.0f  %4d^3   %13d  %12llu  %12.2f  %8.0f  %+5.1f%%\n", r.bus_mhz, r.n,
                  r.bus_width, (unsigned long long)r.stats.frame_cycles, r.stats.frame_rate_hz, r.paper_hz,
                  100.0 * r.error());
    out += line;
  }
  return out;
}

}  // namespace vrw::bench::cube3
