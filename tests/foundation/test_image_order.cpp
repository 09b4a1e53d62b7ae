// The golden image-order caster against closed-form images, on hand-made
// cases for each projection scheme, gradients on linear fields, thread-count
// independence, and the bit-accurate datapath against the float path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <malloc.h>

#include "reference/block_range.h"
#include "reference/error.h"
#include "reference/generators.h"
#include "reference/image_order.h"
#include "reference/image_order_fixed.h"
#include "reference/volume_io.h"

using namespace vrw;

namespace {

RenderParams unshaded(int w, int h) {
  RenderParams p;
  p.view.width = w;
  p.view.height = h;
  p.shading = false;
  p.threads = 2;
  return p;
}

// Samples of the ray through image centre at azimuth 180 (looking along +z), by the
// camera convention: origin plane at z = ext_z/2 - D, samples at t = k*step.
std::vector<double> axis_ray_sample_z(const Volume& v, double step) {
  const auto e = v.extent();
  const double D = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  const double z0 = e[2] / 2 - D;
  std::vector<double> z;
  for (long k = long(std::ceil((0 - z0) / step)); z0 + k * step <= e[2]; ++k) z.push_back(z0 + k * step);
  return z;
}

}  // namespace

// A constant slab seen along its normal: A = 1 - (1-a)^(N*step) for N samples
// of step-corrected opacity, which tends to 1 - (1-a)^L for a slab of length L.
TEST(ImageOrder, ConstantSlabClosedForm) {
  const Volume v = make_slab(33, 0.5, 0, 32);
  for (bool fixed : {false, true}) {
    for (double step : {0.5, 0.25, 1.0}) {
      RenderParams p = unshaded(33, 33);
      p.view.azimuth = 180;  // along +z (axis_ray_sample_z)
      p.tf.opacity = PiecewiseLinear(0.3);
      p.tf.color = {PiecewiseLinear(1.0), PiecewiseLinear(1.0), PiecewiseLinear(1.0)};
      p.ert_threshold = 1.0;
      p.step = step;
      p.bit_accurate = fixed;
      const Image img = render_image_order(v, p);
      const size_t N = axis_ray_sample_z(v, step).size();
      const double want = 1 - std::pow(1 - 0.3, double(N) * step);
      const double L = 32;
      // Float: single-precision accumulation over <= 129 samples. Bit-accurate:
      // 12-bit opacity entries (error <= 2^-13 per sample) and 16-bit
      // accumulators rounding once per sample bound the error by 0.01.
      const double tol = fixed ? 0.01 : 2e-5;
      for (int u : {10, 16, 22}) {
        const float* px = img.px(u, 16);
        EXPECT_NEAR(px[3], want, tol) << "step " << step << " fixed " << fixed;
        EXPECT_NEAR(px[0], want, tol);  // colour 1, premultiplied
        // Continuous form: within one sample's opacity of 1-(1-a)^L.
        EXPECT_NEAR(px[3], 1 - std::pow(0.7, L), 1 - std::pow(0.7, step) + tol);
      }
    }
  }
}

TEST(ImageOrder, MipOfOneBrightVoxel) {
  const Volume v = make_point(33, 16, 16, 16);
  for (bool fixed : {false, true}) {
    RenderParams p = unshaded(65, 65);
    p.projection = Projection::kMip;
    p.step = 0.5;
    p.bit_accurate = fixed;
    const Image img = render_image_order(v, p);
    const float centre = img.px(32, 32)[0];
    // The nearest sample along z is within step/2 of the voxel; tri-linear
    // falls off linearly, so the maximum is at least 1 - step/2.
    EXPECT_GE(centre, 0.75f);
    EXPECT_LE(centre, 1.0f);
    float maxv = 0;
    for (int y = 0; y < 65; ++y)
      for (int x = 0; x < 65; ++x) {
        maxv = std::max(maxv, img.px(x, y)[0]);
        // Pixel pitch is D/65 = 0.853 voxels: pixels two away are > 1 voxel off-axis.
        if (std::abs(x - 32) >= 2 || std::abs(y - 32) >= 2) {
          EXPECT_EQ(img.px(x, y)[0], 0.0f) << x << "," << y;
        }
      }
    EXPECT_EQ(maxv, centre);
  }
}

// The camera is vtkCamera's: at azimuth = elevation = 0 it looks along -z with +x right and
// +y up; azimuth turns it about the view-up toward +x, elevation raises it; a view-up along z
// starts it on -y. The basis for a few views, then an image: a bright cube at high x and high
// y shows in the top-right quarter at the default view (an upside-down or mirrored camera
// puts it elsewhere).
TEST(ImageOrder, ViewConventionIsVtks) {
  const Volume v = make_slab(33, 0.5, 0, 32);
  auto basis = [&](double az, double el, Vec3 up = {0, 1, 0}) {
    ViewParams view;
    view.azimuth = az, view.elevation = el, view.view_up = up;
    return Camera(v, view);
  };
  auto expect_vec = [](Vec3 got, Vec3 want, const char* what) {
    EXPECT_NEAR(got.x, want.x, 1e-12) << what;
    EXPECT_NEAR(got.y, want.y, 1e-12) << what;
    EXPECT_NEAR(got.z, want.z, 1e-12) << what;
  };
  Camera c = basis(0, 0);
  expect_vec(c.forward(), {0, 0, -1}, "forward at 0,0");
  expect_vec(c.right(), {1, 0, 0}, "right at 0,0");
  expect_vec(c.down(), {0, -1, 0}, "down at 0,0");
  c = basis(90, 0);  // the camera has moved to +x
  expect_vec(c.forward(), {-1, 0, 0}, "forward at 90,0");
  expect_vec(c.right(), {0, 0, -1}, "right at 90,0");
  c = basis(0, 90);  // above, looking down
  expect_vec(c.forward(), {0, -1, 0}, "forward at 0,90");
  expect_vec(c.down(), {0, 0, 1}, "down at 0,90");
  c = basis(0, 0, {0, 0, 1});  // ParaView's "+Y" view
  expect_vec(c.forward(), {0, 1, 0}, "forward, z up");
  expect_vec(c.down(), {0, 0, -1}, "down, z up");
  c = basis(30, 20);
  const double a = 30 * M_PI / 180, e = 20 * M_PI / 180;
  expect_vec(c.forward(), {-std::sin(a) * std::cos(e), -std::sin(e), -std::cos(a) * std::cos(e)}, "forward 30,20");

  Volume cube = make_volume({32, 32, 32}, {1, 1, 1}, "cube");
  for (int k = 12; k < 20; ++k)
    for (int j = 22; j < 30; ++j)
      for (int i = 22; i < 30; ++i) cube.data[cube.index(i, j, k)] = 65535;
  RenderParams p = unshaded(64, 64);
  p.projection = Projection::kMip;
  const Image img = render_image_order(cube, p);
  double quarter[2][2] = {{0, 0}, {0, 0}};  // [top/bottom][left/right]
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) quarter[y >= 32][x >= 32] += img.px(x, y)[0];
  EXPECT_GT(quarter[0][1], 0);
  EXPECT_EQ(quarter[0][0] + quarter[1][0] + quarter[1][1], 0) << "the cube is not only top right";
}

TEST(ImageOrder, SphereSilhouette) {
  const double R = 20;
  const Volume v = make_sphere(64, R);
  for (bool perspective : {false, true}) {
    RenderParams p = unshaded(128, 128);
    p.view.perspective = perspective;
    p.view.azimuth = 37;
    p.view.elevation = -21;
    p.tf.opacity = PiecewiseLinear({{0, 0}, {0.45, 0}, {0.55, 1}, {1, 1}}, "step");
    const Image img = render_image_order(v, p);
    const Camera cam(v, p.view);
    const double ps = cam.pixel_size();
    long covered = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) {
        const float a = img.px(x, y)[3];
        covered += a > 0.5f;
        if (!perspective) {
          const double r = std::hypot((x + 0.5 - 64) * ps, (y + 0.5 - 64) * ps);
          if (r < R - 1.5) {
            EXPECT_GT(a, 0.99f) << x << "," << y;
          }
          if (r > R + 1.5) {
            EXPECT_EQ(a, 0.0f) << x << "," << y;
          }
        }
      }
    const double area = covered * ps * ps;
    if (!perspective) {
      EXPECT_NEAR(area, M_PI * R * R, 0.03 * M_PI * R * R);
    } else {
      // Eye at 2 diagonals: the silhouette of a sphere seen from distance d
      // has angular radius asin(R/d); on the plane through the centre that is
      // R / sqrt(1 - (R/d)^2), slightly larger than R.
      const double d = 2 * cam.diagonal();
      const double Rp = R / std::sqrt(1 - (R / d) * (R / d));
      EXPECT_NEAR(area, M_PI * Rp * Rp, 0.04 * M_PI * Rp * Rp);
      EXPECT_GT(area, M_PI * R * R);
    }
  }
}

TEST(ImageOrder, GradientsExactOnLinearFields) {
  Volume v = make_volume({16, 16, 16}, {1, 1, 1}, "linear");
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) v.data[v.index(i, j, k)] = uint16_t(1000 + 300 * i + 200 * j + 100 * k);
  const Vec3 want{300 / 65535.0, 200 / 65535.0, 100 / 65535.0};
  for (GradientMode m : {GradientMode::kFast, GradientMode::kCentral4, GradientMode::kStencil7}) {
    for (int n = 0; n < 50; ++n) {
      const Vec3 p{2.0 + (n * 0.37) - 10 * std::floor(n * 0.037), 2.5 + std::fmod(n * 0.91, 9.0),
                   3.0 + std::fmod(n * 1.37, 8.5)};
      const Vec3 g = gradient_float(v, m, p);
      EXPECT_NEAR(g.x, want.x, 2e-7) << to_string(m);
      EXPECT_NEAR(g.y, want.y, 2e-7) << to_string(m);
      EXPECT_NEAR(g.z, want.z, 2e-7) << to_string(m);
      EXPECT_NEAR(sample_float(v, p), (1000 + 300 * p.x + 200 * p.y + 100 * p.z) / 65535.0, 1e-6);
    }
  }
}

// Two slabs along z: value 0.4 (red) from the front face to z=8, value 0.8
// (blue) from z=20 to the back face, seen along +z (azimuth 180). Samples at the
// faces lie fully inside.
struct TwoSlabs : testing::TestWithParam<bool> {
  Volume v = make_volume({32, 32, 32}, {1, 1, 1}, "two-slabs");
  RenderParams p = unshaded(32, 32);
  void SetUp() override {
    for (int k = 0; k < 32; ++k)
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i)
          v.data[v.index(i, j, k)] = k <= 8    ? uint16_t(std::lround(0.4 * 65535))
                                     : k >= 20 ? uint16_t(std::lround(0.8 * 65535))
                                               : 0;
    p.tf.opacity = PiecewiseLinear({{0, 0}, {0.3, 0}, {0.35, 1}, {1, 1}}, "opacity");
    p.tf.color = {PiecewiseLinear({{0.45, 1}, {0.55, 0}}, "r"), PiecewiseLinear(0.0),
                  PiecewiseLinear({{0.45, 0}, {0.55, 1}}, "b")};
    p.bit_accurate = GetParam();
    p.view.azimuth = 180;
  }
  // Independent profile along z of the tri-linear interpolant on this volume.
  static double profile(double z) {
    auto vox = [](int k) { return k < 0 || k > 31 ? 0.0 : (k <= 8 ? 0.4 : (k >= 20 ? 0.8 : 0.0)); };
    const int k = int(std::floor(z));
    const double f = z - k;
    return vox(k) * (1 - f) + vox(k + 1) * f;
  }
};

TEST_P(TwoSlabs, Mip) {
  p.projection = Projection::kMip;
  const Image img = render_image_order(v, p);
  EXPECT_NEAR(img.px(16, 16)[0], 0.8, 2e-5);
}

TEST_P(TwoSlabs, FirstAndLastOpaque) {
  p.projection = Projection::kFirstOpaque;
  Image img = render_image_order(v, p);
  EXPECT_FLOAT_EQ(img.px(16, 16)[0], 1.0f);
  EXPECT_FLOAT_EQ(img.px(16, 16)[2], 0.0f);
  EXPECT_FLOAT_EQ(img.px(16, 16)[3], 1.0f);
  p.projection = Projection::kLastOpaque;
  img = render_image_order(v, p);
  EXPECT_FLOAT_EQ(img.px(16, 16)[0], 0.0f);
  EXPECT_FLOAT_EQ(img.px(16, 16)[2], 1.0f);
}

TEST_P(TwoSlabs, WeightedSum) {
  p.projection = Projection::kWeightedSum;
  p.xray_gain = 2.0;
  const Image img = render_image_order(v, p);
  double sum = 0;
  for (double z : axis_ray_sample_z(v, p.step)) sum += profile(z);
  const double D = std::sqrt(3.0) * 31;
  const double want = 2.0 * sum * p.step / D;
  EXPECT_NEAR(img.px(16, 16)[0], want, p.bit_accurate ? 1e-3 : 1e-5);
}

TEST_P(TwoSlabs, CompositeFrontSlabHidesBackSlab) {
  RenderStats st;
  const Image img = render_image_order(v, p, &st);
  const float* px = img.px(16, 16);
  EXPECT_GT(px[3], 0.99f);
  EXPECT_GT(px[0], 0.98f);
  EXPECT_LT(px[2], 1e-3f);
  EXPECT_EQ(st.early_terminated, st.rays);  // every ray saturates in the front slab
}

INSTANTIATE_TEST_SUITE_P(FloatAndBitAccurate, TwoSlabs, testing::Bool());

TEST(ImageOrder, BitIdenticalForAnyThreadCount) {
  const Volume v = make_marschner_lobb(48);
  for (bool fixed : {false, true}) {
    RenderParams p;
    p.view.width = p.view.height = 96;
    p.view.azimuth = 30;
    p.view.elevation = 20;
    p.tf = TransferFunction::preset("ml");
    p.bit_accurate = fixed;
    p.threads = 1;
    const Image a = render_image_order(v, p);
    p.threads = 2;
    const Image b = render_image_order(v, p);
    p.threads = 5;
    const Image c = render_image_order(v, p);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.rgba.data(), c.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  }
}

// What the default widths cost on Marschner-Lobb, shaded, in all three
// gradient modes: the bit-accurate image stays within 40 dB of the float one
// (measured about 50 dB; see the issue note), and narrowing widths costs PSNR.
TEST(ImageOrder, BitAccurateVsFloatPsnr) {
  const Volume v = make_marschner_lobb(64);
  RenderParams p;
  p.view.width = p.view.height = 128;
  p.view.azimuth = 30;
  p.view.elevation = 20;
  p.tf = TransferFunction::preset("ml");
  for (GradientMode m : {GradientMode::kFast, GradientMode::kCentral4, GradientMode::kStencil7}) {
    p.gradient = m;
    p.bit_accurate = false;
    const Image f = render_image_order(v, p);
    p.bit_accurate = true;
    p.fixed = FixedPointConfig{};
    const double psnr = compare_images(render_image_order(v, p), f).psnr;
    EXPECT_GT(psnr, 40.0) << to_string(m);
    p.fixed.weight_bits = 3;
    p.fixed.normal_bits = 6;
    const double coarse = compare_images(render_image_order(v, p), f).psnr;
    EXPECT_LT(coarse, psnr - 3) << to_string(m);
  }
}

TEST(ImageOrder, LightsDepthCueAndValidation) {
  const Volume v = make_marschner_lobb(32);
  RenderParams p;
  p.view.width = p.view.height = 48;
  p.tf = TransferFunction::preset("ml");
  auto total = [&](const RenderParams& q) {
    const Image img = render_image_order(v, q);
    double s = 0;
    for (size_t i = 0; i < img.rgba.size(); i += 4) s += img.rgba[i];
    return s;
  };
  for (bool fixed : {false, true}) {
    p.bit_accurate = fixed;
    const double base = total(p);
    RenderParams q = p;
    q.depth_cue = 0.8;
    EXPECT_LT(total(q), base * 0.9);  // depth cueing darkens
    q = p;
    q.lights = {Light{{1, 1, -2}, 1.0}};
    EXPECT_NE(total(q), base);  // the light moved
    q.lights.assign(4, Light{});
    EXPECT_GT(total(q), base);  // four lights are brighter than one
  }
  p.lights.assign(5, Light{});
  EXPECT_THROW(render_image_order(v, p), Error);
  p.lights.assign(1, Light{});
  p.step = 0;
  EXPECT_THROW(render_image_order(v, p), Error);
  p.step = 0.5;
  p.fixed.weight_bits = 30;
  p.bit_accurate = true;
  EXPECT_THROW(render_image_order(v, p), Error);
}

// The 64x64 views the exactness tests below render: elevation a third of the
// azimuth, perspective at 210 degrees.
namespace {
RenderParams exactness_view(double az) {
  RenderParams p;
  p.view.width = p.view.height = 64;
  p.view.azimuth = az;
  p.view.elevation = az / 3;
  p.view.perspective = az == 210.0;
  return p;
}
}  // namespace

// Empty-space leaping only skips samples whose opacity is exactly zero, so
// images with and without it are bit-identical, in every view and scheme.
TEST(ImageOrder, SpaceLeapingNeverChangesTheImage) {
  const Volume ml = make_marschner_lobb(40);
  const Volume neg = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  for (const Volume* v : {&ml, &neg}) {
    for (double az : {0.0, 33.0, 45.0, 90.0, 210.0}) {
      for (Projection pr : {Projection::kComposite, Projection::kFirstOpaque, Projection::kLastOpaque}) {
        RenderParams p = exactness_view(az);
        p.projection = pr;
        p.tf = TransferFunction::preset(v == &ml ? "ml" : "ramp");
        RenderStats with, without;
        const Image a = render_image_order(*v, p, &with);
        p.space_leaping = false;
        const Image b = render_image_order(*v, p, &without);
        EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0) << az;
        EXPECT_GT(with.skipped, 0) << az;  // the leap did skip something
        EXPECT_EQ(without.skipped, 0);
      }
    }
  }
}

// Four samples at once (SSE2 lanes) compute each sample's arithmetic exactly as
// one at a time does, and composite the lanes in order: images and every
// counter are bit-identical, for every gradient source (the cache, each mode on
// the fly: central4 and fast in the lanes, stencil7 one lane at a time), voxel type (the uint8 copy and 16-bit data),
// view, light set and opacity rule, at the volume's faces too.
TEST(ImageOrder, FourLanesNeverChangeTheImage) {
  const Volume ml = make_marschner_lobb(40);
  const Volume neg = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  struct Case {
    const Volume* v;
    double az;
    bool shading;
    GradientMode g;
    bool cache, grad_opacity, two_lights, cue;
  };
  const Case cases[] = {
      {&neg, 0, true, GradientMode::kCentral4, true, false, false, false},
      {&neg, 33, true, GradientMode::kCentral4, true, false, true, true},
      {&neg, 210, true, GradientMode::kCentral4, true, true, false, false},
      {&neg, 33, false, GradientMode::kCentral4, false, false, false, false},
      {&neg, 33, true, GradientMode::kCentral4, false, false, false, false},
      {&neg, 210, true, GradientMode::kCentral4, false, true, true, true},
      {&neg, 33, false, GradientMode::kCentral4, true, true, false, true},
      {&neg, 45, true, GradientMode::kFast, false, false, false, false},
      {&neg, 90, true, GradientMode::kStencil7, false, true, true, false},
      {&ml, 33, true, GradientMode::kCentral4, false, false, false, false},
      {&ml, 210, false, GradientMode::kCentral4, false, false, false, true},
      {&ml, 0, true, GradientMode::kFast, false, true, false, false},
  };
  for (const Case& c : cases) {
    RenderParams p = exactness_view(c.az);
    p.tf = TransferFunction::preset(c.v == &ml ? "ml" : "ramp");
    p.shading = c.shading;
    p.gradient = c.g;
    p.gradient_cache = c.cache;
    if (c.grad_opacity) p.tf.gradient_opacity = PiecewiseLinear({{0.0, 0.2}, {0.3, 1.0}}, "gradient opacity");
    if (c.two_lights) p.lights = {Light{}, Light{{1, 0, -2}, 0.5}};
    if (c.cue) p.depth_cue = 0.6;
    p.ert_threshold = c.az == 45 ? 0.5 : 0.99;
    RenderStats with, without;
    VolumeAccel a1, a2;
    const Image a = render_image_order(*c.v, p, &with, &a1);
    p.four_lanes = false;
    const Image b = render_image_order(*c.v, p, &without, &a2);
    const std::string what = "az " + std::to_string(c.az) + " shading " + std::to_string(c.shading);
    EXPECT_EQ(c.cache, !a1.grad3.empty()) << what;
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0) << what;
    EXPECT_EQ(with.samples, without.samples) << what;
    EXPECT_EQ(with.skipped, without.skipped) << what;
    EXPECT_EQ(with.early_terminated, without.early_terminated) << what;
    EXPECT_GT(with.samples, 0) << what;
  }
}

// Block ranges against brute force: block a along an axis spans voxels
// [4a, min(n-1, 4a+4)], on sizes that are not multiples of 4 and with any
// thread count.
TEST(ImageOrder, BlockMinMaxMatchesBruteForce) {
  Volume v;
  v.dims = {13, 10, 7};
  v.data.resize(v.voxel_count());
  uint32_t x = 12345;
  for (auto& d : v.data) d = uint16_t((x = x * 1103515245u + 12345u) >> 16);
  for (int threads : {1, 3}) {
    std::vector<uint16_t> lo, hi;
    block_min_max(v, threads, lo, hi);
    const int bx = block_count(13), by = block_count(10), bz = block_count(7);
    ASSERT_EQ(lo.size(), size_t(bx) * by * bz);
    for (int c = 0; c < bz; ++c)
      for (int b = 0; b < by; ++b)
        for (int a = 0; a < bx; ++a) {
          uint16_t l = 65535, h = 0;
          for (int k = 4 * c; k <= std::min(6, 4 * c + 4); ++k)
            for (int j = 4 * b; j <= std::min(9, 4 * b + 4); ++j)
              for (int i = 4 * a; i <= std::min(12, 4 * a + 4); ++i) {
                l = std::min(l, v.at(i, j, k));
                h = std::max(h, v.at(i, j, k));
              }
          const size_t n = (size_t(c) * by + b) * bx + a;
          EXPECT_EQ(lo[n], l) << a << " " << b << " " << c;
          EXPECT_EQ(hi[n], h) << a << " " << b << " " << c;
        }
  }
}

// The space-leaping table an accelerator keeps across frames is reused only for a transfer
// function with the same transparent values: a frame after a TF change leaps by its own
// table (the same image and counts as a fresh accelerator's), and one after a change of
// colour alone keeps the table it had.
TEST(ImageOrder, LeapTableKeptAcrossFramesFollowsTheTransferFunction) {
  const Volume neg = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  RenderParams p = exactness_view(33.0);
  p.shading = false;
  const TransferFunction narrow = TransferFunction::preset("ramp");
  TransferFunction wide_tf = narrow;  // opaque from much lower values: fewer empty blocks
  wide_tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.05, 0.0}, {1.0, 0.8}}, "test opacity");
  const TransferFunction& wide = wide_tf;
  VolumeAccel kept;
  p.tf = narrow;
  RenderStats first;
  render_image_order(neg, p, &first, &kept);
  const std::vector<int8_t> narrow_table = kept.leap.level;
  ASSERT_FALSE(narrow_table.empty());
  for (const TransferFunction* tf : {&wide, &narrow}) {
    p.tf = *tf;
    RenderStats a, b;
    VolumeAccel fresh;
    const Image ia = render_image_order(neg, p, &a, &kept), ib = render_image_order(neg, p, &b, &fresh);
    EXPECT_EQ(std::memcmp(ia.rgba.data(), ib.rgba.data(), ia.rgba.size() * sizeof(float)), 0);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.skipped, b.skipped);
    EXPECT_EQ(kept.leap.level, fresh.leap.level);
    if (tf == &wide) {
      EXPECT_NE(kept.leap.level, narrow_table) << "the two TFs leap alike: no test";
    }
  }
  EXPECT_EQ(kept.leap.level, narrow_table);
  // A colour change alone keeps the table (the same transparent values): a table marked
  // "nothing empty" is then used as it is, and the frame leaps over nothing.
  std::fill(kept.leap.level.begin(), kept.leap.level.end(), int8_t(-1));
  p.tf.color[0] = PiecewiseLinear({{0.0, 0.3}, {1.0, 0.9}}, "test red");
  RenderStats reused;
  render_image_order(neg, p, &reused, &kept);
  EXPECT_EQ(reused.skipped, 0);
  EXPECT_GT(first.skipped, 0);
  // An opacity change makes it again.
  p.tf.opacity = wide.opacity;
  RenderStats remade, fresh_wide;
  render_image_order(neg, p, &remade, &kept);
  VolumeAccel fresh;
  render_image_order(neg, p, &fresh_wide, &fresh);
  EXPECT_EQ(remade.skipped, fresh_wide.skipped);
  EXPECT_GT(remade.skipped, 0);
}

// The gradient cache holds the same central differences gradient_raw computes,
// so shaded images (and gradient-opacity ones) are bit-identical with and
// without it, at the volume's faces too (cells there take the uncached path), also on a
// volume whose rows are no multiple of the cache build's four voxels.
TEST(ImageOrder, GradientCacheNeverChangesTheImage) {
  const Volume whole = load_volume(std::string(VRW_DATA_DIR) + "/regular/neghip_64x64x64_uint8.nhdr");
  Volume odd = whole;  // 61 x 62 x 59 of it
  odd.dims = {61, 62, 59};
  odd.data.clear();
  for (int k = 0; k < 59; ++k)
    for (int j = 0; j < 62; ++j)
      for (int i = 0; i < 61; ++i) odd.data.push_back(whole.at(i, j, k));
  for (const Volume* vol : {&whole, static_cast<const Volume*>(&odd)})
    for (double az : {0.0, 33.0, 210.0}) {
      const Volume& neg = *vol;
      for (bool shading : {true, false}) {
        RenderParams p = exactness_view(az);
        p.shading = shading;
        p.tf = TransferFunction::preset("ramp");
        if (!shading) p.tf.gradient_opacity = PiecewiseLinear({{0.0, 0.2}, {0.3, 1.0}}, "gradient opacity");
        VolumeAccel cached;
        const Image a = render_image_order(neg, p, nullptr, &cached);
        ASSERT_EQ(cached.grad3.size(), neg.voxel_count() * 3 + 1) << "the frame built the cache (and its pad)";
        p.gradient_cache = false;
        VolumeAccel plain;
        const Image b = render_image_order(neg, p, nullptr, &plain);
        EXPECT_TRUE(plain.grad3.empty());
        EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
            << neg.dims[0] << " " << az << shading;
      }
    }
}

TEST(ImageOrder, IsqrtIsExact) {
  for (uint64_t x : {0ull, 1ull, 2ull, 3ull, 4ull, 15ull, 16ull, 17ull, 1ull << 40, (1ull << 52) + 12345, ~0ull >> 2}) {
    const uint64_t r = isqrt64(x);
    EXPECT_LE(r * r, x);
    EXPECT_GT((r + 1) * (r + 1), x);
  }
}

// The float path renders into an image it does not zero first (Image::Unset): each tile
// writes every one of its pixels, zeros where no ray can reach the volume. With glibc's
// M_PERTURB every allocation starts filled with a non-zero byte, so a pixel the renderer
// skipped would read as that pattern instead of 0 (the border rows and columns lie outside
// the volume's footprint at this zoom), in the leaping four-lane path (composite) and in the
// one-ray-at-a-time one (mip), orthographic and perspective.
TEST(ImageOrder, EveryPixelIsWrittenWhateverTheMemoryHeld) {
  // Under AddressSanitizer the allocator is its own and mallopt does nothing (it returns 0).
  if (mallopt(M_PERTURB, 0x5a) != 1) GTEST_SKIP() << "mallopt(M_PERTURB) is not available (a sanitizer's allocator)";
  const Volume v = make_sphere(32, 12);
  for (const Projection pr : {Projection::kComposite, Projection::kMip})
    for (const bool persp : {false, true}) {
      RenderParams p = unshaded(72, 56);
      p.tf = TransferFunction::preset("ramp");
      p.projection = pr;
      p.view.zoom = 0.4;
      p.view.perspective = persp;
      const Image img = render_image_order(v, p);
      double inside = 0;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          const float* q = img.px(x, y);
          if (x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1) {
            for (int c = 0; c < 4; ++c) ASSERT_EQ(q[c], 0.0f) << x << "," << y << " " << to_string(pr) << persp;
          }
          inside += q[3];
        }
      EXPECT_GT(inside, 10.0) << to_string(pr) << persp;  // the sphere is there
    }
}
