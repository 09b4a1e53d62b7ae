// Bench tests: whole frames through the pin-level VIRIM modules (host over TLM, geometry
// unit, bus, FIFOs, DSPs, master CPU), bit-exact against the golden object-order caster's
// bit-accurate path at small sizes; fault injection showing the check is not circular.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "models/virim/testbench/bench.h"
#include "models/virim/tests/views.h"
#include "reference/generators.h"
#include "reference/volume_io.h"
#include "testbench/common/vcd_check.h"

using namespace vrw;
using namespace vrw::bench::virim;

using vrw::virim_tests::view;

namespace {

void expect_exact(const bench::ModelRun& r) {
  ASSERT_TRUE(r.golden.has_value());
  EXPECT_TRUE(r.golden->exact()) << r.golden->summary();
  EXPECT_GT(r.frame.frame_cycles, 0u);
  // Something was drawn (a blank frame would match a blank golden trivially).
  double sum = 0;
  for (float v : r.images[0].image.rgba) sum += v;
  EXPECT_GT(sum, 1.0);
}

VirimOptions checked(int modules = 1) {
  VirimOptions o;
  o.check = true;
  o.modules = modules;
  return o;
}

}  // namespace

TEST(VirimBench, MarschnerLobb16TrilinearHeidelbergBitExact) {
  const auto r = run_virim(make_marschner_lobb(16), view(20, 18, 30, 20), checked());
  expect_exact(r);
  EXPECT_TRUE(r.details["window"]["boxed"].get<bool>());
  // The DSPs took every element the geometry unit produced.
  const auto& w = r.details["window"];
  EXPECT_EQ(r.blocks["dsps"]["elements"].get<long long>(),
            w["width"].get<long long>() * w["planes"].get<long long>() * (w["slices"].get<long long>() + 2));
}

TEST(VirimBench, MarschnerLobb24SincPhongOffAxisBitExact) {
  auto p = view(24, 20, -130, 55, 0.7);
  p.filter = oo::ResampleFilter::kSinc;
  p.shading = oo::ShadingModel::kPhong;
  expect_exact(run_virim(make_marschner_lobb(24), p, checked()));
}

TEST(VirimBench, PerspectiveLightFromTheRightCentresCubeBitExact) {
  auto p = view(22, 22, 75, -30, 0.8);
  p.cube = oo::DataCube::kCentres;
  p.view.perspective = true;
  p.view.distance = 2.0;
  p.light_from_left = false;
  expect_exact(run_virim(make_marschner_lobb(20), p, checked()));
}

TEST(VirimBench, NeghipRealDataThreeModulesSmallFifosBitExact) {
  const Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  auto p = view(24, 24, 40, 25, 2.0);
  p.tf = TransferFunction::preset("ramp");
  VirimOptions o = checked(3);
  o.hw.fifo_depth = 2;
  o.hw.dsp.dsps = 5;
  const auto r = run_virim(vol, p, o);
  expect_exact(r);
  // With two-word FIFOs and 15-cycle DSPs the FIFOs fill and hold up the bus.
  EXPECT_GT(r.blocks["bus"]["full_stall_cycles"].get<long long>(), 0);
}

TEST(VirimBench, VisibleOutsideUsesTheWholeGridBitExact) {
  // A density LUT that lifts 0 to 0.3 makes the outside of the data cube visible (kCells reads
  // dlut[0] there), so the host hands the hardware the whole grid instead of the box.
  auto p = view(16, 14, 20, 10, 1.0);
  p.tf = TransferFunction::preset("ramp");
  p.density = PiecewiseLinear({{0.0, 0.3}, {1.0, 1.0}}, "density");
  const auto cells = run_virim(make_marschner_lobb(16), p, checked());
  expect_exact(cells);
  EXPECT_FALSE(cells.details["window"]["boxed"].get<bool>());
}

TEST(VirimBench, FaultInjectionAWrongWeightAddressChangesTheImage) {
  VirimOptions o = checked();
  o.hw.inject_weight_fault = 101;  // one location in 101 reads the weights of the neighbouring fraction
  const auto r = run_virim(make_marschner_lobb(16), view(20, 18, 30, 20), o);
  ASSERT_TRUE(r.golden.has_value());
  EXPECT_FALSE(r.golden->exact()) << "a wrong weight address must show in the check";
  EXPECT_GT(r.golden->images[0].differing, 0);
}

TEST(VirimBench, FaultInjectionALostBusWordStopsTheFrame) {
  VirimOptions o = checked();
  o.hw.inject_bus_drop = 997;  // the bus loses one word in 997: a DSP waits for it forever
  try {
    run_virim(make_marschner_lobb(16), view(20, 18, 30, 20), o);
    FAIL() << "a lost word must not go unnoticed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish"), std::string::npos) << e.what();
  }
}

TEST(VirimBench, VcdHoldsEverySignalOfTheGtkwaveSaveFile) {
  VirimOptions o;
  o.vcd = std::string(VRW_BINARY_DIR) + "/virim_test_waves";
  const auto r = run_virim(make_marschner_lobb(16), view(12, 12, 30, 20, 1.5), o);
  ASSERT_FALSE(r.vcd.empty());
  const bench::VcdContents vcd = bench::read_vcd(r.vcd);
  int signals = 0;
  for (const auto& line : bench::gtkw_signals(std::string(VRW_SOURCE_DIR) + "/models/virim/waveforms/virim.gtkw")) {
    const std::string base = line.substr(0, line.find('['));
    EXPECT_TRUE(vcd.bare.count(base)) << base << " is in the save file but not in the VCD";
    ++signals;
  }
  EXPECT_GT(signals, 20);
}
