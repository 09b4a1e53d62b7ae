// 4D (Section 5: "real-time 4D visualization of dynamically changing datasets"): a time series
// of volumes streamed into the CFB over the host link between frames, one machine, one
// elaboration; every frame bit-exact against the golden hybrid, and the stats give the host-link
// time per volume against the frame time.
#include <gtest/gtest.h>

#include "models/cube3/testbench/bench.h"
#include "models/cube3/tests/scenes.h"
#include "reference/error.h"
#include "reference/generators.h"

using namespace vrw;
using namespace vrw::bench::cube3;

TEST(Cube3FourD, GrowingSphereSeriesEveryFrameBitExact) {
  // A sphere that grows from frame to frame, then Marschner-Lobb: each frame's image is its own.
  std::vector<Volume> vols = {make_sphere(32, 5), make_sphere(32, 9), make_sphere(32, 13), make_marschner_lobb(32)};
  const HybridParams p = view(30, 20);
  const Cube3SequenceResult s = run_cube3_rtl_sequence(vols, p, {});
  ASSERT_EQ(s.frames.size(), vols.size());
  for (size_t k = 0; k < vols.size(); ++k) {
    const vrw::bench::GoldenCheck c = check_against_golden(vols[k], p, s.frames[k]);
    for (const auto& im : c.images) EXPECT_TRUE(im.exact()) << "frame " << k << ": " << im.summary();
    if (k > 0) {
      EXPECT_NE(s.frames[k].image, s.frames[k - 1].image) << "frame " << k << " shows the previous volume";
    }
    // Same size, same view: the bus-bound frame takes the same cycles, the load the same link time.
    EXPECT_EQ(s.frames[k].stats.frame_cycles, s.frames[0].stats.frame_cycles);
    EXPECT_NEAR(s.frames[k].load_seconds_modelled, s.frames[0].load_seconds_modelled, 1e-12);
    EXPECT_GT(s.frames[k].load_seconds_modelled, 0.0);
  }
  const auto& seq = s.run.details["sequence"];
  EXPECT_EQ(seq["frames"].size(), vols.size());
  EXPECT_EQ(seq["bound_by"], s.host_load_seconds > s.frame_seconds ? "host link" : "machine");
  EXPECT_NEAR(s.rate_hz, 1.0 / (s.host_load_seconds + s.frame_seconds), 1e-9);
  EXPECT_EQ(s.run.images.size(), 2 * vols.size());
}

TEST(Cube3FourD, VolumesOfDifferentSizeAreRefused) {
  try {
    run_cube3_rtl_sequence({make_sphere(32, 5), make_sphere(16, 5)}, view(0, 0), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("must have the first one's dims (32x32x32)"), std::string::npos) << e.what();
  }
}
