// Bench tests: scenes run through the pin-level Cube-3 model (volume, LUTs and
// view loaded over TLM, base plane read back over TLM, host warp) and compared
// with the golden hybrid caster in bit-accurate mode: bit-exact, base plane
// and final image. Each TEST elaborates once, in its own ctest process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "models/cube3/testbench/bench.h"
#include "models/cube3/tests/perspective_scenes.h"  // regular_volume, halved
#include "reference/generators.h"
#include "reference/volume_io.h"
#include "testbench/common/vcd_check.h"

using namespace vrw;
using namespace vrw::bench;
using namespace vrw::bench::cube3;

namespace {

HybridParams scene(double az, double el, Projection proj, const std::string& tf = "ml", int size = 48) {
  HybridParams p;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  p.render.view.width = size;
  p.render.view.height = size;
  p.render.tf = TransferFunction::preset(tf);
  p.render.projection = proj;
  p.render.bit_accurate = true;
  p.render.threads = 1;
  return p;
}

void expect_bit_exact(const Volume& vol, const HybridParams& p, Cube3Options opt = {}) {
  const Cube3RtlResult r = run_cube3_rtl(vol, p, opt);
  const GoldenCheck c = check_against_golden(vol, p, r);
  ASSERT_EQ(c.images.size(), 2u);
  for (const auto& im : c.images) EXPECT_TRUE(im.exact()) << im.summary();
  EXPECT_TRUE(c.exact());
  // The frame is not trivially empty, and the model's own statistics are sane.
  int64_t sum = 0;
  for (int64_t v : r.base) sum += v;
  EXPECT_GT(sum, 0) << "empty base plane";
  EXPECT_EQ(r.stats.pixels, uint64_t(r.setup.geometry.width()) * uint64_t(r.setup.geometry.height()));
  EXPECT_EQ(r.stats.cfb_conflicts[0] + r.stats.cfb_conflicts[1] + r.stats.cfb_conflicts[2], 0u);
  EXPECT_EQ(r.stats.ray_buffer_conflicts, 0u);
  EXPECT_GT(r.stats.bus_utilisation, 0.0);
  EXPECT_LE(r.stats.bus_utilisation, 1.0);
}

}  // namespace

TEST(Cube3Bench, MarschnerLobb16CompositeOblique) {
  expect_bit_exact(make_marschner_lobb(16), scene(30, 20, Projection::kComposite));
}

TEST(Cube3Bench, MarschnerLobb32AllSchemesFlippedViews) {
  const Volume vol = make_marschner_lobb(32);
  // One elaboration per process: the schemes go through one machine each in
  // the other tests; here MIP on a view with every traversal axis flipped.
  expect_bit_exact(vol, scene(-100, -50, Projection::kMip));
}

TEST(Cube3Bench, MarschnerLobb32FirstOpaqueMajorAxisX) {
  expect_bit_exact(make_marschner_lobb(32), scene(62, 15, Projection::kFirstOpaque));
}

TEST(Cube3Bench, MarschnerLobb32LastOpaqueMajorAxisY) {
  expect_bit_exact(make_marschner_lobb(32), scene(200, 70, Projection::kLastOpaque));
}

TEST(Cube3Bench, MarschnerLobb32WeightedSum45Degrees) {
  expect_bit_exact(make_marschner_lobb(32), scene(45, 0, Projection::kWeightedSum));
}

TEST(Cube3Bench, MarschnerLobb64CompositeOblique) {
  expect_bit_exact(make_marschner_lobb(64), scene(25, 35, Projection::kComposite, "ml", 96));
}

namespace {
Volume neghip() { return regular_volume("neghip_64x64x64_uint8.nhdr"); }
// headsq (64x64x93) cropped to 64x48x40: a non-cubic volume for a 64^3 CFB (padding at the high end).
Volume headsq_crop() {
  const Volume full = regular_volume("headsq_64x64x93_int16le.nhdr");
  Volume v = full;
  v.dims = {64, 48, 40};
  v.data.assign(v.voxel_count(), 0);
  for (int z = 0; z < 40; ++z)
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) v.data[v.index(x, y, z)] = full.at(x, y, z + 30);
  return v;
}
}  // namespace

TEST(Cube3Bench, RealDatasetNeghip64Composite) {
  expect_bit_exact(neghip(), scene(35, 25, Projection::kComposite, "ramp", 96));
}

TEST(Cube3Bench, RealDatasetNeghipResampledTo32Shaded) {
  expect_bit_exact(halved(neghip()), scene(-30, 40, Projection::kComposite, "ramp"));
}

TEST(Cube3Bench, RealDatasetNeghip16Unshaded) {
  HybridParams p = scene(10, -20, Projection::kComposite, "ramp");
  p.render.shading = false;
  expect_bit_exact(halved(halved(neghip())), p);
}

TEST(Cube3Bench, NonCubicVolumeIsZeroPaddedInTheCfb) {
  // headsq is 64x64x93: crop to 64x48x40 and render in a 64^3 CFB (padding at the high end).
  const Volume v = headsq_crop();
  Cube3Options o;
  o.n = 64;
  expect_bit_exact(v, scene(160, 30, Projection::kComposite, "ct", 64), o);
}

TEST(Cube3Bench, NaiveMappingSameImageButConflictsAndSlower) {
  const Volume vol = make_marschner_lobb(16);
  const HybridParams p = scene(30, 20, Projection::kComposite);
  Cube3Options o;
  o.mapping = vrw::rtl::cube3::CfbMapping::kNaive;
  o.bus_width = 16;  // a beam per clock, so the CFB's serialised accesses show in the frame time
  o.with_timing_model = true;
  const Cube3RtlResult r = run_cube3_rtl(vol, p, o);
  EXPECT_TRUE(check_against_golden(vol, p, r).exact());
  EXPECT_GT(r.stats.cfb_conflicts[0], 0u);  // beams along x, all in one module (slice z)
  EXPECT_EQ(r.stats.cfb_conflicts[2], 0u);
  // n^2 beams of n voxels, each n-1 conflicts: the frame needs at least n^3 cycles.
  EXPECT_GE(r.stats.frame_cycles, uint64_t(16 * 16 * 16));
  ASSERT_TRUE(r.have_timing);
  EXPECT_EQ(r.timing.cfb_conflicts[0], r.stats.cfb_conflicts[0]);
  EXPECT_NEAR(double(r.timing.frame_cycles) / double(r.stats.frame_cycles), 1.0, 0.01);
}

TEST(Cube3Bench, WideBusIsPipelineBoundAndStillExact) {
  const Volume vol = make_marschner_lobb(32);
  Cube3Options o;
  o.bus_width = 32;  // a whole beam per cycle: the TRILIN side becomes the bottleneck
  o.with_timing_model = true;
  const HybridParams p = scene(40, 30, Projection::kComposite);
  const Cube3RtlResult r = run_cube3_rtl(vol, p, o);
  EXPECT_TRUE(check_against_golden(vol, p, r).exact());
  EXPECT_LT(r.stats.bus_utilisation, 0.5);
  // The TRILIN side reads R + 1 columns per PRP pair while the bus delivers a PRP in n cycles: the
  // bus runs ahead until the ray-buffer ring is full and then waits for credit.
  EXPECT_GT(r.stats.bus_credit_stalls, uint64_t(r.stats.bus_busy_cycles));
  EXPECT_GT(r.stats.frame_cycles, 2 * r.stats.bus_busy_cycles);
  EXPECT_NEAR(double(r.timing.frame_cycles) / double(r.stats.frame_cycles), 1.0, 0.01);
}

TEST(Cube3Bench, VolumeLargerThanTheCfbIsAClearError) {
  Cube3Options o;
  o.n = 16;
  try {
    run_cube3_rtl(make_marschner_lobb(32), scene(0, 0, Projection::kComposite), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("larger than the CFB"), std::string::npos) << e.what();
  }
}

TEST(Cube3Bench, VcdHoldsEverySignalOfTheGtkwaveSaveFile) {
  // The save file names the bus, CFB module 0, TRILIN lane 0 and the RPC root;
  // every one of its signals must be in the VCD the bench writes.
  const std::string vcd = std::string(VRW_BINARY_DIR) + "/test_cube3_wave_" + std::to_string(::getpid());
  Cube3Options o;
  o.vcd = vcd;
  const Volume vol = make_marschner_lobb(16);
  const Cube3RtlResult r = run_cube3_rtl(vol, scene(30, 20, Projection::kComposite), o);
  ASSERT_EQ(r.vcd_path, vcd + ".vcd");
  const VcdContents vcd_in = read_vcd(r.vcd_path);
  EXPECT_GT(vcd_in.time_steps, r.stats.frame_cycles);  // every clock edge recorded
  const auto saved = gtkw_signals(std::string(VRW_SOURCE_DIR) + "/models/cube3/waveforms/cube3.gtkw");
  for (const auto& line : saved)
    EXPECT_TRUE(vcd_in.variables.count(line)) << "save file names " << line << ", which the VCD does not hold";
  EXPECT_GT(saved.size(), 30u);
  std::remove(r.vcd_path.c_str());
}

TEST(Cube3Bench, DataFetchRegionGivesTheSameImageInFewerCycles) {
  // The padded headsq crop of NonCubicVolumeIsZeroPaddedInTheCfb (whole-CFB fetch, the default)
  // with --fetch data: bit-exact too, fewer beams than the CFB's n^2.
  const Volume v = headsq_crop();
  Cube3Options o;
  o.n = 64;
  o.fetch = vrw::rtl::cube3::FetchRegion::kData;
  const HybridParams p = scene(160, 30, Projection::kComposite, "ct", 64);
  const Cube3RtlResult r = run_cube3_rtl(v, p, o);
  EXPECT_TRUE(check_against_golden(v, p, r).exact());
  EXPECT_LT(r.stats.beams, 48u * 40u + 1);
  EXPECT_LT(r.stats.frame_cycles, 16u * 64u * 64u * 6 / 10);
}

TEST(Cube3Bench, GouraudShadingIsBitExactWithTheGoldensGouraud) {
  // The golden's Gouraud lights the slice-plane samples and interpolates between slices; with
  // one sample per slice (Cube-3's TRILINs) that is every sample, so it equals its Phong.
  const Volume vol = halved(neghip());
  HybridParams p = scene(-30, 40, Projection::kComposite, "ramp");
  p.shading_model = HybridShading::kGouraud;
  expect_bit_exact(vol, p);
  HybridParams phong = p;
  phong.shading_model = HybridShading::kPhong;
  EXPECT_EQ(render_hybrid(vol, p).base_fixed.rgba, render_hybrid(vol, phong).base_fixed.rgba);
}

// The 10- and 12-sample ABC gradient estimators of Table 4 (reference/hybrid/abc.h), bit-exact.
TEST(Cube3Bench, TenSampleAbcGradientMarschnerLobbFlippedView) {
  HybridParams p = scene(-100, -50, Projection::kComposite);
  p.abc_samples = 10;
  expect_bit_exact(make_marschner_lobb(32), p);
}

TEST(Cube3Bench, TwelveSampleAbcGradientNeghip) {
  HybridParams p = scene(35, 25, Projection::kComposite, "ramp", 64);
  p.abc_samples = 12;
  expect_bit_exact(halved(neghip()), p);
}
