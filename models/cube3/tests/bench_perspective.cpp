// Perspective through the Cube-3 model, bit-exact against the golden hybrid (base plane and
// final image) on Marschner-Lobb, neghip and bonsai (resampled to 64^3; the full 256^3 is in
// bench_perspective_slow.cpp), every major axis and flipped traversal axes, eyes from near (0.9
// diagonals from the centre) to far (4), each scheme that changes per ray (weighted sum), the
// 12-sample gradient and both fetch regions; the TLM cycles equal the RTL's in every one.
// One elaboration per TEST.
#include "models/cube3/tests/perspective_scenes.h"
#include "reference/generators.h"

using namespace vrw;
using namespace vrw::bench::cube3;

TEST(Cube3Perspective, MarschnerLobbMajorZNearEye) {
  expect_perspective_exact(make_marschner_lobb(32), perspective_view(30, 20, 0.9));
}

TEST(Cube3Perspective, MarschnerLobbMajorXMiddleEye) {
  expect_perspective_exact(make_marschner_lobb(32), perspective_view(62, 15, 1.5));
}

TEST(Cube3Perspective, MarschnerLobbMajorYFarEye) {
  expect_perspective_exact(make_marschner_lobb(32), perspective_view(200, 70, 4));
}

TEST(Cube3Perspective, MarschnerLobbEveryAxisFlipped) {
  expect_perspective_exact(make_marschner_lobb(32), perspective_view(-100, -50, 1.2));
}

TEST(Cube3Perspective, MarschnerLobbWeightedSumPerRayScale) {
  HybridParams p = perspective_view(35, 25, 1.0);
  p.render.projection = Projection::kWeightedSum;
  expect_perspective_exact(make_marschner_lobb(32), p);
}

TEST(Cube3Perspective, NeghipNearEyeSkipsRowsAndStaysExact) {
  // Near the volume the bundle spreads by almost 2x over the depth: the deep slices skip rows,
  // so fewer beams than the data holds are fetched (data region), as the golden's BeamBuffer does.
  Cube3Options o;
  o.fetch = vrw::rtl::cube3::FetchRegion::kData;
  const Volume v = regular_volume("neghip_64x64x64_uint8.nhdr");
  const Cube3RtlResult r = expect_perspective_exact(v, perspective_view(35, 25, 0.9, "ramp", 64), o);
  EXPECT_LT(r.stats.beams, 64u * 64u);
  const HybridResult g = render_hybrid(v, perspective_view(35, 25, 0.9, "ramp", 64));
  EXPECT_EQ(int64_t(r.stats.beams), g.stats.beams_fetched);
}

TEST(Cube3Perspective, NeghipFarEyeWholeCfb) {
  const Cube3RtlResult r =
      expect_perspective_exact(regular_volume("neghip_64x64x64_uint8.nhdr"), perspective_view(150, -30, 4, "ramp", 64));
  EXPECT_EQ(r.stats.beams, 64u * 64u);  // fetch region cfb: every beam of the CFB
}

TEST(Cube3Perspective, BonsaiResampledTwelveSampleGradient) {
  HybridParams p = perspective_view(-60, 30, 1.3, "ct", 64);
  p.abc_samples = 12;
  expect_perspective_exact(halved(halved(regular_volume("bonsai_256x256x256_uint8.nhdr"))), p);
}
