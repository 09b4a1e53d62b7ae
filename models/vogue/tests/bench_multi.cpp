// Several VOGUE units (tlm/multi_unit.h): the 8- and 64-unit images equal the one-unit image
// bit for bit (the one-unit TLM model runs in a child process: one elaboration per process),
// rays really cross units (hand-offs over the bus / the ring), with one unit the multi-unit
// model has the unit model's cycles, and invalid unit / interconnect parameters are one line.
#include <gtest/gtest.h>

#include "models/vogue/testbench/multi_bench.h"
#include "reference/generators.h"
#include "reference/volume_io.h"
#include "testbench/common/child_process.h"

using namespace vrw;
using namespace vrw::bench::vogue;
using tlmc::vogue::Interconnect;
using tlmc::vogue::MultiUnitParams;

namespace {

RenderParams scene(GradientMode mode, double az, double el, int size = 24) {
  RenderParams p;
  p.view.azimuth = az, p.view.elevation = el;
  p.view.width = p.view.height = size;
  p.tf = TransferFunction::preset("ml");
  p.gradient = mode;
  p.bit_accurate = true;
  p.threads = 1;
  return p;
}

MultiUnitParams units(int n) {
  MultiUnitParams mp;
  mp.units = n;
  mp.interconnect = n == 64 ? Interconnect::kRing : Interconnect::kBus;
  mp.link_mbps = n == 64 ? 41 : 164;
  return mp;
}

// The one-unit TLM model's frame buffer and cycles, in a child process.
nlohmann::json one_unit(const Volume& vol, const RenderParams& p) {
  return vrw::bench::run_in_child("one unit", [&] {
    const VogueTlmResult r = run_vogue_tlm(vol, p, VogueOptions{});
    return nlohmann::json{{"pixels", r.pixels}, {"cycles", r.stats.frame_cycles}};
  });
}

void expect_equal_to_one_unit(const Volume& vol, const RenderParams& p, int n) {
  const nlohmann::json one = one_unit(vol, p);
  const VogueMultiResult r = run_vogue_multi(vol, p, VogueOptions{}, units(n));
  const auto px1 = one["pixels"].get<std::vector<int64_t>>();
  EXPECT_TRUE(r.pixels == px1) << n << " units: the image differs from the one-unit image";
  const vrw::bench::ImageCheck c =
      vrw::bench::compare_integer_images("image", r.pixels, px1, p.view.width, p.view.height, 4, 65536);
  EXPECT_TRUE(c.exact()) << "first difference at (" << c.first_x << ", " << c.first_y << ")";
  // The rays really went through several units, and the units ran side by side.
  EXPECT_GT(r.stats.handoffs, 0u);
  EXPECT_GT(r.stats.segments, r.stats.rays);
  size_t busy = 0;
  for (uint64_t q : r.stats.unit_points) busy += q > 0;
  EXPECT_GE(busy, size_t(n) / 2) << "most units hold part of the image";
  EXPECT_LT(r.stats.frame_cycles, one["cycles"].get<uint64_t>()) << "several units are faster than one";
  uint64_t bytes = 0;
  for (const auto& l : r.stats.links) bytes += l.bytes;
  EXPECT_EQ(bytes, r.stats.hops * tlmc::vogue::kHandOffBytes);
  testing::Test::RecordProperty("frame_cycles", std::to_string(r.stats.frame_cycles));
  testing::Test::RecordProperty("one_unit_cycles", std::to_string(one["cycles"].get<uint64_t>()));
}

}  // namespace

TEST(VogueMulti, EightUnitsFastEqualOneUnitBitForBit) {
  expect_equal_to_one_unit(make_marschner_lobb(32), scene(GradientMode::kFast, 30, 20), 8);
}

TEST(VogueMulti, EightUnitsCentral4PerspectiveEarlyTerminationEqualOneUnit) {
  RenderParams p = scene(GradientMode::kCentral4, 50, -30);
  p.view.perspective = true;
  p.tf.opacity = PiecewiseLinear({{0, 0}, {0.3, 0.9}, {1, 1}}, "opacity");
  p.ert_threshold = 0.9;
  expect_equal_to_one_unit(make_marschner_lobb(32), p, 8);
}

TEST(VogueMulti, SixtyFourUnitsFastEqualOneUnitBitForBit) {
  expect_equal_to_one_unit(make_marschner_lobb(32), scene(GradientMode::kFast, 35, 25), 64);
}

TEST(VogueMulti, SixtyFourUnitsCentral4EqualOneUnitBitForBit) {
  expect_equal_to_one_unit(make_marschner_lobb(32), scene(GradientMode::kCentral4, 120, 40), 64);
}

TEST(VogueMulti, SixtyFourUnitsStencil7MipOnNeghipEqualOneUnit) {
  const Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  RenderParams p = scene(GradientMode::kStencil7, 24, 35, 20);
  p.tf = TransferFunction::preset("ramp");
  p.projection = Projection::kMip;
  expect_equal_to_one_unit(vol, p, 64);
}

TEST(VogueMulti, OneUnitMultiModelHasTheUnitModelCycles) {
  const Volume vol = make_marschner_lobb(24);
  const RenderParams p = scene(GradientMode::kCentral4, 30, 20);
  const nlohmann::json one = one_unit(vol, p);
  MultiUnitParams mp = units(8);
  mp.units = 1;
  const VogueMultiResult r = run_vogue_multi(vol, p, VogueOptions{}, mp);
  EXPECT_EQ(r.stats.frame_cycles, one["cycles"].get<uint64_t>());
  EXPECT_TRUE(r.pixels == one["pixels"].get<std::vector<int64_t>>());
  EXPECT_EQ(r.stats.handoffs, 0u);
}

TEST(VogueMulti, InvalidUnitsAndInterconnectAreOneLine) {
  auto rejects = [](MultiUnitParams mp, const std::string& what) {
    try {
      mp.validate("vogue");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), kExitUsage);
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos);
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  MultiUnitParams mp = units(8);
  mp.units = 27;
  rejects(mp, "units 27 must be 1, 8");
  mp = units(64);
  mp.interconnect = Interconnect::kBus;
  rejects(mp, "bus serves up to 8 units");
  mp = units(8);
  mp.interconnect = Interconnect::kRing;
  rejects(mp, "is 4x4x4 (64 units)");
  mp = units(64);
  mp.link_mbps = 0;
  rejects(mp, "bandwidth");
  EXPECT_THROW(tlmc::vogue::interconnect_from_string("mesh"), Error);
}
