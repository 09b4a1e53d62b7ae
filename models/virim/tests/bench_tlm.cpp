// The loosely-timed VIRIM module against the pin-level one on the sizes both run: the same
// image (both bit-exact against the golden), frame cycles within 1 % (equal where no FIFO
// fills), the same memory and DSP counts and the same FIFO occupancy series. Each model runs
// in its own child process (one elaboration per process). Per-ray entry and exit: both models
// bit-exact with equal cycles (where no FIFO fills), and fewer locations and elements than the box.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/virim/testbench/bench.h"
#include "models/virim/tests/views.h"
#include "reference/generators.h"
#include "reference/volume_io.h"
#include "testbench/common/child_process.h"

using namespace vrw;
using namespace vrw::bench::virim;

using vrw::virim_tests::view;

namespace {

nlohmann::json run(const Volume& vol, const oo::ObjectOrderParams& p, VirimOptions o, VirimModel m) {
  o.model = m;
  o.check = true;
  return bench::run_in_child("virim bench", [&] {
    nlohmann::json j = run_virim(vol, p, o);
    return j;
  });
}

uint64_t cycles(const nlohmann::json& j) { return j["frame"]["frame_cycles"].get<uint64_t>(); }
bool exact(const nlohmann::json& j) { return j["golden_check"]["bit_exact"].get<bool>(); }

// Runs both models; returns the TLM's cycles relative to the RTL's - 1.
double compare(const Volume& vol, const oo::ObjectOrderParams& p, const VirimOptions& o, bool same_series) {
  const nlohmann::json rtl = run(vol, p, o, VirimModel::kRtl), tlm = run(vol, p, o, VirimModel::kTlm);
  EXPECT_TRUE(exact(rtl));
  EXPECT_TRUE(exact(tlm));
  const auto &a = rtl["blocks"], &b = tlm["blocks"];
  // The same cores saw the same stream: locations, page hits and misses, DSP elements and work.
  for (const char* f : {"locations", "page_hits", "page_misses", "cache_hits", "busy_cycles"})
    EXPECT_EQ(a["memory"][f], b["memory"][f]) << f;
  EXPECT_EQ(a["dsps"]["elements"], b["dsps"]["elements"]);
  EXPECT_EQ(a["dsps"]["busy_cycles"], b["dsps"]["busy_cycles"]);
  EXPECT_EQ(a["bus"]["transfers"], b["bus"]["transfers"]);
  EXPECT_EQ(a["master_cpu"]["transfer_cycles"], b["master_cpu"]["transfer_cycles"]);
  if (same_series) {
    EXPECT_EQ(a["fifo_occupancy"], b["fifo_occupancy"]);
    for (size_t d = 0; d < a["fifos"].size(); ++d)
      EXPECT_EQ(a["fifos"][d]["max_occupancy"], b["fifos"][d]["max_occupancy"]) << "FIFO " << d;
  }
  EXPECT_GT(a["fifo_occupancy"]["dsp"][0].size(), 4u);
  testing::Test::RecordProperty("rtl_cycles", std::to_string(cycles(rtl)));
  testing::Test::RecordProperty("tlm_cycles", std::to_string(cycles(tlm)));
  return double(cycles(tlm)) / double(cycles(rtl)) - 1.0;
}

}  // namespace

TEST(VirimTlm, CyclesEqualRtlMarschnerLobb32) {
  const double rel = compare(make_marschner_lobb(32), view(48, 48, 30, 20), VirimOptions{}, true);
  EXPECT_EQ(rel, 0.0);
}

TEST(VirimTlm, CyclesMatchRtlNeghipTwoModulesLinearPagesSevenDsps) {
  const Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  auto p = view(40, 44, -70, 35, 1.5);
  p.tf = TransferFunction::preset("ramp");
  VirimOptions o;
  o.modules = 2;
  o.hw.dsp.dsps = 7;
  o.hw.memory.layout = rtl::virim::DramLayout::kLinear;
  EXPECT_LT(std::fabs(compare(vol, p, o, false)), 0.01);
}

TEST(VirimTlm, CyclesMatchRtlUnderFifoBackPressure) {
  // 16-word FIFOs: the bus waits on full FIFOs most of the frame. The TLM module holds the
  // memory back when kInFlight locations are between it and the bus (latency.h), where the
  // pin-level pipeline's exact capacity depends on how many of them are Sobel border
  // locations; that leaves it a few tenths of a percent off (0.3 % at this size).
  VirimOptions o;
  o.hw.fifo_depth = 16;
  auto p = view(28, 30, -70, 35);
  p.filter = oo::ResampleFilter::kSinc;
  p.shading = oo::ShadingModel::kPhong;
  const double rel = compare(make_marschner_lobb(24), p, o, false);
  EXPECT_LT(std::fabs(rel), 0.01);
}

TEST(VirimTlm, PerRayEntryAndExitIsBitExactAndResamplesLess) {
  auto p = view(40, 40, 45, 10);
  p.view.perspective = true;
  p.view.distance = 2.0;
  const Volume vol = make_marschner_lobb(32);
  VirimOptions o;
  const nlohmann::json box = run(vol, p, o, VirimModel::kTlm);
  o.ray_clip = true;
  const nlohmann::json ray = run(vol, p, o, VirimModel::kTlm);
  EXPECT_TRUE(exact(box));
  EXPECT_TRUE(exact(ray));
  EXPECT_LT(ray["details"]["resampled_locations"].get<double>(),
            0.8 * box["details"]["resampled_locations"].get<double>());
  EXPECT_LT(ray["details"]["dsp_elements"].get<double>(), 0.8 * box["details"]["dsp_elements"].get<double>());
  EXPECT_LT(cycles(ray), cycles(box));
}

TEST(VirimTlm, PerRayEntryAndExitCentresCubeLightFromTheRightBitExact) {
  auto p = view(30, 26, 75, -40, 0.8);
  p.cube = oo::DataCube::kCentres;
  p.light_from_left = false;
  VirimOptions o;
  o.ray_clip = true;
  o.modules = 3;
  o.hw.fifo_depth = 8;
  EXPECT_TRUE(exact(run(make_marschner_lobb(20), p, o, VirimModel::kTlm)));
}

TEST(VirimTlm, PerRayEntryAndExitCyclesEqualRtlNeghip) {
  // The README's neghip frame with per-ray entry and exit: the pin-level address generator,
  // Sobel and DSPs skip what the TLM module skips, clock for clock.
  const Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  auto p = view(64, 64, 30, 20, 0.5);
  p.tf = TransferFunction::preset("ramp");
  VirimOptions o;
  o.ray_clip = true;
  EXPECT_EQ(compare(vol, p, o, true), 0.0);
}

TEST(VirimTlm, PerRayEntryAndExitCyclesEqualRtlMarschnerLobbTwoViews) {
  VirimOptions o;
  o.ray_clip = true;
  const Volume vol = make_marschner_lobb(32);
  EXPECT_EQ(compare(vol, view(48, 48, 30, 20), o, true), 0.0);
  auto p = view(40, 40, 45, 10);
  p.view.perspective = true;
  p.view.distance = 2.0;
  o.modules = 2;
  EXPECT_EQ(compare(vol, p, o, true), 0.0);
}

TEST(VirimTlm, PerRayEntryAndExitMatchesRtlUnderFifoBackPressure) {
  // 16-word FIFOs, sinc, Phong: as in the box under back-pressure (kInFlight), within 1 %.
  VirimOptions o;
  o.hw.fifo_depth = 16;
  o.ray_clip = true;
  auto p = view(28, 30, -70, 35);
  p.filter = oo::ResampleFilter::kSinc;
  p.shading = oo::ShadingModel::kPhong;
  EXPECT_LT(std::fabs(compare(make_marschner_lobb(24), p, o, false)), 0.01);
}

TEST(VirimTlm, TlmRefusesVcd) {
  VirimOptions o;
  o.ray_clip = true;
  EXPECT_NO_THROW(o.validate());  // both models run per-ray entry and exit
  o.model = VirimModel::kTlm;
  o.vcd = "x";
  EXPECT_THROW(o.validate(), Error);
}
