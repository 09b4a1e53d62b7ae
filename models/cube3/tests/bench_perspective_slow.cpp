// Perspective on the full-size real datasets (label slow): bonsai 256^3 in a 256^3 CFB and
// neghip at a near eye with every traversal axis flipped, bit-exact against the golden hybrid,
// TLM cycles equal to the RTL's. One elaboration per TEST.
#include "models/cube3/tests/perspective_scenes.h"

using namespace vrw;
using namespace vrw::bench::cube3;

TEST(Cube3PerspectiveSlow, Bonsai256) {
  expect_perspective_exact(regular_volume("bonsai_256x256x256_uint8.nhdr"), perspective_view(30, 20, 1.5, "ct", 128));
}

TEST(Cube3PerspectiveSlow, NeghipNearEveryAxisFlipped) {
  expect_perspective_exact(regular_volume("neghip_64x64x64_uint8.nhdr"), perspective_view(-120, -40, 0.9, "ramp", 96));
}
