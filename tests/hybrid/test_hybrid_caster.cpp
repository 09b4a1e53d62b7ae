// The hybrid caster end to end: thread invariance, bit-accurate vs float,
// convergence to the golden image-order caster on Marschner-Lobb and a real
// dataset, views along and off the axes (the 45-degree base-plane changes),
// every projection scheme, Phong and Gouraud, non-cubic and anisotropic
// volumes, exact empty-space leaping, and clear errors for what the caster
// does not do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <malloc.h>

#include "reference/camera.h"
#include "reference/error.h"
#include "reference/generators.h"
#include "reference/hybrid/classified.h"
#include "reference/hybrid/hybrid.h"
#include "reference/hybrid/shader.h"
#include "reference/hybrid/templates.h"
#include "reference/hybrid/warp.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/volume_io.h"
#include "tests/hybrid/hybrid_test_views.h"

namespace vrw {
namespace {

HybridParams params(const char* tf, double az, double el, int size = 128) {
  HybridParams p;
  p.render.tf = TransferFunction::preset(tf);
  p.render.view.width = p.render.view.height = size;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  return p;
}

const Volume& neghip() {
  static const Volume v = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  return v;
}

TEST(HybridCaster, BitIdenticalForAnyThreadCount) {
  const Volume v = make_marschner_lobb(40);
  for (bool fixed : {false, true}) {
    HybridParams p = params("ml", 33, 21, 96);
    p.render.bit_accurate = fixed;
    p.slice_samples = 2;
    p.render.threads = 1;
    const HybridResult a = render_hybrid(v, p);
    for (int t : {2, 3, 5}) {
      p.render.threads = t;
      const HybridResult b = render_hybrid(v, p);
      EXPECT_EQ(a.image.rgba, b.image.rgba) << t;
      EXPECT_EQ(a.base.rgba, b.base.rgba) << t;
    }
  }
}

TEST(HybridCaster, BitAccurateCloseToFloatAndWidthsMatter) {
  const Volume v = make_marschner_lobb(48);
  HybridParams p = params("ml", 30, 20);
  p.slice_samples = 2;
  const HybridResult f = render_hybrid(v, p);
  p.render.bit_accurate = true;
  const HybridResult d = render_hybrid(v, p);
  const double full = compare_images(d.image, f.image).psnr;
  EXPECT_GT(full, 45.0);
  EXPECT_GT(compare_images(d.base, f.base).psnr, 45.0);
  p.fixed.weight_bits = 2;  // coarse TRILIN weights must cost PSNR
  const double coarse = compare_images(render_hybrid(v, p).image, f.image).psnr;
  EXPECT_LT(coarse, full - 6.0);
  // The bit-accurate final image is the integer warp of the integer base image.
  const BaseImageFixed w = warp_fixed(d.base_fixed, d.geometry.warp, 128, 128, 16, 8, 1);
  EXPECT_EQ(w.rgba, d.image_fixed.rgba);
}

// Convergence: PSNR against the image-order caster (same TF, view, sample
// length, parallel light) rises as the hybrid's sampling is refined: along
// the ray (slice samples S) and across it (rays per voxel B, which also
// removes the warp's resampling of a one-ray-per-voxel base plane). It rises
// strictly (> 0.2 dB a level) up to S=4, B=2 and then levels off (within
// 0.3 dB) at the floor set by the two casters' different reconstructions:
// Cube-3's sheared interpolation (bilinear in slices, linear along the ray)
// against tri-linear, and ABC sample differences against interpolated voxel
// central differences. Measured at 128x128, 30/20 degrees: ML 27.1, 29.2,
// 31.5, 32.1 dB; neghip 39.9, 42.1, 43.5, 43.5 dB.
void expect_converges(const Volume& v, const char* tf, double az, double el, double final_min) {
  const int levels[][2] = {{1, 1}, {2, 1}, {4, 2}, {8, 4}};
  double prev = 0;
  for (int i = 0; i < 4; ++i) {
    HybridParams p = params(tf, az, el);
    p.slice_samples = levels[i][0];
    p.ray_oversample = levels[i][1];
    const double ps = psnr_vs_image_order(v, p);
    std::printf("  %s S=%d B=%d: %.2f dB\n", v.name.c_str(), levels[i][0], levels[i][1], ps);
    if (i < 3)
      EXPECT_GT(ps, prev + 0.2) << "S=" << levels[i][0] << " B=" << levels[i][1];
    else
      EXPECT_GT(ps, prev - 0.3) << "S=" << levels[i][0] << " B=" << levels[i][1];
    prev = ps;
  }
  EXPECT_GT(prev, final_min);
}

TEST(HybridCaster, ConvergesToImageOrderOnMarschnerLobb) {
  expect_converges(make_marschner_lobb(64), "ml", 30, 20, 31.5);
}

TEST(HybridCaster, ConvergesToImageOrderOnRealData) { expect_converges(neghip(), "ramp", 30, 20, 43.0); }

TEST(HybridCaster, ViewsAlongAndOffTheAxesIncluding45Degrees) {
  expect_views_match_image_order(
      neghip(),
      {{0, 0},
       {30, 0},
       {44.9, 0},
       {45, 0},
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
      [](double az, double el) { return params("ramp", az, el); }, 33.0, false);
}

TEST(HybridCaster, EveryProjectionSchemeMatchesImageOrder) {
  expect_every_scheme_matches_image_order(neghip(), params("ramp", 25, 15), {38, 33, 25, 25, 45});
}

TEST(HybridCaster, GouraudEqualsPhongAtOneSamplePerSliceAndDiffersAbove) {
  const Volume v = make_marschner_lobb(32);
  for (bool fixed : {false, true}) {
    HybridParams p = params("ml", 20, 10, 64);
    p.render.bit_accurate = fixed;
    const Image phong1 = render_hybrid(v, p).image;
    p.shading_model = HybridShading::kGouraud;
    EXPECT_EQ(render_hybrid(v, p).image.rgba, phong1.rgba);
    p.slice_samples = 4;
    const Image gouraud4 = render_hybrid(v, p).image;
    p.shading_model = HybridShading::kPhong;
    const Image phong4 = render_hybrid(v, p).image;
    const double d = compare_images(gouraud4, phong4).psnr;
    EXPECT_TRUE(std::isfinite(d));
    EXPECT_GT(d, 30.0);
  }
}

TEST(HybridCaster, NonCubicAndAnisotropicVolumes) {
  // headsq: 64x64x93 int16 with its own spacing.
  const Volume& head = headsq();
  HybridParams p = params("ct", 20, 70);
  p.slice_samples = 2;
  EXPECT_GT(psnr_vs_image_order(head, p), 33.0);
  Volume s = make_sphere(32, 11);
  s.spacing = {1, 1, 2};
  HybridParams q = params("ramp", 35, 15);
  q.slice_samples = 2;
  EXPECT_GT(psnr_vs_image_order(s, q), 30.0);
}

TEST(HybridCaster, StatsDescribeTheCube3Frame) {
  const Volume v = make_marschner_lobb(32);
  HybridParams p = params("ml", 0, 0, 64);
  p.render.bit_accurate = true;
  const HybridStats s = render_hybrid(v, p).stats;
  EXPECT_EQ(s.major_axis, 2);
  EXPECT_EQ(s.base_width, 32);  // head-on: the base plane is the volume face
  EXPECT_EQ(s.base_height, 32);
  EXPECT_EQ(s.samples_per_ray, 32);
  EXPECT_EQ(s.rpc_leaves, 32);  // n leaves, n-1 VCUs, log2 n levels
  EXPECT_EQ(s.rpc_vcus, 31);
  EXPECT_EQ(s.rpc_levels, 5);
  EXPECT_EQ(s.rpc_pixels, 32 * 32);
  EXPECT_EQ(s.voxels_fetched, 32 * 32 * 32);
  EXPECT_EQ(s.render.samples, 32LL * 32 * 32);
}

TEST(HybridCaster, SpaceLeapingNeverChangesTheImage) {
  // leap.h: a dead sample is transparent and no shaded sample reads it, so the
  // float image is the same bit for bit with and without leaping, on views
  // that flip and permute the traversal axes, for every scheme it applies to,
  // with slice samples and ray oversampling (the reach of a sample's
  // neighbours), the 6- and 12-sample ABC estimators, and a TF whose zero
  // window is in the middle of the range.
  const Volume ml = make_marschner_lobb(40);
  const Volume& head = headsq();
  struct Case {
    const Volume* v;
    const char* tf;
    double az, el;
    Projection pr;
    int S, B, abc;
  };
  const Case cases[] = {
      {&neghip(), "ramp", 30, 20, Projection::kComposite, 1, 1, 6},
      {&neghip(), "ramp", 200, -45, Projection::kComposite, 2, 1, 12},
      {&neghip(), "ramp", 135, 60, Projection::kFirstOpaque, 1, 2, 6},
      {&neghip(), "ramp", 300, 10, Projection::kLastOpaque, 3, 2, 6},
      {&neghip(), "ramp", 90, 0, Projection::kComposite, 2, 2, 10},
      {&ml, "ml", 33, 21, Projection::kComposite, 1, 1, 6},
      {&ml, "ml", 250, -30, Projection::kComposite, 4, 1, 12},
      {&head, "ct", 20, 70, Projection::kComposite, 2, 1, 6},
  };
  // Unshaded, with no gradient opacity and one sample per slice, nothing reads
  // a gradient: the region is the sample's own footprint (leap.h), on the
  // flipped axes too.
  for (const Case& c : cases)
    for (const bool shaded : {true, false}) {
      HybridParams p = params(c.tf, c.az, c.el, 96);
      p.render.shading = shaded;
      p.render.projection = c.pr;
      p.slice_samples = c.S;
      p.ray_oversample = c.B;
      p.abc_samples = c.abc;
      if (c.v == &head) p.render.tf.opacity = head_opacity();
      const std::string what = std::string(c.tf) + " az " + std::to_string(c.az) + " S " + std::to_string(c.S) +
                               (shaded ? " shaded" : " unshaded");
      VolumeAccel cache;
      const HybridResult a = render_hybrid(*c.v, p, &cache), a2 = render_hybrid(*c.v, p, &cache);
      p.render.space_leaping = false;
      const HybridResult b = render_hybrid(*c.v, p);
      EXPECT_EQ(a.image.rgba, b.image.rgba) << what;
      EXPECT_EQ(a.base.rgba, b.base.rgba) << what;
      EXPECT_EQ(a2.image.rgba, b.image.rgba) << what << " (cached block ranges)";
      EXPECT_GT(a.stats.render.skipped, 0) << what;  // the leap did skip something
      EXPECT_EQ(b.stats.render.skipped, 0) << what;
      EXPECT_EQ(a.stats.render.samples + a.stats.render.skipped, b.stats.render.samples) << what;
      EXPECT_EQ(a.stats.render.early_terminated, b.stats.render.early_terminated) << what;
      if (!shaded && c.S == 1) {  // the footprint region is the tighter one
        p.render.shading = true;
        p.render.space_leaping = true;
        EXPECT_GT(a.stats.render.skipped, render_hybrid(*c.v, p).stats.render.skipped) << what;
      }
    }
  // A zero-opacity window in the middle of the range (neither end transparent).
  HybridParams p = params("ramp", 30, 20, 96);
  p.render.tf.opacity =
      PiecewiseLinear({{0.0, 0.2}, {0.3, 0.2}, {0.31, 0.0}, {0.6, 0.0}, {0.61, 0.8}, {1.0, 0.8}}, "opacity");
  const HybridResult a = render_hybrid(neghip(), p);
  p.render.space_leaping = false;
  EXPECT_EQ(a.image.rgba, render_hybrid(neghip(), p).image.rgba);
}

TEST(HybridCaster, OneTableReadGivesEveryTableAndTheCorrectedAlpha) {
  // shader.h: sample(s) reads every value-indexed table at one index, the same
  // bits as lookup() of each; its alpha is interpolated from corrected entries
  // where that is within kAlphaTol of the per-sample correction, and is the
  // per-sample correction elsewhere: on smooth TFs (ramp, ml, ct), on a step
  // of opacity inside one table entry, at S = 1 (e > 1) and S = 3 (e < 1,
  // where g'' is unbounded as the opacity nears 1).
  const PiecewiseLinear step({{0.0, 0.0}, {0.5, 0.0}, {0.50001, 0.9}, {1.0, 0.9}}, "step opacity");
  for (const char* tf : {"ramp", "ml", "ct", "step"})
    for (const int S : {1, 3}) {
      HybridParams p = params(std::string(tf) == "step" ? "ramp" : tf, 30, 20, 64);
      if (std::string(tf) == "step") p.render.tf.opacity = step;
      p.slice_samples = S;
      const Volume& v = neghip();
      const Camera cam(v, p.render.view);
      const HybridGeometry g = make_hybrid_geometry(v, cam, 1, S, p.fixed.pos_frac_bits);
      const HybridShaderFloat sh(v, p, g, cam);
      ASSERT_TRUE(S == 1 ? sh.alpha_exp > 1.05 : sh.alpha_exp < 0.95) << tf;  // the correction does something
      constexpr int n = HybridShaderFloat::kTable;
      bool corrected = false;
      for (int i = 0; i <= 40000; ++i) {
        const float s = float(i) / 40000.0f;
        const HybridShaderFloat::Sample c = sh.sample(s);
        EXPECT_EQ(c.opacity, HybridShaderFloat::lookup(sh.opacity, n, s)) << tf << " " << s;
        EXPECT_EQ(c.rgb[0], HybridShaderFloat::lookup(sh.r, n, s)) << tf << " " << s;
        EXPECT_EQ(c.rgb[2], HybridShaderFloat::lookup(sh.b, n, s)) << tf << " " << s;
        EXPECT_EQ(c.ks, HybridShaderFloat::lookup(sh.ks, n, s)) << tf << " " << s;
        EXPECT_NEAR(c.alpha, sh.step_alpha(c.opacity), 2e-7) << tf << " S " << S << " " << s;
        corrected = corrected || std::fabs(c.alpha - c.opacity) > 1e-3;
      }
      EXPECT_TRUE(corrected) << tf;
    }
}

TEST(HybridCaster, RejectsWhatCube3DoesNot) {
  const Volume v = make_sphere(16, 5);
  // (Perspective is supported: test_hybrid_perspective.cpp.)
  HybridParams p = params("ramp", 0, 0, 32);
  p.render.lights.push_back(Light{});
  EXPECT_THROW(render_hybrid(v, p), Error);
  p = params("ramp", 0, 0, 32);
  p.ray_oversample = 3;
  EXPECT_THROW(render_hybrid(v, p), Error);
  p = params("ramp", 0, 0, 32);
  p.fixed.tau_bits = 10;
  EXPECT_THROW(render_hybrid(v, p), Error);
}

// The float warps write into an image they do not zero first (Image::Unset): every output
// pixel is written, 0 where it falls off the base plane. With glibc's M_PERTURB every
// allocation starts filled with a non-zero byte, so a skipped pixel would read as that pattern.
TEST(HybridCaster, WarpWritesEveryPixelWhateverTheMemoryHeld) {
  // Under AddressSanitizer the allocator is its own and mallopt does nothing (it returns 0).
  if (mallopt(M_PERTURB, 0x5a) != 1) GTEST_SKIP() << "mallopt(M_PERTURB) is not available (a sanitizer's allocator)";
  Image base(8, 8);
  for (float& x : base.rgba) x = 1.0f;
  const double affine[2][3] = {{-20, 1, 0}, {-20, 0, 1}};                 // base (a, b) = (x - 20, y - 20)
  const double projective[3][3] = {{-20, 1, 0}, {-20, 0, 1}, {1, 0, 0}};  // the same as a homography
  for (int threads : {1, 2}) {
    const Image images[2] = {warp_float(base, affine, 64, 48, threads),
                             warp_float_projective(base, projective, 64, 48, threads)};
    for (const Image& w : images) {
      for (int y = 0; y < w.height; ++y)
        for (int x = 0; x < w.width; ++x) {
          const bool on = x >= 20 && x <= 27 && y >= 20 && y <= 27;  // on the base plane, away from its edge
          const bool off = x < 18 || x > 29 || y < 18 || y > 29;     // beyond the bilinear's reach
          for (int c = 0; c < 4; ++c) {
            if (on) {
              ASSERT_FLOAT_EQ(w.px(x, y)[c], 1.0f) << x << "," << y;
            }
            if (off) {
              ASSERT_EQ(w.px(x, y)[c], 0.0f) << x << "," << y;
            }
          }
        }
    }
  }
}

TEST(HybridCaster, BasePlaneIsWrittenWhateverTheMemoryHeld) {
  // render_hybrid leaves the float base plane unset: FloatPath's bands write every pixel of
  // their rows, the pre-classified path's and the value runs' zero their rows first. With every
  // fresh allocation filled with a non-zero byte, the base plane and image are those of a render
  // whose memory was not (without the zeroing, paths 1 and 2 fail).
  if (mallopt(M_PERTURB, 0) != 1) GTEST_SKIP() << "mallopt(M_PERTURB) is not available (a sanitizer's allocator)";
  for (int path = 0; path < 3; ++path)
    for (int threads : {1, 2}) {
      HybridParams p = params("ramp", 30, 20, 96);
      p.render.threads = threads;
      p.preclassified = path == 1;
      p.render.shading = path != 2;  // path 2: unshaded, with a kept classification: the value runs
      auto render = [&] {
        HybridClassified kept;
        return render_hybrid(neghip(), p, nullptr, path == 2 ? &kept : nullptr);
      };
      const HybridResult clean = render();
      mallopt(M_PERTURB, 0x5a);
      const HybridResult dirty = render();
      mallopt(M_PERTURB, 0);
      const std::string what = "path " + std::to_string(path) + ", " + std::to_string(threads) + " threads";
      EXPECT_EQ(dirty.base.rgba, clean.base.rgba) << what;
      EXPECT_EQ(dirty.image.rgba, clean.image.rgba) << what;
    }
}

}  // namespace
}  // namespace vrw
