// Bench tests: scenes run through the pin-level Cube-3 model (volume, LUTs and
// view loaded over TLM, base plane read back over TLM, host warp) and compared
// with the golden hybrid caster in bit-accurate mode: bit-exact, base plane
// and final image. Each TEST elaborates once, in its own ctest process.
#include <gtest/gtest.h>

#include "cube3_bench.h"
#include "generators.h"
#include "volume_io.h"

using namespace vrw;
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
  EXPECT_EQ(c.base_differing, 0) << "base plane: " << c.base_differing << " of " << c.base_pixels
                                 << " pixels differ, max " << c.base_max_diff;
  EXPECT_EQ(c.image_differing, 0) << "final image: " << c.image_differing << " of " << c.image_pixels
                                  << " pixels differ, max " << c.image_max_diff;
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
