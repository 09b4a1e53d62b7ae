// Base plane choice, Bresenham templates, discrete rays that share no voxel,
// and the CFB fetch-once property of the PRP beam buffers.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "reference/generators.h"
#include "reference/hybrid/hybrid.h"
#include "reference/hybrid/templates.h"

namespace vrw {
namespace {

HybridGeometry geometry_for(const Volume& v, double az, double el, int B = 1, int S = 1) {
  ViewParams view;
  view.azimuth = az;
  view.elevation = el;
  return make_hybrid_geometry(v, Camera(v, view), B, S, 16);
}

TEST(HybridTemplates, BresenhamEqualsFloorAndStepsByAtMostOne) {
  for (int64_t slope : {int64_t(0), int64_t(1), int64_t(12345), int64_t(32768), int64_t(65535), int64_t(65536)}) {
    const Template tp = bresenham_template(slope, 16, 300);
    for (int t = 0; t < 300; ++t) {
      EXPECT_EQ(tp.steps[size_t(t)], int((int64_t(t) * slope) >> 16)) << slope << " " << t;
      EXPECT_EQ(tp.frac[size_t(t)], (int64_t(t) * slope) & 65535);
      if (t > 0) {
        const int d = tp.steps[size_t(t)] - tp.steps[size_t(t) - 1];
        EXPECT_TRUE(d == 0 || d == 1);
      }
    }
  }
}

TEST(HybridTemplates, BasePlaneIsTheFaceMostPerpendicularToTheView) {
  const Volume v = make_sphere(32, 10);
  EXPECT_EQ(geometry_for(v, 0, 0).major(), 2);
  EXPECT_EQ(geometry_for(v, 30, 20).major(), 2);
  EXPECT_EQ(geometry_for(v, 44.9, 0).major(), 2);
  EXPECT_EQ(geometry_for(v, 45.1, 0).major(), 0);  // the base plane changes at 45 degrees
  EXPECT_EQ(geometry_for(v, 90, 0).major(), 0);
  EXPECT_EQ(geometry_for(v, 0, 60).major(), 1);
  EXPECT_EQ(geometry_for(v, 0, 44.9).major(), 2);
  EXPECT_EQ(geometry_for(v, 0, 45.1).major(), 1);
  // Looking along -z (azimuth 0): the major axis is flipped so rays still run front to
  // back; along +z (azimuth 180) it is not.
  const HybridGeometry front = geometry_for(v, 0, 0), back = geometry_for(v, 180, 0);
  EXPECT_EQ(front.major(), 2);
  EXPECT_TRUE(front.flip[2]);
  EXPECT_EQ(back.major(), 2);
  EXPECT_FALSE(back.flip[2]);
  // Slopes stay in [0, 1] whatever the view.
  for (double az = -180; az <= 180; az += 15)
    for (double el = -80; el <= 80; el += 20) {
      const HybridGeometry g = geometry_for(v, az, el);
      EXPECT_GE(g.du, 0);
      EXPECT_LE(g.du, 1 + 1e-12);
      EXPECT_GE(g.dw, 0);
      EXPECT_LE(g.dw, 1 + 1e-12);
    }
  // Anisotropic spacing: the choice is made in index space.
  Volume a = make_sphere(32, 10);
  a.spacing = {1, 1, 3};
  // az 30: world |fz| = 0.87 > |fx| = 0.5, but in index space |dz| = 0.29 < |dx| = 0.5.
  EXPECT_EQ(geometry_for(v, 30, 0).major(), 2);
  EXPECT_EQ(geometry_for(a, 30, 0).major(), 0);
}

TEST(HybridTemplates, NoVoxelBelongsToTwoDiscreteRays) {
  const Volume v = make_sphere(24, 8);
  for (double az : {0.0, 20.0, 45.0, 63.0, 135.0}) {
    const HybridGeometry g = geometry_for(v, az, 27);
    const Template tu = bresenham_template(g.DU, g.F, g.n[2]), tw = bresenham_template(g.DW, g.F, g.n[2]);
    std::map<std::array<int, 3>, int> owner;  // voxel (traversal) -> number of discrete rays through it
    for (int j = -g.n[2]; j < g.n[1]; ++j)
      for (int i = -g.n[2]; i < g.n[0]; ++i)
        for (int t = 0; t < g.n[2]; ++t) {
          const int x = i + tu.steps[size_t(t)], y = j + tw.steps[size_t(t)];
          if (x >= 0 && y >= 0 && x < g.n[0] && y < g.n[1]) ++owner[{x, y, t}];
        }
    EXPECT_EQ(owner.size(), v.voxel_count()) << az;  // every voxel is on a discrete ray
    for (const auto& [vox, n] : owner) ASSERT_EQ(n, 1) << az;
  }
}

TEST(HybridTemplates, EveryVoxelFetchedExactlyOncePerProjection) {
  Volume v = make_marschner_lobb(24);
  for (const auto& [az, el, B, S, threads] : std::vector<std::tuple<double, double, int, int, int>>{
           {0, 0, 1, 1, 1}, {30, 20, 1, 1, 2}, {45, 45, 1, 2, 3}, {120, -35, 2, 1, 2}, {200, 70, 4, 3, 1}}) {
    HybridParams p;
    p.render.view.width = p.render.view.height = 32;
    p.render.view.azimuth = az;
    p.render.view.elevation = el;
    p.ray_oversample = B;
    p.slice_samples = S;
    p.render.threads = threads;
    p.count_voxel_fetches = true;
    for (bool fixed : {false, true}) {
      p.render.bit_accurate = fixed;
      const HybridResult r = render_hybrid(v, p);
      EXPECT_EQ(r.stats.max_fetches_per_voxel, 1) << az << " " << el;
      EXPECT_EQ(r.stats.voxels_never_fetched, 0) << az << " " << el;
      EXPECT_EQ(r.stats.voxels_fetched, (long long)v.voxel_count());
      EXPECT_EQ(r.stats.beams_fetched, (long long)v.dims[0] * v.dims[1] * v.dims[2] / r.geometry.n[0]);
    }
  }
}

TEST(HybridTemplates, FetchCountsDoNotDependOnThreads) {
  const Volume v = make_marschner_lobb(32);
  HybridParams p;
  p.render.view.width = p.render.view.height = 48;
  p.render.view.azimuth = 37;
  p.render.view.elevation = 11;
  p.render.bit_accurate = true;
  p.render.threads = 1;
  const HybridStats a = render_hybrid(v, p).stats;
  p.render.threads = 3;
  const HybridStats b = render_hybrid(v, p).stats;
  EXPECT_EQ(a.beams_fetched, b.beams_fetched);
  EXPECT_EQ(a.trilin_samples, b.trilin_samples);
  EXPECT_EQ(a.render.samples, b.render.samples);
  EXPECT_EQ(a.render.early_terminated, b.render.early_terminated);
}

}  // namespace
}  // namespace vrw
