#include "models/vogue/testbench/multi_bench.h"

#include <algorithm>
#include <cstdio>

#include "reference/error.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::vogue {

using namespace vrw::rtl::vogue;

VogueMultiResult run_vogue_multi(const Volume& vol, const RenderParams& p, const VogueOptions& opt,
                                 const tlmc::vogue::MultiUnitParams& mp) {
  if (!p.bit_accurate) throw param_error("vogue: the model is the bit-accurate datapath (set bit_accurate)");
  p.validate();
  mp.validate("vogue");
  VogueParams up = opt.unit_params(vol, p);
  VogueMultiResult r;
  const VogueSetup setup = make_vogue_setup(vol, p);
  up.max_count = std::max(up.max_count, setup.max_count);
  vrw::sc::Simulation sim("VOGUE multi-unit bench");
  tlmc::vogue::MultiUnitModel m("vogue_units", up, mp);
  m.load(vol);
  m.configure(setup.frame, setup.rays);
  sim.run();
  if (!m.done()) throw Error(kExitInternal, "vogue multi-unit bench: the frame did not finish");
  r.stats = m.stats();
  r.pixels.assign(m.frame_buffer().begin(), m.frame_buffer().end());
  NetworkTraffic& n = r.traffic;
  n.frame_hz = opt.clock_mhz * 1e6 / double(std::max<uint64_t>(1, r.stats.frame_cycles));
  n.links = m.links();
  n.links_used = r.stats.links.size();
  double mx = 0;
  for (const auto& l : r.stats.links) n.bytes += l.bytes, n.messages += l.messages, mx = std::max(mx, double(l.bytes));
  n.total_mb_per_s = double(n.bytes) * n.frame_hz / 1e6;
  n.mean_link_mb_per_s = n.links_used ? n.total_mb_per_s / double(n.links_used) : 0;
  n.max_link_mb_per_s = mx * n.frame_hz / 1e6;
  n.mean_all_links_mb_per_s = n.total_mb_per_s / double(n.links);
  ModelRun& run = r.run;
  run.model = "vogue-tlm-" + std::to_string(mp.units) + "-units";
  run.options = opt.to_json();
  run.options["units"] = mp.units;
  run.options["interconnect"] = tlmc::vogue::to_string(mp.interconnect);
  run.options["link_mbps"] = mp.link_mbps;
  run.options["link_latency_ns"] = mp.link_latency_ns;
  run.options["handoff_bytes"] = tlmc::vogue::kHandOffBytes;
  run.volume = {{"name", vol.name}, {"dims", vol.dims}, {"checksum", vol.checksum()}};
  run.params = p.to_json();
  run.frame.set(r.stats.frame_cycles, opt.clock_mhz);
  run.add_block("units", r.stats);
  run.add_block("volumem", m.volumem_stats());
  run.add_block("comet", m.comet_stats());
  run.add_block("network", n);
  run.details["samples_defined"] = setup.samples;
  run.details["rays"] = setup.rays.size();
  // Bottleneck: the busiest unit against the network.
  uint64_t most = 0, least = ~uint64_t(0);
  for (uint64_t q : r.stats.unit_points) most = std::max(most, q), least = std::min(least, q);
  double link_busy = 0;
  for (const auto& l : r.stats.links) link_busy = std::max(link_busy, double(l.busy_cycles));
  const double link_util = link_busy / (double(r.stats.frame_cycles) * mp.link_mbps / opt.clock_mhz);
  char b[320];
  std::snprintf(b, sizeof b,
                "%s; busiest unit %llu points, least %llu (%llu points in all); busiest %s %.1f%% busy, "
                "%llu hand-offs, %.1f MB/s in total at %.2f Hz",
                link_util > 0.5 ? "network" : "the units' VoluMem / REX", (unsigned long long)most,
                (unsigned long long)least, (unsigned long long)r.stats.points,
                mp.interconnect == tlmc::vogue::Interconnect::kBus ? "bus" : "link", 100 * link_util,
                (unsigned long long)r.stats.handoffs, n.total_mb_per_s, n.frame_hz);
  run.bottleneck = b;
  run.simulation.wall_seconds = sim.wall_seconds();
  run.simulation.simulated_cycles = r.stats.frame_cycles;
  run.simulation.cycles_per_wall_second =
      run.simulation.wall_seconds > 0 ? double(r.stats.frame_cycles) / run.simulation.wall_seconds : 0;
  run.details["points_per_wall_second"] =
      run.simulation.wall_seconds > 0 ? double(r.stats.points) / run.simulation.wall_seconds : 0;
  run.details["frame_cpu_seconds"] = r.stats.cpu_seconds;
  run.details["points_per_cpu_second"] = r.stats.cpu_seconds > 0 ? double(r.stats.points) / r.stats.cpu_seconds : 0;
  run.images.push_back({"image", pixels_to_image(r.pixels, p.view.width, p.view.height, p)});
  return r;
}

}  // namespace vrw::bench::vogue
