// Perspective projection in the hybrid caster (templates.h: per-ray straight
// templates from the eye, per-ray sample length on the tau LUT, projective
// warp): convergence to the golden image-order caster in perspective, views
// along and off the axes including the base-plane changes, fetch-at-most-once,
// bit-accurate vs float, thread invariance, the integer steps as specified,
// and the parallel limit of a distant eye.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference/error.h"
#include "reference/generators.h"
#include "reference/hybrid/hybrid.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/volume_io.h"
#include "tests/hybrid/hybrid_test_views.h"

namespace vrw {
namespace {

HybridParams persp(const char* tf, double az, double el, int size = 96) {
  HybridParams p;
  p.render.tf = TransferFunction::preset(tf);
  p.render.view.width = p.render.view.height = size;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  p.render.view.perspective = true;  // distance 2 diagonals (camera.h default)
  return p;
}

// PSNR of the hybrid's final image against the image-order caster in
// perspective (view.perspective = true, same eye, TF, light, central sample length).
double psnr_in_perspective(const Volume& v, const HybridParams& p) {
  EXPECT_TRUE(p.render.view.perspective);
  return psnr_vs_image_order(v, p);
}

const Volume& neghip() {
  static const Volume v = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  return v;
}

// Convergence (metric: PSNR of the final image against image order, 128x128,
// 30/20 degrees, eye at 2 diagonals). Refining along the ray (S) and across it
// (B) raises PSNR by > 0.2 dB a level up to S=4, B=2, then it levels off
// (within 0.3 dB). Measured: ML 25.6, 27.2, 29.0, 29.4 dB; neghip 39.7, 40.8,
// 43.4, 43.2 dB. The ML floor is ~3 dB below the parallel one (32.1 dB); it
// is in the shading and closes as the eye recedes (measured from the opposite
// side, azimuth 210 elevation -20: unshaded S=8 B=4 36.7 dB perspective vs 37.6
// parallel; distance 4: 32.8, 10: 33.5, 1000: 33.7 dB against 33.8 parallel).
void expect_converges(const Volume& v, const char* tf, double final_min) {
  const int levels[][2] = {{1, 1}, {2, 1}, {4, 2}, {8, 4}};
  double prev = 0;
  for (int i = 0; i < 4; ++i) {
    HybridParams p = persp(tf, 30, 20, 128);
    p.slice_samples = levels[i][0];
    p.ray_oversample = levels[i][1];
    const double ps = psnr_in_perspective(v, p);
    std::printf("  %s S=%d B=%d: %.2f dB\n", v.name.c_str(), levels[i][0], levels[i][1], ps);
    if (i < 3)
      EXPECT_GT(ps, prev + 0.2) << "S=" << levels[i][0] << " B=" << levels[i][1];
    else
      EXPECT_GT(ps, prev - 0.3) << "S=" << levels[i][0] << " B=" << levels[i][1];
    prev = ps;
  }
  EXPECT_GT(prev, final_min);
}

TEST(HybridPerspective, ConvergesToImageOrderOnMarschnerLobb) { expect_converges(make_marschner_lobb(64), "ml", 29.0); }

TEST(HybridPerspective, ConvergesToImageOrderOnRealData) { expect_converges(neghip(), "ramp", 42.5); }

// Views along and off the axes, both sides of the 45-degree base-plane
// changes. Bound 36 dB at S=2 (measured 38.0 .. 42.9 dB at 128x128; here 96x96).
TEST(HybridPerspective, ViewsAlongAndOffTheAxesIncluding45Degrees) {
  expect_views_match_image_order(
      neghip(),
      {{0, 0},
       {30, 0},
       {44.9, 0},
       {45.1, 0},
       {90, 0},
       {135, 30},
       {180, 0},
       {225, -45},
       {270, 10},
       {0, 90},
       {10, 44.9},
       {10, 45.1},
       {-60, -70},
       {45, 35.26}},
      [](double az, double el) { return persp("ramp", az, el); }, 36.0, true);
}

TEST(HybridPerspective, EveryVoxelFetchedAtMostOncePerProjection) {
  const Volume v = make_marschner_lobb(24);
  for (const auto& [az, el, B, S, threads, dist] :
       std::vector<std::tuple<double, double, int, int, int, double>>{{0, 0, 1, 1, 1, 2.0},
                                                                      {30, 20, 1, 1, 2, 2.0},
                                                                      {45, 45, 1, 2, 3, 0.9},
                                                                      {120, -35, 2, 1, 2, 2.0},
                                                                      {200, 70, 4, 3, 1, 1.2},
                                                                      {10, 5, 1, 1, 2, 0.6}}) {
    HybridParams p = persp("ml", az, el, 32);
    p.render.view.distance = dist;
    p.ray_oversample = B;
    p.slice_samples = S;
    p.render.threads = threads;
    p.count_voxel_fetches = true;
    long long fetched[2] = {0, 0};
    for (bool fixed : {false, true}) {
      p.render.bit_accurate = fixed;
      const HybridResult r = render_hybrid(v, p);
      ASSERT_TRUE(r.geometry.perspective);
      EXPECT_EQ(r.stats.max_fetches_per_voxel, 1) << az << " " << el;
      EXPECT_EQ(r.stats.voxels_fetched, r.stats.beams_fetched * r.geometry.n[0]);
      EXPECT_EQ(r.stats.voxels_fetched + r.stats.voxels_never_fetched, (long long)v.voxel_count());
      fetched[fixed] = r.stats.beams_fetched;
    }
    EXPECT_EQ(fetched[0], fetched[1]);  // same geometry, same beams
  }
  // A close eye spreads the rays more than 2 voxels apart in the back slices
  // at one ray per voxel: rows are skipped there (fetched at most once, not
  // exactly once); refining the rays (B = 4) fetches them all again.
  HybridParams p = persp("ml", 10, 5, 32);
  p.render.view.distance = 0.6;
  p.count_voxel_fetches = true;
  EXPECT_GT(render_hybrid(v, p).stats.voxels_never_fetched, 0);
  p.ray_oversample = 4;
  const HybridResult r4 = render_hybrid(v, p);
  EXPECT_EQ(r4.stats.voxels_never_fetched, 0);
  EXPECT_EQ(r4.stats.max_fetches_per_voxel, 1);
}

// Bit-accurate vs float (default widths): measured 54.8 .. 61.7 dB final and
// 48.6 .. 57.4 dB base plane on ML at 128x128, 65.8 .. 71.9 dB on neghip. Bounds 45 dB.
// At azimuth 120 some rays have negative u-slopes; when the float path found
// a ray's samples in the data box by bisection (slopes assumed >= 0) it lost
// samples there: 28.9 dB against the bit-accurate path, now 52.3 dB.
TEST(HybridPerspective, BitAccurateCloseToFloat) {
  const Volume v = make_marschner_lobb(48);
  for (const auto& [az, el, S, B] :
       std::vector<std::tuple<double, double, int, int>>{{30, 20, 2, 1}, {135, -40, 1, 2}, {120, 0, 1, 1}}) {
    HybridParams p = persp("ml", az, el);
    p.slice_samples = S;
    p.ray_oversample = B;
    const HybridResult f = render_hybrid(v, p);
    p.render.bit_accurate = true;
    const HybridResult d = render_hybrid(v, p);
    const double full = compare_images(d.image, f.image).psnr;
    EXPECT_GT(full, 45.0) << az;
    EXPECT_GT(compare_images(d.base, f.base).psnr, 45.0) << az;
    p.fixed.weight_bits = 2;  // coarse TRILIN weights must cost PSNR
    EXPECT_LT(compare_images(render_hybrid(v, p).image, f.image).psnr, full - 6.0);
    // The final image is the integer projective warp of the integer base image.
    const BaseImageFixed w = warp_fixed_projective(d.base_fixed, d.geometry.warp_h, 96, 96, 16, 8, 1);
    EXPECT_EQ(w.rgba, d.image_fixed.rgba);
  }
}

TEST(HybridPerspective, BitIdenticalForOneAndTwoThreads) {
  const Volume v = make_marschner_lobb(40);
  for (bool fixed : {false, true}) {
    HybridParams p = persp("ml", 33, 21, 80);
    p.render.bit_accurate = fixed;
    p.slice_samples = 2;
    p.render.threads = 1;
    const HybridResult a = render_hybrid(v, p);
    for (int t : {2, 3}) {
      p.render.threads = t;
      const HybridResult b = render_hybrid(v, p);
      EXPECT_EQ(a.image.rgba, b.image.rgba) << t;
      EXPECT_EQ(a.base.rgba, b.base.rgba) << t;
      EXPECT_EQ(a.image_fixed.rgba, b.image_fixed.rgba) << t;
      EXPECT_EQ(a.stats.beams_fetched, b.stats.beams_fetched);
      EXPECT_EQ(a.stats.render.samples, b.stats.render.samples);
    }
  }
}

// The integer steps of templates.h as written there.
TEST(HybridPerspective, IntegerTemplatesAsSpecified) {
  const Volume v = make_sphere(32, 10);
  for (int B : {1, 4}) {
    ViewParams view;
    view.azimuth = 25;
    view.elevation = -15;
    view.perspective = true;
    const HybridGeometry g = make_hybrid_geometry(v, Camera(v, view), B, 2, 16);
    ASSERT_TRUE(g.perspective);
    EXPECT_GT(g.KAP, 0);
    const int sh = HybridGeometry::kSpreadExtraBits + (B == 4 ? 2 : 0);
    const int64_t unit = (int64_t(1) << 16) / B;
    for (int a = g.a_min - 3; a <= g.a_max + 3; ++a) {
      const int64_t d = g.ray_DU(a);
      EXPECT_EQ(d, g.DU0 + int64_t(std::floor(double(a) * double(g.KAP) / std::ldexp(1.0, sh)))) << a;
      // Float and fixed slopes describe the same ray (to the template's resolution).
      EXPECT_NEAR(double(d) / 65536.0, g.ray_du(a), 1e-4);
      // Rows are monotone: W(b+1, t) > W(b, t) in every slice (the fetch-once argument).
      for (int t = 0; t < g.n[2]; t += 7)
        EXPECT_GT((a + 1) * unit + t * g.ray_DW(a + 1), a * unit + t * g.ray_DW(a)) << a << " " << t;
    }
    // Ray (a, b) passes through the eye: u(t_eye) = eye_u at t = eye_m.
    const int a = g.a_min + 5;
    EXPECT_NEAR(double(a) / B + g.ray_du(a) * g.eye[2], g.eye[0], 1e-9);
  }
  // Parallel views keep the parallel slopes.
  ViewParams par;
  par.azimuth = 25;
  const HybridGeometry q = make_hybrid_geometry(v, Camera(v, par), 1, 1, 16);
  EXPECT_FALSE(q.perspective);
  EXPECT_EQ(q.ray_DU(-7), q.DU);
  EXPECT_EQ(q.ray_DW(13), q.DW);
}

// A distant eye tends to the parallel image (camera.h fits D/zoom at the centre
// for both): PSNR perspective vs parallel hybrid rises with the distance.
// Measured (96x96, S=2): 22.7, 32.4, 36.1, 50.8 dB at 2, 10, 100, 1000 diagonals.
TEST(HybridPerspective, DistantEyeTendsToParallel) {
  const Volume v = make_marschner_lobb(48);
  HybridParams q = persp("ml", 30, 20);
  q.slice_samples = 2;
  q.render.view.perspective = false;
  const Image par = render_hybrid(v, q).image;
  double prev = 0;
  for (double d : {2.0, 10.0, 100.0, 1000.0}) {
    HybridParams p = q;
    p.render.view.perspective = true;
    p.render.view.distance = d;
    const double ps = compare_images(render_hybrid(v, p).image, par).psnr;
    EXPECT_GT(ps, prev + 2.0) << d;
    prev = ps;
  }
  EXPECT_GT(prev, 45.0);
}

// Every projection scheme in perspective (S=4, B=2, 128x128; measured composite
// 44.0, MIP 45.9, first opaque 33.4, last opaque 34.5, weighted sum 76.1 dB).
TEST(HybridPerspective, EveryProjectionSchemeMatchesImageOrder) {
  expect_every_scheme_matches_image_order(neghip(), persp("ramp", 25, 15), {40, 40, 28, 28, 55});
}

TEST(HybridPerspective, RejectsViewsOneBasePlaneCannotHold) {
  const Volume v = make_sphere(16, 5);
  // Eye at 0.55 diagonals, looking 44 degrees off two axes: corner rays run
  // parallel to the base plane.
  HybridParams p = persp("ramp", 44, 30, 32);
  p.render.view.distance = 0.55;
  EXPECT_THROW(render_hybrid(v, p), Error);
}

}  // namespace
}  // namespace vrw
