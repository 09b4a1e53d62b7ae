// VOGUE bench tests: scenes end to end through the pin-level unit (host, TLM host interface,
// ASQ, VoluMem, REX, LUTs, COLOSSUS, COMET, frame buffer), each required to be bit-exact with
// the golden image-order caster's bit-accurate path: every gradient mode, orthographic and
// perspective, one to four lights, depth cueing, every projection scheme, Marschner-Lobb and
// a real dataset, the naive bank mapping. One elaboration per TEST (ctest: one process each).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "models/vogue/testbench/bench.h"
#include "reference/generators.h"
#include "reference/volume_io.h"
#include "testbench/common/vcd_check.h"

using namespace vrw;
using namespace vrw::bench::vogue;

namespace {

RenderParams scene(GradientMode mode, int size = 16, double az = 30, double el = 20) {
  RenderParams p;
  p.view.azimuth = az;
  p.view.elevation = el;
  p.view.width = p.view.height = size;
  p.tf = TransferFunction::preset("ml");
  p.gradient = mode;
  p.bit_accurate = true;
  p.threads = 1;
  return p;
}

VogueRtlResult expect_exact(const Volume& vol, const RenderParams& p, VogueOptions o = {}) {
  VogueRtlResult r = run_vogue_rtl(vol, p, o);
  const vrw::bench::GoldenCheck c = check_against_golden(vol, p, r.pixels);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.stats.comet.pixels, 0u);
  // Something was drawn: not every pixel is zero.
  bool any = false;
  for (auto v : r.pixels) any |= v != 0;
  EXPECT_TRUE(any);
  return r;
}

}  // namespace

TEST(VogueBench, FastModeOrthographicMl16IsBitExactAtOnePointPerClock) {
  const Volume vol = make_marschner_lobb(16);
  const auto r = expect_exact(vol, scene(GradientMode::kFast));
  const auto& s = r.stats;
  EXPECT_EQ(s.volumem.total_conflicts(), 0u);
  EXPECT_EQ(s.asq.accesses, s.asq.points);  // one access per point
  // One point per clock while issuing: every clock of the ASQ's busy time is a point or a ray setup.
  EXPECT_EQ(s.asq.credit_stall_cycles, 0u);
  EXPECT_EQ(s.asq.memory_stall_cycles, 0u);
  EXPECT_EQ(s.asq.busy_cycles, s.asq.points + s.asq.setup_cycles);
}

TEST(VogueBench, Central4IsBitExactWithFourAccessesPerPoint) {
  const Volume vol = make_marschner_lobb(16);
  const auto r = expect_exact(vol, scene(GradientMode::kCentral4));
  EXPECT_EQ(r.stats.asq.accesses, 4 * r.stats.asq.points);
  EXPECT_EQ(r.stats.volumem.total_conflicts(), 0u);
}

TEST(VogueBench, Stencil7IsBitExactAndRexBound) {
  const Volume vol = make_marschner_lobb(16);
  const auto r = expect_exact(vol, scene(GradientMode::kStencil7));
  EXPECT_EQ(r.stats.asq.accesses, 7 * r.stats.asq.points);
  EXPECT_EQ(r.stats.volumem.total_conflicts(), 0u);
  // One corner per clock: 8 clocks per point in the stencil unit, so the ASQ waits for credits.
  EXPECT_GT(r.stats.asq.credit_stall_cycles, 0u);
  EXPECT_EQ(r.stats.rex.busy_cycles, 8 * r.stats.rex.windows);
}

TEST(VogueBench, PerspectiveIsBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kCentral4, 20, 40, -25);
  p.view.perspective = true;
  p.view.distance = 1.5;
  expect_exact(vol, p);
}

TEST(VogueBench, FourLightsAndDepthCueAreBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast, 16, 120, 35);
  p.lights = {Light{{-1, -1, -2}, 0.8}, Light{{1, -0.5, -1}, 0.6}, Light{{0.3, 1, -2}, 0.5}, Light{{0, 0, 0.4}, 0.3}};
  p.depth_cue = 0.7;
  const auto r = expect_exact(vol, p);
  ASSERT_EQ(r.stats.colossus.size(), 4u);
  for (const auto& c : r.stats.colossus) EXPECT_GT(c.lit, 0u) << "every cascaded COLOSSUS applied its light";
}

TEST(VogueBench, PerspectiveTwoLightsStencilDepthCueBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kStencil7, 16, -60, 10);
  p.view.perspective = true;
  p.lights = {Light{{-1, -1, -2}, 1.0}, Light{{1, 1, -1}, 0.5}};
  p.depth_cue = 1.0;
  expect_exact(vol, p);
}

TEST(VogueBench, MipIsBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast);
  p.projection = Projection::kMip;
  expect_exact(vol, p);
}
TEST(VogueBench, FirstOpaqueIsBitExactAndStopsRays) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast);
  p.projection = Projection::kFirstOpaque;
  p.opaque_threshold = 0.2;
  const auto r = expect_exact(vol, p);
  EXPECT_GT(r.stats.comet.opaque_stops, 0u);
  EXPECT_GT(r.stats.asq.terminated_rays, 0u);
}
TEST(VogueBench, LastOpaqueIsBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kCentral4);
  p.projection = Projection::kLastOpaque;
  p.opaque_threshold = 0.2;
  expect_exact(vol, p);
}
TEST(VogueBench, WeightedSumIsBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast);
  p.projection = Projection::kWeightedSum;
  expect_exact(vol, p);
}
TEST(VogueBench, UnshadedIsBitExact) {
  const Volume vol = make_marschner_lobb(16);
  RenderParams p = scene(GradientMode::kFast);
  p.shading = false;
  expect_exact(vol, p);
}

TEST(VogueBench, EarlyRayTerminationIsBitExactAndSavesPoints) {
  const Volume vol = make_marschner_lobb(24);
  RenderParams p = scene(GradientMode::kFast, 16, 10, 5);
  p.tf = TransferFunction::preset("ml");
  p.tf.opacity = PiecewiseLinear({{0, 0}, {0.3, 0.9}, {1, 1}}, "opacity");
  p.ert_threshold = 0.9;
  const auto r = expect_exact(vol, p);
  EXPECT_GT(r.stats.comet.early_terminated, 0u);
  EXPECT_GT(r.stats.asq.points_skipped, 0u);
}

TEST(VogueBench, RealDatasetNeghipIsBitExact) {
  Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  RenderParams p = scene(GradientMode::kCentral4, 24, 35, 25);
  p.tf = TransferFunction::preset("ramp");
  expect_exact(vol, p);
}

TEST(VogueBench, NaiveMappingIsBitExactButHasBankConflicts) {
  const Volume vol = make_marschner_lobb(16);
  const RenderParams p = scene(GradientMode::kFast);
  VogueOptions o;
  o.mapping = rtl::vogue::BankMapping::kNaive;
  const auto r = expect_exact(vol, p, o);
  EXPECT_GT(r.stats.volumem.total_conflicts(), 0u);
  EXPECT_GT(r.stats.asq.memory_stall_cycles, 0u);
  EXPECT_GT(r.stats.volumem.conflict_cycles, r.stats.asq.points);  // more than one extra clock per point
}

TEST(VogueBench, NonCubicVolumeAndSpacingIsBitExact) {
  Volume vol = make_marschner_lobb(16);
  // A 16 x 12 x 9 crop with anisotropic spacing (odd dims: the banks' half-sizes round up).
  Volume c;
  c.dims = {16, 12, 9};
  c.spacing = {1.0, 1.25, 1.6};
  c.data.resize(c.voxel_count());
  for (int z = 0; z < 9; ++z)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) c.data[c.index(x, y, z)] = vol.at(x, y, z);
  expect_exact(c, scene(GradientMode::kStencil7, 16, 70, -30));
}

TEST(VogueBench, CapacitySmallerThanTheVolumeIsRejectedWithOneLine) {
  const Volume vol = make_marschner_lobb(32);
  VogueOptions o;
  o.capacity_bytes = 32 * 32 * 32;  // one byte per voxel, the voxels need two
  try {
    run_vogue_rtl(vol, scene(GradientMode::kFast), o);
    FAIL() << "accepted a volume larger than VoluMem";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitUsage);
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_NE(m.find("capacity 32768 bytes"), std::string::npos) << m;
  }
}

TEST(VogueBench, VcdHoldsEverySignalOfTheGtkwaveSaveFile) {
  const std::string stem = std::string(VRW_BINARY_DIR) + "/test_vogue_wave_" + std::to_string(::getpid());
  VogueOptions o;
  o.vcd = stem;
  const auto r = run_vogue_rtl(make_marschner_lobb(16), scene(GradientMode::kFast, 8), o);
  ASSERT_EQ(r.run.vcd, stem + ".vcd");
  const vrw::bench::VcdContents vcd = vrw::bench::read_vcd(r.run.vcd);
  EXPECT_GT(vcd.time_steps, r.stats.frame_cycles);  // every clock edge of the frame recorded
  const auto saved = vrw::bench::gtkw_signals(std::string(VRW_SOURCE_DIR) + "/models/vogue/waveforms/vogue.gtkw");
  for (const auto& line : saved)
    EXPECT_TRUE(vcd.variables.count(line)) << "the save file names " << line << ", which the VCD does not hold";
  EXPECT_GT(saved.size(), 40u);
  std::remove(r.run.vcd.c_str());
}
