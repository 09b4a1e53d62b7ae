// Unit tests of the object-order caster's blocks: weight memory, geometry unit
// (resampler), Sobel. Comparisons are bit-exact unless a tolerance is stated.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/generators.h"
#include "reference/object_order/resampler.h"
#include "reference/object_order/sobel.h"
#include "reference/object_order/weight_memory.h"

using namespace vrw;
using namespace vrw::oo;

TEST(WeightMemory, VirimSizeAndEveryEntrySumsToOne) {
  for (ResampleFilter f : {ResampleFilter::kTrilinear, ResampleFilter::kSinc}) {
    const WeightMemory wm(f, 6, 16);
    EXPECT_EQ(wm.entries(), 256u * 1024u);  // the paper's 256K x 16 memories
    uint16_t w[8], c[8];
    for (uint32_t a = 0; a < wm.entries(); ++a) {
      wm.read(a, w);
      wm.compute(a, c);
      int sum = 0;
      for (int n = 0; n < 8; ++n) {
        sum += w[n];
        ASSERT_EQ(w[n], c[n]);
      }
      ASSERT_EQ(sum, 32768) << "address " << a;
    }
    wm.read(0, w);  // fraction 0: all weight on V0
    EXPECT_EQ(w[0], 32768);
  }
}

TEST(WeightMemory, TrilinearEntriesAreRoundedProducts) {
  const WeightMemory wm(ResampleFilter::kTrilinear, 5, 16);
  uint16_t w[8];
  for (uint32_t a = 0; a < wm.entries(); a += 37) {
    wm.read(a, w);
    const double fx = ((a >> 10) & 31) / 32.0, fy = ((a >> 5) & 31) / 32.0, fz = (a & 31) / 32.0;
    double e[8];
    filter_weights(ResampleFilter::kTrilinear, fx, fy, fz, e);
    // Rounding gives at most 1/2 LSB per weight; the residue (<= 4 LSB) lands on the largest.
    for (int n = 0; n < 8; ++n) EXPECT_NEAR(w[n], e[n] * 32768, 4.5) << a << " " << n;
  }
}

TEST(WeightMemory, SincIsSharperThanTrilinearAndSymmetric) {
  double s[2], t[2];
  filter_taps(ResampleFilter::kSinc, 0.25, s);
  filter_taps(ResampleFilter::kTrilinear, 0.25, t);
  EXPECT_GT(s[0], t[0]);  // more weight on the nearer voxel
  filter_taps(ResampleFilter::kSinc, 0.5, s);
  EXPECT_DOUBLE_EQ(s[0], 0.5);
  filter_taps(ResampleFilter::kSinc, 0.0, s);
  EXPECT_DOUBLE_EQ(s[0], 1.0);
}

TEST(WeightMemory, BitsAboveStoredLimitAreComputedIdentically) {
  const WeightMemory big(ResampleFilter::kSinc, 8, 16), small(ResampleFilter::kSinc, 6, 16);
  uint16_t a[8], b[8];
  // 8-bit address (64, 128, 192) = 6-bit address (16, 32, 48): the same fractions.
  big.read((64u << 16) | (128u << 8) | 192u, a);
  small.read((16u << 12) | (32u << 6) | 48u, b);
  for (int n = 0; n < 8; ++n) EXPECT_EQ(a[n], b[n]);
}

namespace {
ObjectOrderParams params_for(int w, int h) {
  ObjectOrderParams p;
  p.view.width = w;
  p.view.height = h;
  return p;
}
int64_t fx(double v, int F = 16) { return std::llround(v * (1 << F)); }
}  // namespace

TEST(GeometryUnit, FixedReproducesVoxelsAtGridPointsAndZeroOutside) {
  const Volume vol = make_marschner_lobb(16);
  const ObjectOrderParams p = params_for(8, 8);
  const SliceGrid g(vol, p);
  const FixedGeometryUnit gu(vol, p, g);
  bool t;
  for (int k = 0; k < 16; k += 3)
    for (int j = 0; j < 16; j += 5)
      for (int i = 0; i < 16; i += 2) {
        const int64_t P[3] = {fx(i), fx(j), fx(k)};
        EXPECT_EQ(gu.location(P, t), vol.at(i, j, k));
        EXPECT_TRUE(t);
      }
  const int64_t out[3] = {fx(-3.2), fx(4), fx(4)};
  EXPECT_EQ(gu.location(out, t), 0);
  EXPECT_FALSE(t);
  // Half a voxel beyond the last centre: interpolates toward VIRIM's zero outside.
  const int64_t edge[3] = {fx(15.5), fx(4), fx(4)};
  EXPECT_EQ(gu.location(edge, t), (vol.at(15, 4, 4) + 1) / 2);
  EXPECT_TRUE(t);
  ObjectOrderParams pc = p;
  pc.cube = DataCube::kCentres;  // the image-order caster's clipping
  const FixedGeometryUnit gc(vol, pc, g);
  EXPECT_EQ(gc.location(edge, t), 0);
}

TEST(GeometryUnit, ConstantVolumeIsReproducedExactlyByBothFilters) {
  Volume vol = make_slab(12, 0.6, 0, 11);
  const uint16_t c = vol.at(5, 5, 5);
  for (ResampleFilter f : {ResampleFilter::kTrilinear, ResampleFilter::kSinc}) {
    ObjectOrderParams p = params_for(8, 8);
    p.filter = f;
    const SliceGrid g(vol, p);
    const FixedGeometryUnit gu(vol, p, g);
    bool t;
    for (double x = 1.0; x < 10; x += 0.737) {
      const int64_t P[3] = {fx(x), fx(x * 0.7 + 1), fx(10.3 - x)};
      EXPECT_EQ(gu.location(P, t), c) << x;
    }
  }
}

TEST(GeometryUnit, DensityLutIsAppliedBeforeInterpolation) {
  // Two voxel values either side of a threshold LUT: the midpoint gets the mean of
  // the mapped values, not the map of the mean value.
  Volume vol = make_ramp(8, 0);  // x = 0..7 -> 0..1
  ObjectOrderParams p = params_for(8, 8);
  p.density = PiecewiseLinear({{0.0, 0.0}, {0.49, 0.0}, {0.51, 1.0}, {1.0, 1.0}}, "threshold");
  const SliceGrid g(vol, p);
  const FixedGeometryUnit gu(vol, p, g);
  const FloatGeometryUnit gf(vol, p, g);
  bool t;
  // Voxels 3 (3/7 < 0.49 -> 0) and 4 (4/7 > 0.51 -> 1): the midpoint density is 1/2.
  const int64_t P[3] = {fx(3.5), fx(3), fx(3)};
  EXPECT_NEAR(gu.location(P, t), 32768, 1);
  EXPECT_NEAR(gf.sample({3.5, 3, 3}), 0.5, 1e-6);
  const int64_t Q[3] = {fx(3.25), fx(3), fx(3)};
  EXPECT_NEAR(gu.location(Q, t), 16384, 1);
}

TEST(GeometryUnit, FixedTracksFloatWithinWeightResolution) {
  const Volume vol = make_marschner_lobb(24);
  for (int bits : {4, 6, 8}) {
    ObjectOrderParams p = params_for(8, 8);
    p.fixed.weight_frac_bits = bits;
    const SliceGrid g(vol, p);
    const FixedGeometryUnit gu(vol, p, g);
    const FloatGeometryUnit gf(vol, p, g);
    double worst = 0;
    bool t;
    for (int n = 0; n < 500; ++n) {
      const Vec3 P{1 + std::fmod(n * 0.6180339, 21.0), 1 + std::fmod(n * 0.4142135, 21.0),
                   1 + std::fmod(n * 0.7320508, 21.0)};
      const int64_t Pi[3] = {fx(P.x), fx(P.y), fx(P.z)};
      worst = std::max(worst, std::fabs(gu.location(Pi, t) / 65535.0 - gf.sample(P)));
    }
    // Position error <= half a weight step per axis; ML changes by at most ~0.5 per voxel here.
    const double bound = 3 * 0.5 / (1 << bits) * 0.6 + 2e-4;
    EXPECT_LT(worst, bound) << bits << " bits";
  }
}

TEST(Sobel, LinearRampGivesItsSlopeExactly) {
  const int W = 6, K = 3;
  const size_t stride = W + 2, size = stride * (K + 2);
  std::vector<uint16_t> rf[3];
  std::vector<float> rff[3];
  for (int r = 0; r < 3; ++r) {
    rf[r].resize(size);
    rff[r].resize(size);
    for (int k = -1; k <= K; ++k)
      for (int u = -1; u <= W; ++u) {
        const int v = r - 1;
        const int d = 20000 + 300 * u + 500 * v + 7 * k;
        rf[r][size_t(k + 1) * stride + size_t(u + 1)] = uint16_t(d);
        rff[r][size_t(k + 1) * stride + size_t(u + 1)] = float(d);
      }
  }
  std::vector<int16_t> gx(W * K), gy(W * K);
  sobel_fixed(rf[0].data(), rf[1].data(), rf[2].data(), W, K, 16, 16, gx.data(), gy.data());
  std::vector<float> fgx(W * K), fgy(W * K);
  sobel_float(rff[0].data(), rff[1].data(), rff[2].data(), W, K, fgx.data(), fgy.data());
  for (int i = 0; i < W * K; ++i) {
    EXPECT_EQ(gx[size_t(i)], 300);
    EXPECT_EQ(gy[size_t(i)], 500);
    EXPECT_FLOAT_EQ(fgx[size_t(i)], 300.0f);
    EXPECT_FLOAT_EQ(fgy[size_t(i)], 500.0f);
  }
  // Narrower gradient: 12 bits from 16-bit density is the slope / 16, rounded.
  sobel_fixed(rf[0].data(), rf[1].data(), rf[2].data(), W, K, 16, 12, gx.data(), gy.data());
  EXPECT_EQ(gx[0], 19);  // 300/16 = 18.75
  EXPECT_EQ(gy[0], 31);  // 500/16 = 31.25
}

TEST(Sobel, WindowMatchesRowsAndSaturatesAtSixteenBits) {
  // A full-range step edge: (4 * 65535) / 8 = 32767.5 rounds to 32768 and clamps.
  const int32_t step[3][3] = {{0, 0, 65535}, {0, 0, 65535}, {0, 0, 65535}};
  int16_t gx, gy;
  sobel_window_fixed(step, 16, 16, gx, gy);
  EXPECT_EQ(gx, 32767);
  EXPECT_EQ(gy, 0);
  const int32_t neg[3][3] = {{65535, 65535, 65535}, {0, 0, 0}, {0, 0, 0}};
  sobel_window_fixed(neg, 16, 16, gx, gy);
  EXPECT_EQ(gy, -32767);  // -32767.5 rounds half up
  // Weights 1 2 1 across: a single bright voxel in the middle row only feeds x by 2/8.
  const int32_t dot[3][3] = {{0, 0, 0}, {0, 0, 800}, {0, 0, 0}};
  sobel_window_fixed(dot, 16, 16, gx, gy);
  EXPECT_EQ(gx, 200);
  EXPECT_EQ(gy, 0);
}

TEST(GeometryUnit, RowEqualsEveryLocationThroughTheDatapath) {
  // The row function skips locations far outside the cube; a model that
  // evaluates every location must get the same densities, at any address width.
  const Volume vol = make_marschner_lobb(20);
  for (int F : {8, 16}) {
    for (DataCube cube : {DataCube::kCells, DataCube::kCentres}) {
      ObjectOrderParams p = params_for(24, 20);
      p.view.azimuth = 37;
      p.view.elevation = -22;
      p.view.zoom = 1.6;             // rays that miss, graze and cross the cube
      p.step = F == 8 ? 0.04 : 0.3;  // 8 bits, ~900 slices: the addresses drift ~1.7 voxels
      p.cube = cube;
      p.fixed.pos_frac_bits = F;
      const SliceGrid g(vol, p);
      const FixedGeometryUnit gu(vol, p, g);
      std::vector<uint16_t> row(g.row_size());
      for (int v : {-1, 3, 10, 20}) {
        gu.row(v, row.data());
        for (int u = -1; u <= g.width; ++u) {
          const RayAddress r = gu.address(u, v);
          for (int k = -1; k <= g.slices; ++k) {
            const int64_t P[3] = {r.p0[0] + (k + 1) * r.dp[0], r.p0[1] + (k + 1) * r.dp[1],
                                  r.p0[2] + (k + 1) * r.dp[2]};
            bool t;
            ASSERT_EQ(row[g.at(u, k)], gu.location(P, t)) << "F " << F << " u " << u << " v " << v << " k " << k;
          }
        }
      }
    }
  }
}
