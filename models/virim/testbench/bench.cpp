#include "models/virim/testbench/bench.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "models/virim/testbench/host.h"
#include "models/virim/testbench/host_setup.h"
#include "reference/object_order/object_order.h"
#include "reference/volume_io.h"
#include "rtl_models/common/params.h"
#include "testbench/common/golden_check.h"
#include "testbench/common/simulation.h"

namespace vrw::bench::virim {

void VirimOptions::validate() const {
  hw.validate("virim");
  rtl::check_range("virim", "modules", modules, 1, 64);
  host.validate("virim host link");
  if (model == VirimModel::kTlm && !vcd.empty())
    throw param_error("virim: a VCD needs the pin-level model (--model rtl); the TLM model has no signals");
  if (model == VirimModel::kTlm && (hw.inject_bus_drop || hw.inject_weight_fault))
    throw param_error("virim: fault injection needs the pin-level model (--model rtl)");
}

nlohmann::json VirimOptions::to_json() const {
  nlohmann::json j = hw.to_json();
  j["modules"] = modules;
  j["model"] = model == VirimModel::kRtl ? "rtl" : "tlm";
  j["module_split"] = "bands";
  j["ray_clip"] = ray_clip;
  j["host_link_mhz"] = host.clock_mhz;
  return j;
}

void apply_widths(rtl::virim::VirimParams& hw, const oo::ObjectOrderParams& p) {
  hw.voxel_bits = p.fixed.voxel_bits;
  hw.weight_frac_bits = p.fixed.weight_frac_bits;
  hw.weight_bits = p.fixed.weight_bits;
  hw.density_bits = p.fixed.density_bits;
  hw.grad_bits = p.fixed.grad_bits;
}

void check_volume_fits(const rtl::virim::NeighbourMemoryParams& m, const Volume& vol) {
  const size_t need = m.words_needed(vol.dims[0], vol.dims[1], vol.dims[2]);
  if (need > m.words_per_bank)
    throw param_error("virim: volume " + std::to_string(vol.dims[0]) + "x" + std::to_string(vol.dims[1]) + "x" +
                      std::to_string(vol.dims[2]) + " does not fit the DRAM (" + std::to_string(need) +
                      " words per bank needed, " + std::to_string(m.words_per_bank) + " held; --dram-words)");
}

std::vector<int64_t> golden_pixels(const Volume& vol, const oo::ObjectOrderParams& p0) {
  oo::ObjectOrderParams p = p0;
  p.bit_accurate = true;
  const Image img = oo::render_object_order_fixed(vol, p);
  const double s = double(int64_t(1) << p.fixed.accum_bits);
  std::vector<int64_t> px(img.rgba.size());
  for (size_t i = 0; i < px.size(); ++i) px[i] = std::llround(double(img.rgba[i]) * s);
  return px;
}

ModelRun run_virim(const Volume& vol, oo::ObjectOrderParams p, VirimOptions o) {
  p.bit_accurate = true;
  p.validate();
  apply_widths(o.hw, p);
  o.validate();
  check_volume_fits(o.hw.memory, vol);
  const HostSetup setup = make_host_setup(vol, p, o.modules, true, o.ray_clip);

  const bool tlm = o.model == VirimModel::kTlm;
  sc::Simulation sim(tlm ? "VIRIM TLM bench" : "VIRIM RTL bench", {o.vcd});
  std::vector<std::unique_ptr<rtl::virim::Virim>> rtls;
  std::vector<std::unique_ptr<tlmc::virim::VirimLt>> lts;
  std::vector<rtl::virim::ModuleHostSide*> machines;
  std::vector<std::unique_ptr<tlmc::virim::HostInterface>> ifs;
  std::vector<std::unique_ptr<VirimHost>> hosts;
  int finished = 0;
  for (int m = 0; m < o.modules; ++m) {
    const std::string s = std::to_string(m);
    if (tlm) {
      lts.push_back(std::make_unique<tlmc::virim::VirimLt>(("virim" + s).c_str(), o.hw));
      machines.push_back(lts.back().get());
    } else {
      // The clock signal only where a waveform shows it (module 0 is traced): same edges either way.
      rtls.push_back(std::make_unique<rtl::virim::Virim>(("virim" + s).c_str(), o.hw, m == 0 && !o.vcd.empty()));
      machines.push_back(rtls.back().get());
    }
    ifs.push_back(std::make_unique<tlmc::virim::HostInterface>(("host_if" + s).c_str(), *machines.back(), o.host));
    hosts.push_back(std::make_unique<VirimHost>(("host" + s).c_str(), vol, setup, m, machines.back()->done_event(),
                                                [&finished, &o] {
                                                  if (++finished == o.modules) sc_core::sc_stop();
                                                }));
    hosts.back()->socket.bind(ifs.back()->socket);
  }
  if (!tlm) rtls[0]->trace(sim.vcd());
  // Watchdog: every unit's work one after the other, twice, bounds a frame that can finish;
  // a module whose DSPs wait for words that never come (a lost bus word) trips it.
  const auto& w0 = setup.window;
  const double locs = double(w0.width + 2) * double(w0.planes + 2) * double(w0.slices + 2);
  const double bound =
      2 * (locs * o.hw.memory.page_miss_cycles + locs * (o.hw.dsp.cycles_per_element + o.hw.dsp.light_pass_cycles) +
           locs * 16 * o.hw.clock_mhz / o.hw.master.link_mbytes_per_s) +
      1e5;
  sim.run(sc_core::sc_time(bound / o.hw.clock_mhz, sc_core::SC_US));
  if (finished != o.modules)
    throw Error(kExitInternal, "virim: the frame did not finish within " + std::to_string(uint64_t(bound)) +
                                   " cycles (a module's DSPs are waiting for words that never came)");

  ModelRun r;
  r.model = std::string(tlm ? "virim-tlm" : "virim-rtl") +
            (o.modules == 1 ? "" : "-" + std::to_string(o.modules) + "-modules");
  r.options = o.to_json();
  r.volume = {{"dims", vol.dims}, {"name", vol.name}};
  r.params = p.to_json();
  uint64_t frame = 0;
  int slowest = 0;
  for (int m = 0; m < o.modules; ++m)
    if (hosts[size_t(m)]->frame_cycles > frame) frame = hosts[size_t(m)]->frame_cycles, slowest = m;
  r.frame.set(frame, o.hw.clock_mhz);
  // The image: each module's planes of the window; pixels outside the window are 0 (transparent).
  const int W = setup.image_width, H = setup.image_height, Ww = setup.width, u0 = setup.window.u0;
  std::vector<int64_t> px(size_t(W) * size_t(H) * 4, 0);
  for (int m = 0; m < o.modules; ++m) {
    const auto& ms = setup.modules[size_t(m)];
    const auto& got = hosts[size_t(m)]->pixels;
    for (int v = ms.v0; v < ms.v1; ++v)
      std::copy(got.begin() + ptrdiff_t(v - ms.v0) * Ww * 4, got.begin() + ptrdiff_t(v - ms.v0 + 1) * Ww * 4,
                px.begin() + (ptrdiff_t(v) * W + u0) * 4);
  }
  Image img(W, H);
  const double s = 1.0 / double(int64_t(1) << p.fixed.accum_bits);
  for (size_t i = 0; i < px.size(); ++i) img.rgba[i] = float(double(px[i]) * s);
  r.images.push_back({"image", img});
  // Per-block stats of the slowest module (module 0's when equal).
  r.blocks = tlm ? lts[size_t(slowest)]->block_stats() : rtls[size_t(slowest)]->block_stats();
  uint64_t bulk = 0;
  nlohmann::json host;
  for (int m = 0; m < o.modules; ++m) bulk += hosts[size_t(m)]->bulk_bytes;
  host["bulk_bytes"] = bulk;
  host["modelled_load_seconds"] = double(bulk) / (o.host.clock_mhz * 1e6 * o.host.bytes_per_cycle);
  host["link"] = ifs[0]->stats();
  r.details["host"] = host;
  r.details["slowest_module"] = slowest;
  const auto& win = setup.window;
  r.details["grid"] = {{"width", W}, {"height", H}, {"slices", setup.grid_slices}};
  r.details["window"] = {{"u0", win.u0}, {"width", win.width},   {"v0", win.v0},      {"planes", win.planes},
                         {"k0", win.k0}, {"slices", win.slices}, {"boxed", win.boxed}};
  // Every module's share of the frame, as the machines counted it.
  long long locations = 0, elements = 0;
  for (int m = 0; m < o.modules; ++m) {
    const nlohmann::json b = tlm ? lts[size_t(m)]->block_stats() : rtls[size_t(m)]->block_stats();
    locations += b["memory"]["locations"].get<long long>();
    elements += b["dsps"]["elements"].get<long long>();
  }
  r.details["resampled_locations"] = locations;
  r.details["dsp_elements"] = elements;
  r.details["voxels"] = (long long)vol.voxel_count();
  r.simulation.wall_seconds = sim.wall_seconds();
  uint64_t simulated = 0;
  const sc_core::sc_time period(1e6 / o.hw.clock_mhz, sc_core::SC_PS);
  simulated = uint64_t(o.modules) * uint64_t(sc_core::sc_time_stamp() / period);
  r.simulation.simulated_cycles = simulated;
  r.simulation.cycles_per_wall_second =
      r.simulation.wall_seconds > 0 ? double(simulated) / r.simulation.wall_seconds : 0;
  r.vcd = sim.vcd_path();
  r.details["explain"] = explain(r);
  r.bottleneck = r.details["explain"]["bottleneck"].get<std::string>();
  if (o.check) {
    GoldenCheck g;
    g.golden = "object-order bit-accurate";
    g.images.push_back(
        compare_integer_images("image", px, golden_pixels(vol, p), W, H, 4, double(int64_t(1) << p.fixed.accum_bits)));
    r.golden = g;
  }
  return r;
}

const Table1Row kTable1[3] = {{1, "regular/engine_256x256x128_uint8.nhdr", "256x256x128", 2.5},
                              {4, "regular/engine_256x256x128_uint8.nhdr", "256x256x128", 10},
                              {8, "regular/bonsai_256x256x256_uint8.nhdr", "256x256x256", 10}};

oo::ObjectOrderParams table1_params(const Volume& vol) {
  oo::ObjectOrderParams p;
  const double diag = std::sqrt(double(vol.dims[0]) * vol.dims[0] + double(vol.dims[1]) * vol.dims[1] +
                                double(vol.dims[2]) * vol.dims[2]);
  p.view.width = p.view.height = int(std::ceil(diag));
  p.view.azimuth = 45, p.view.elevation = 0;
  p.step = 1;
  p.tf = TransferFunction::preset("ramp");
  p.bit_accurate = true;
  return p;
}

VirimOptions table1_options() {
  VirimOptions o;
  o.model = VirimModel::kTlm;
  o.ray_clip = true;
  return o;
}

ModelRun run_table1_row(const Table1Row& row, const std::string& data_dir, VirimOptions o) {
  const Volume vol = load_volume(data_dir + "/" + row.file);
  o.modules = row.modules;
  o.vcd.clear();
  o.check = false;
  return run_virim(vol, table1_params(vol), o);
}

nlohmann::json explain(const ModelRun& r) {
  const auto& b = r.blocks;
  const double mhz = r.frame.clock_mhz, cycles = double(r.frame.frame_cycles);
  const double locs = b["memory"]["locations"].get<double>();
  const double mem_busy = b["memory"]["busy_cycles"].get<double>();
  const double dsp_elems = b["dsps"]["elements"].get<double>();
  const int ndsp = int(b["dsps"]["dsp"].size());
  double light = 0, busiest = 0;
  for (const auto& d : b["dsps"]["dsp"]) {
    light += d["light_pass_cycles"].get<double>();
    busiest = std::max(busiest, d["busy_cycles"].get<double>());
  }
  const double cpe = r.options["dsp_cycles_per_element"].get<double>();
  const double transfer = b["master_cpu"]["transfer_cycles"].get<double>();
  uint64_t full = 0;
  for (const auto& f : b["fifos"]) full += f["full_cycles"].get<uint64_t>();
  nlohmann::json e;
  // Rates in elements (resample locations) per second at the clock.
  e["geometry_unit_locations_per_second"] =
      mem_busy > 0 ? locs / mem_busy * mhz * 1e6 : 0.0;  // while it is not held up
  e["geometry_unit_cycles_per_location"] = locs > 0 ? mem_busy / locs : 0.0;
  e["dsp_peak_elements_per_second"] = ndsp * mhz * 1e6 / cpe;
  e["one_dsp_elements_per_second"] = mhz * 1e6 / cpe;
  e["geometry_unit_vs_one_dsp"] = mem_busy > 0 ? (locs / mem_busy) * cpe : 0.0;
  e["frame_locations_per_second"] = cycles > 0 ? locs / cycles * mhz * 1e6 : 0.0;
  e["voxels_per_second"] = cycles > 0 ? r.details["voxels"].get<double>() / cycles * mhz * 1e6 : 0.0;
  // Over the whole frame (every module's share), not just the slowest module's.
  e["resampled_per_voxel"] =
      r.details["resampled_locations"].get<double>() / std::max(1.0, r.details["voxels"].get<double>());
  e["dsp_elements"] = dsp_elems;
  e["page_miss_rate"] = b["memory"]["bank_reads"].get<double>() > 0
                            ? b["memory"]["page_misses"].get<double>() / b["memory"]["bank_reads"].get<double>()
                            : 0.0;
  e["light_pass_fraction_of_dsp_busy"] =
      b["dsps"]["busy_cycles"].get<double>() > 0 ? light / b["dsps"]["busy_cycles"].get<double>() : 0.0;
  e["fifo_full_cycles"] = full;
  e["image_transfer_fraction"] = cycles > 0 ? transfer / cycles : 0.0;
  e["busiest_dsp_fraction"] = cycles > 0 ? busiest / cycles : 0.0;
  e["memory_busy_fraction"] = cycles > 0 ? mem_busy / cycles : 0.0;
  e["bus_utilisation"] = b["bus"]["utilisation"];
  std::string who;
  const double dspf = e["busiest_dsp_fraction"].get<double>(), memf = e["memory_busy_fraction"].get<double>();
  if (dspf >= memf)
    who = "ray-casting unit: the busiest DSP computes " + std::to_string(int(std::lround(100 * dspf))) +
          "% of the frame (FIFOs full " + std::to_string(full) + " cycles hold up the geometry unit)";
  else
    who = "geometry unit: the eight-neighbour memory is busy " + std::to_string(int(std::lround(100 * memf))) +
          "% of the frame (page misses " + std::to_string(int(std::lround(100 * e["page_miss_rate"].get<double>()))) +
          "% of bank reads)";
  e["bottleneck"] = who;
  return e;
}

}  // namespace vrw::bench::virim
