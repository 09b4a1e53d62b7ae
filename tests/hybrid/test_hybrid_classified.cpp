// The pre-classified hybrid path (classified.h): the same picture as the
// post-classified path (equal where the two definitions coincide, close on
// oblique views in every octant of the traversal flips), thread invariance,
// the run-length encoding against a brute-force count, a kept classification
// reused and rebuilt on a TF change, the normal codes, and clear errors where
// the option is not defined.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "reference/error.h"
#include "reference/generators.h"
#include "reference/hybrid/classified.h"
#include "reference/hybrid/hybrid.h"
#include "reference/image.h"
#include "reference/volume_io.h"
#include "tests/hybrid/hybrid_test_views.h"

namespace vrw {
namespace {

HybridParams params(const char* tf, double az, double el, bool shaded, int size = 96) {
  HybridParams p;
  p.render.tf = TransferFunction::preset(tf);
  p.render.view.width = p.render.view.height = size;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  p.render.shading = shaded;
  return p;
}

HybridParams pre(HybridParams p) {
  p.preclassified = true;
  return p;
}

const Volume& neghip() {
  static const Volume v = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  return v;
}

TEST(HybridClassified, AxisAlignedViewsMatchPostClassification) {
  // Along an axis every sample sits on a voxel (du = dw = 0) and its length is
  // one voxel (no correction), so interpolating classified voxels is
  // classifying the voxel: the images agree to float rounding unshaded (the
  // colour is weighted by alpha before, not after, compositing), and shaded to
  // the 8-bit normal codes (against the ABC central differences).
  for (const auto& [az, el] : {std::pair{0.0, 0.0}, {90.0, 0.0}, {180.0, 0.0}, {0.0, 90.0}, {270.0, 0.0}})
    for (const bool shaded : {false, true}) {
      const HybridParams p = params("ramp", az, el, shaded);
      const HybridResult post = render_hybrid(neghip(), p), pc = render_hybrid(neghip(), pre(p));
      const CompareResult c = compare_images(pc.base, post.base);
      if (shaded)
        EXPECT_GT(c.psnr, 40.0) << az << " " << el;
      else
        EXPECT_LT(c.max_error, 1e-5) << az << " " << el;
    }
}

TEST(HybridClassified, ObliqueViewsInEveryOctantCloseToPostClassification) {
  // Off the axes the two definitions differ at sharp TF edges (here 36-45 dB on
  // neghip); a flipped axis read the wrong way round or a wrong shear gives a
  // different picture (below 20 dB).
  const double views[][2] = {{30, 20}, {120, -30}, {200, 50}, {290, -60}, {160, 10}, {340, -20}, {60, 70}};
  for (const auto& v : views)
    for (const bool shaded : {false, true}) {
      const HybridParams p = params("ramp", v[0], v[1], shaded);
      const HybridResult post = render_hybrid(neghip(), p), pc = render_hybrid(neghip(), pre(p));
      EXPECT_GT(compare_images(pc.image, post.image).psnr, 30.0) << v[0] << " " << v[1] << " " << shaded;
      EXPECT_EQ(pc.stats.traversal_axes, post.stats.traversal_axes);
    }
}

TEST(HybridClassified, SampleLengthCorrectionOfTheVoxelsAlpha) {
  // A uniform volume: every sample has the voxels' value, so the two paths
  // differ only in how they correct alpha for the sample length (the shader's
  // corrected table against each voxel's (1 - (1 - a)^e)/a read linearly), to
  // 1e-5, on views whose sample length is up to sqrt(3) voxels.
  Volume v;
  v.dims = {24, 20, 28};
  v.data.assign(v.voxel_count(), 30000);
  for (const auto& [az, el] : {std::pair{45.0, 35.26}, {30.0, 20.0}, {210.0, -40.0}}) {
    HybridParams p = params("ramp", az, el, false, 64);
    p.render.ert_threshold = 1.0;
    const HybridResult post = render_hybrid(v, p), pc = render_hybrid(v, pre(p));
    EXPECT_LT(compare_images(pc.base, post.base).max_error, 1e-5) << az << " " << el;
    EXPECT_GT(post.stats.samples_per_ray, 0);
  }
}

TEST(HybridClassified, BitIdenticalForAnyThreadCount) {
  const Volume ml = make_marschner_lobb(40);
  for (const bool shaded : {false, true})
    for (const double az : {33.0, 215.0}) {
      HybridParams p = pre(params("ml", az, -25, shaded));
      p.render.threads = 1;
      const HybridResult a = render_hybrid(ml, p);
      for (const int t : {2, 3, 5}) {
        p.render.threads = t;
        const HybridResult b = render_hybrid(ml, p);
        EXPECT_EQ(a.base.rgba, b.base.rgba) << t;
        EXPECT_EQ(a.image.rgba, b.image.rgba) << t;
        EXPECT_EQ(a.stats.render.samples, b.stats.render.samples) << t;
        EXPECT_EQ(a.stats.render.early_terminated, b.stats.render.early_terminated) << t;
      }
    }
}

TEST(HybridClassified, EncodesExactlyTheVoxelsOfNonZeroOpacity) {
  const Volume& v = neghip();
  const HybridParams p = params("ramp", 30, 20, false);
  const Camera cam(v, p.render.view);
  const HybridGeometry g = make_hybrid_geometry(v, cam, 1, 1, p.fixed.pos_frac_bits);
  const HybridShaderFloat sh(v, p, g, cam);
  long long expect = 0;
  for (uint16_t x : v.data) expect += sh.sample(x / 65535.0f).opacity > 0;
  ASSERT_GT(expect, 0);
  ASSERT_LT(expect, (long long)v.voxel_count());
  HybridClassified cls;
  cls.prepare(v, sh, false);
  for (int m = 0; m < 3; ++m) {
    const HybridClassified::Axis& ax = cls.axis(m, 2);
    long long n = 0;
    for (size_t k = 0; k < ax.slices.size(); ++k) {
      const HybridClassified::Slice& s = ax.slices[k];
      ASSERT_EQ(s.row_runs.size(), size_t(v.dims[size_t(ax.w)]) + 1);
      size_t in_slice = 0;
      for (size_t r = 0; r < s.runs.size(); ++r) {
        EXPECT_LT(s.runs[r].begin, s.runs[r].end);
        EXPECT_LE(s.runs[r].end, v.dims[size_t(ax.u)]);
        EXPECT_EQ(s.run_voxel[r], in_slice);
        in_slice += s.runs[r].end - s.runs[r].begin;
      }
      // Each run holds its voxels' values, in order.
      for (int j = 0; j < v.dims[size_t(ax.w)]; ++j)
        for (uint32_t r = s.row_runs[size_t(j)]; r < s.row_runs[size_t(j) + 1]; ++r)
          for (int i = s.runs[r].begin; i < s.runs[r].end; ++i) {
            int at[3];
            at[ax.u] = i, at[ax.w] = j, at[m] = int(k);
            ASSERT_EQ(s.value[s.run_voxel[r] + size_t(i - s.runs[r].begin)], v.at(at[0], at[1], at[2]));
          }
      EXPECT_EQ(in_slice, s.value.size());
      EXPECT_TRUE(s.normal.empty());  // unshaded: the value alone
      n += (long long)in_slice;
    }
    EXPECT_EQ(n, expect) << m;
    EXPECT_EQ(cls.voxels(m), expect) << m;
  }
  // A frame samples only where a classified voxel is in the footprint: every
  // data-box sample is counted as sampled or skipped, most are skipped.
  const HybridResult post = render_hybrid(v, [&] {
    HybridParams q = p;
    q.render.space_leaping = false;
    return q;
  }());
  const HybridResult pc = render_hybrid(v, pre(p));
  EXPECT_EQ(pc.stats.render.samples + pc.stats.render.skipped, post.stats.render.samples);
  EXPECT_GT(pc.stats.render.skipped, 2 * pc.stats.render.samples);
  EXPECT_EQ(pc.stats.classified_voxels, expect);
}

TEST(HybridClassified, KeptClassificationIsReusedAndRebuiltOnChange) {
  const Volume& v = neghip();
  HybridParams p = pre(params("ramp", 30, 20, true));
  HybridClassified kept;
  const HybridResult a = render_hybrid(v, p, nullptr, &kept), b = render_hybrid(v, p, nullptr, &kept);
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  EXPECT_EQ(b.stats.classify_seconds, 0.0);  // nothing classified again
  p.render.view.azimuth = 120;               // another major axis: encoded on first use
  EXPECT_EQ(render_hybrid(v, p, nullptr, &kept).image.rgba, render_hybrid(v, p).image.rgba);
  // Another TF, and unshaded: classified again, the same as a fresh classification.
  for (const bool shaded : {true, false}) {
    p.render.shading = shaded;
    p.render.tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.4, 0.0}, {1.0, 0.9}}, "opacity");
    const HybridResult c = render_hybrid(v, p, nullptr, &kept);
    EXPECT_EQ(c.image.rgba, render_hybrid(v, p).image.rgba) << shaded;
    EXPECT_LT(c.stats.classified_voxels, a.stats.classified_voxels) << shaded;
  }
}

TEST(HybridClassified, KeepsWithinItsMemoryLimit) {
  const Volume& v = neghip();
  HybridParams p = pre(params("ramp", 30, 20, true));
  HybridClassified kept;
  const HybridResult a = render_hybrid(v, p, nullptr, &kept);
  const size_t one = kept.bytes();
  ASSERT_GT(one, 0u);
  // Room for one axis: a view along another drops the first, with the same images.
  kept.max_bytes = one + one / 2;
  p.render.view.azimuth = 120;
  const HybridResult b = render_hybrid(v, p, nullptr, &kept);
  EXPECT_LE(kept.bytes(), kept.max_bytes);
  EXPECT_EQ(int(kept.built(0)) + int(kept.built(1)) + int(kept.built(2)), 1);
  EXPECT_EQ(b.image.rgba, render_hybrid(v, p).image.rgba);
  p.render.view.azimuth = 30;
  EXPECT_EQ(render_hybrid(v, p, nullptr, &kept).image.rgba, a.image.rgba);
  // No room for one axis: a clear error naming the limit.
  HybridClassified tight;
  tight.max_bytes = one / 4;
  try {
    render_hybrid(v, p, nullptr, &tight);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MiB limit"), std::string::npos) << e.what();
  }
}

TEST(HybridClassified, ValueRunsLeapTheUnshadedPostClassifiedPathExactly) {
  // render_hybrid_runs: with a kept HybridClassified, the unshaded
  // post-classified float path samples only the footprints that hold a voxel
  // at the threshold, and its image is FloatPath's bit for bit, with the same
  // rays and ERT cuts, on views that flip and permute the traversal axes,
  // uint8, int16 and generated volumes, an early-termination threshold low
  // enough that many rays stop (and are checked for a cut), any thread count.
  const Volume ml = make_marschner_lobb(40);
  const Volume& head = headsq();
  struct Case {
    const Volume* v;
    const char* tf;
    double az, el, ert;
    int threads;
  };
  const Case cases[] = {
      {&neghip(), "ramp", 30, 20, 0.99, 2},  {&neghip(), "ramp", 120, -35, 0.5, 3},
      {&neghip(), "ramp", 200, 50, 0.99, 1}, {&neghip(), "ramp", 290, -60, 0.3, 2},
      {&neghip(), "ramp", 10, 5, 0.99, 5},   {&neghip(), "ramp", 45, 35.26, 0.7, 2},
      {&ml, "ml", 33, 21, 0.99, 2},          {&ml, "ml", 250, -30, 0.6, 1},
      {&head, "ct", 20, 70, 0.99, 2},        {&head, "ct", 160, -15, 0.5, 3},
  };
  for (const Case& c : cases) {
    HybridParams p = params(c.tf, c.az, c.el, false);
    p.render.ert_threshold = c.ert;
    p.render.threads = c.threads;
    if (c.v == &head) p.render.tf.opacity = head_opacity();
    const std::string what = std::string(c.tf) + " az " + std::to_string(c.az) + " el " + std::to_string(c.el);
    HybridClassified kept;
    const HybridResult a = render_hybrid(*c.v, p, nullptr, &kept), b = render_hybrid(*c.v, p);
    EXPECT_EQ(a.base.rgba, b.base.rgba) << what;
    EXPECT_EQ(a.image.rgba, b.image.rgba) << what;
    EXPECT_EQ(a.stats.render.rays, b.stats.render.rays) << what;
    EXPECT_EQ(a.stats.render.early_terminated, b.stats.render.early_terminated) << what;
    EXPECT_EQ(a.stats.render.samples + a.stats.render.skipped, b.stats.render.samples + b.stats.render.skipped) << what;
    if (c.ert < 0.9) {
      EXPECT_GT(a.stats.render.early_terminated, 0) << what;
    }
    EXPECT_GT(kept.voxels(a.stats.major_axis), 0) << what;  // the runs path was taken
    EXPECT_EQ(render_hybrid(*c.v, p, nullptr, &kept).image.rgba, a.image.rgba) << what << " (kept runs)";
  }
}

TEST(HybridClassified, ValueRunsOverTheMemoryLimitFallBackToTheFloatPath) {
  // Runs that would need more than max_bytes are not kept: FloatPath draws
  // the frame (the same image, as always), where the pre-classified path
  // refuses (MemoryLimitDropsAxesOrRefuses).
  const HybridParams p = params("ramp", 30, 20, false);
  HybridClassified roomy, tight;
  tight.max_bytes = 4096;
  const HybridResult a = render_hybrid(neghip(), p, nullptr, &roomy), b = render_hybrid(neghip(), p, nullptr, &tight);
  const int m = a.stats.major_axis;
  EXPECT_GT(roomy.voxels(m), 0);
  EXPECT_FALSE(tight.built(m));
  EXPECT_LE(tight.bytes(), tight.max_bytes);
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  EXPECT_EQ(a.stats.render.rays, b.stats.render.rays);
  EXPECT_EQ(a.stats.render.samples + a.stats.render.skipped, b.stats.render.samples + b.stats.render.skipped);
  EXPECT_LT(a.stats.render.samples, b.stats.render.samples);  // the runs read fewer
}

TEST(HybridClassified, AxesOverTheRunsColumnRangeFallBackOrRefuse) {
  // Runs hold 16-bit columns: along a longer u axis the value runs are not
  // made (FloatPath draws the same image) and the pre-classified path says why.
  Volume v;
  v.dims = {65537, 2, 3};
  v.data.assign(v.voxel_count(), 40000);
  const HybridParams p = params("ramp", 0, 0, false, 32);
  HybridClassified kept;
  const HybridResult a = render_hybrid(v, p, nullptr, &kept), b = render_hybrid(v, p);
  ASSERT_EQ(a.stats.base_width, 65537);  // the long axis is u
  EXPECT_FALSE(kept.built(a.stats.major_axis));
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  EXPECT_GT(b.stats.render.samples, 0);
  try {
    render_hybrid(v, pre(p), nullptr, &kept);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pre-classified hybrid: volume axes are limited to 65535 voxels"),
              std::string::npos)
        << e.what();
  }
}

TEST(HybridClassified, NormalCodesRoundTripWithinACell) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    double x = n01(rng), y = n01(rng), z = n01(rng);
    const double l = std::sqrt(x * x + y * y + z * z);
    x /= l, y /= l, z /= l;
    const uint32_t code = HybridClassified::encode_normal(x, y, z);
    ASSERT_LT(code, HybridClassified::kZeroNormal);
    const auto d = HybridClassified::decode_normal(code);
    EXPECT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1.0, 1e-12);
    worst = std::max(worst, std::acos(std::min(1.0, x * d[0] + y * d[1] + z * d[2])));
  }
  EXPECT_LT(worst * 180 / M_PI, 1.0);  // 8 bits per octahedral axis: under a degree
  // The six axes and both hemispheres land on distinct codes.
  EXPECT_NE(HybridClassified::encode_normal(0, 0, 1), HybridClassified::encode_normal(0, 0, -1));
  EXPECT_NE(HybridClassified::encode_normal(1, 0, 0), HybridClassified::encode_normal(-1, 0, 0));
}

TEST(HybridClassified, RejectsWhereItIsNotDefined) {
  const Volume v = make_sphere(16, 5);
  auto expect_refused = [&](HybridParams p, const char* what) {
    try {
      render_hybrid(v, pre(p));
      ADD_FAILURE() << what << ": accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), kExitUsage) << what;
      EXPECT_NE(std::string(e.what()).find("pre-classified"), std::string::npos) << what << ": " << e.what();
    }
  };
  HybridParams p = params("ramp", 30, 20, true, 32);
  p.render.bit_accurate = true;
  expect_refused(p, "bit-accurate");
  p = params("ramp", 30, 20, true, 32);
  p.render.view.perspective = true;
  expect_refused(p, "perspective");
  p = params("ramp", 30, 20, true, 32);
  p.render.projection = Projection::kMip;
  expect_refused(p, "MIP");
  p = params("ramp", 30, 20, true, 32);
  p.slice_samples = 2;
  expect_refused(p, "slice samples");
  p = params("ramp", 30, 20, true, 32);
  p.ray_oversample = 2;
  expect_refused(p, "oversampling");
  p = params("ramp", 30, 20, true, 32);
  p.abc_samples = 10;
  expect_refused(p, "ABC 10");
  p = params("ramp", 30, 20, true, 32);
  p.render.tf.gradient_opacity = PiecewiseLinear({{0.0, 0.0}, {1.0, 1.0}}, "gradient opacity");
  expect_refused(p, "gradient opacity");
}

}  // namespace
}  // namespace vrw
