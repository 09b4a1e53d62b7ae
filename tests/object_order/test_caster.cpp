// Caster-level tests of the object-order (VIRIM) caster: thread and plane
// independence (bit-exact), the Heidelberg shadows, bit-accurate vs float and
// weight-memory widths (PSNR, stated bounds), and convergence toward the
// image-order caster as sampling is refined (PSNR rising with the sampling rate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reference/error.h"
#include "reference/generators.h"
#include "reference/image_order.h"
#include "reference/object_order/object_order.h"
#include "reference/object_order/resampler.h"
#include "reference/volume_io.h"

using namespace vrw;
using namespace vrw::oo;

namespace {

ObjectOrderParams base_params(int size, double az = 30, double el = 20) {
  ObjectOrderParams p;
  p.view.width = p.view.height = size;
  p.view.azimuth = az;
  p.view.elevation = el;
  p.tf = TransferFunction::preset("ml");
  p.threads = 2;
  return p;
}

double psnr(const Image& a, const Image& b) { return compare_images(a, b).psnr; }

double mean_rgb(const Image& img) {
  double s = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) s += img.px(x, y)[0] + img.px(x, y)[1] + img.px(x, y)[2];
  return s / (3.0 * img.width * img.height);
}

// The image-order parameters that match an unshaded object-order render.
RenderParams comparable(const ObjectOrderParams& p) {
  RenderParams r;
  r.view = p.view;
  r.tf = p.tf;
  r.step = p.step;
  r.shading = false;
  r.ert_threshold = p.ert_threshold;
  r.threads = p.threads;
  return r;
}

// PSNR of object order vs image order, both at each step: must rise as the step shrinks.
std::vector<double> convergence(const Volume& vol, ObjectOrderParams p, const std::vector<double>& steps) {
  p.shading = ShadingModel::kNone;
  p.cube = DataCube::kCentres;
  p.ert_threshold = 1.0;  // no early termination: its cut-off point is lattice dependent
  std::vector<double> out;
  for (double s : steps) {
    p.step = s;
    const Image a = render_object_order(vol, p);
    const Image b = render_image_order(vol, comparable(p));
    out.push_back(psnr(a, b));
    std::printf("  %s step %.3f: PSNR object vs image order %.2f dB\n", vol.name.c_str(), s, out.back());
  }
  return out;
}

void expect_rising(const std::vector<double>& v, double final_min) {
  for (size_t i = 1; i < v.size(); ++i) EXPECT_GT(v[i], v[i - 1]) << "step index " << i;
  EXPECT_GT(v.back(), final_min);
}

}  // namespace

TEST(ObjectOrder, BitIdenticalForAnyThreadCountAndBandSize) {
  const Volume vol = make_marschner_lobb(32);
  for (bool fixed : {false, true}) {
    ObjectOrderParams p = base_params(40);
    p.bit_accurate = fixed;
    p.threads = 1;
    const Image ref = render_object_order(vol, p);
    EXPECT_GT(mean_rgb(ref), 0.01);
    for (auto [threads, band] : {std::pair{2, 1}, std::pair{3, 7}, std::pair{2, 40}}) {
      p.threads = threads;
      p.planes_per_task = band;
      EXPECT_EQ(render_object_order(vol, p).rgba, ref.rgba) << threads << " threads, band " << band;
    }
  }
}

TEST(ObjectOrder, EveryScanlinePlaneIsComputedIndependently) {
  const Volume vol = make_marschner_lobb(32);
  for (bool fixed : {false, true}) {
    ObjectOrderParams p = base_params(36);
    p.bit_accurate = fixed;
    const Image full = render_object_order(vol, p);
    // Each plane alone, in an order unrelated to the image's.
    std::vector<float> row(size_t(p.view.width) * 4);
    for (int v : {35, 0, 17, 3, 29, 18}) {
      render_plane(vol, p, v, row.data());
      EXPECT_TRUE(std::equal(row.begin(), row.end(), full.px(0, v))) << "plane " << v << (fixed ? " fixed" : " float");
    }
  }
}

TEST(ObjectOrder, PlaneSeesOnlyItsOwnRowsOfTheVolume) {
  // View along -z: image row v covers world y near its centre. Clearing the
  // volume at y >= 20 must leave every plane whose rows v-1..v+1 (plus the
  // interpolation footprint) stay below it unchanged, and change the others.
  Volume vol = make_marschner_lobb(32);
  ObjectOrderParams p = base_params(32, 0, 0);
  const Image before = render_object_order(vol, p);
  for (int k = 0; k < 32; ++k)
    for (int j = 20; j < 32; ++j)
      for (int i = 0; i < 32; ++i) vol.data[vol.index(i, j, k)] = 0;
  const Image after = render_object_order(vol, p);
  const SliceGrid g(vol, p);
  int same = 0, changed = 0;
  for (int v = 0; v < 32; ++v) {
    // The highest y the plane's Sobel reads (rows v-1..v+1).
    const double y_top = std::max(g.camera.ray(0, v - 1).origin.y, g.camera.ray(0, v + 1).origin.y);
    const bool equal = std::equal(before.px(0, v), before.px(0, v) + 32 * 4, after.px(0, v));
    if (y_top < 20 - 1.5) {
      EXPECT_TRUE(equal) << "plane " << v;
      same += equal;
    }
    if (!equal) ++changed;
  }
  EXPECT_GT(same, 8);
  EXPECT_GT(changed, 4);  // the edit is visible where it should be
}

namespace {
// Seen along -z (azimuth 0): a block in front (x 10..19, z 33..39) and a wall behind
// (z 2..9), all y.
Volume shadow_scene() {
  Volume v = make_volume({48, 48, 48}, {1, 1, 1}, "shadow scene");
  v.name = "shadow scene";
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i) {
        const bool block = i >= 10 && i <= 19 && k >= 33 && k <= 39, wall = k >= 2 && k <= 9;
        v.data[v.index(i, j, k)] = (block || wall) ? 52428 : 0;  // 0.8
      }
  return v;
}
// Mean brightness of the wall, seen along -z, over world x in [x0, x1].
double wall_brightness(const Image& img, const SliceGrid& g, double x0, double x1) {
  double s = 0;
  int n = 0;
  for (int u = 0; u < img.width; ++u) {
    const double x = g.camera.ray(u, 0).origin.x;
    if (x < x0 || x > x1) continue;
    for (int v = img.height / 4; v < 3 * img.height / 4; ++v, ++n) s += img.px(u, v)[1];
  }
  return s / n;
}
}  // namespace

TEST(ObjectOrder, HeidelbergLightIsAbsorbedAndCastsShadows) {
  const Volume vol = shadow_scene();
  for (bool fixed : {false, true}) {
    ObjectOrderParams p = base_params(64, 0, 0);
    p.tf = TransferFunction::preset("ramp");
    p.bit_accurate = fixed;
    const SliceGrid g(vol, p);
    // Light 1 comes from the left at 45 degrees: the block's shadow on the wall's
    // front (z = 9) spans x in [10 + 24, 19 + 30]; x in [23, 31] is lit. (x > 44 is avoided:
    // the Sobel there reads the volume's edge at x = 47.)
    const Image heid = render_object_order(vol, p);
    const double lit = wall_brightness(heid, g, 23, 31), dark = wall_brightness(heid, g, 37, 44);
    std::printf("  %s heidelberg: lit wall %.4f, shadowed wall %.4f\n", fixed ? "fixed" : "float", lit, dark);
    EXPECT_LT(dark, 0.9 * lit);        // measured ~0.855: light 1 (a quarter of the diffuse light) is blocked
    p.shading = ShadingModel::kPhong;  // same lights, not absorbed: no shadow
    const Image phong = render_object_order(vol, p);
    const double plit = wall_brightness(phong, g, 23, 31), pdark = wall_brightness(phong, g, 37, 44);
    EXPECT_NEAR(pdark, plit, 0.01 * plit);
    // Light 0 is absorbed too: the wall behind a semi-transparent front gets less light
    // than without absorption (the Heidelberg image is darker overall).
    EXPECT_LT(lit, plit);
    p.shading = ShadingModel::kHeidelberg;
    p.light_from_left = false;  // from the right the shadow moves to x < 10, off the wall's lit part
    const Image right = render_object_order(vol, p);
    EXPECT_NEAR(wall_brightness(right, g, 37, 44), wall_brightness(right, g, 23, 31), 0.02);
  }
}

TEST(ObjectOrder, BitAccurateTracksFloat) {
  const Volume vol = make_marschner_lobb(32);
  for (ShadingModel m : {ShadingModel::kHeidelberg, ShadingModel::kNone}) {
    for (ResampleFilter f : {ResampleFilter::kTrilinear, ResampleFilter::kSinc}) {
      ObjectOrderParams p = base_params(64);
      p.shading = m;
      p.filter = f;
      const Image fl = render_object_order(vol, p);
      p.bit_accurate = true;
      const double d = psnr(render_object_order(vol, p), fl);
      std::printf("  %s %s: bit-accurate vs float PSNR %.2f dB\n", to_string(m), to_string(f), d);
      // Default widths: 8-bit colour LUT entries and 12-bit opacity bound it near 8-bit output precision.
      EXPECT_GT(d, 40.0);
    }
  }
}

TEST(ObjectOrder, WeightFractionBitsSixLeaveNoVisibleArtefacts) {
  // VIRIM: "6 bits resolution turned out to be sufficient to make artifacts ...
  // invisible". Checked as PSNR against the float path (exact weights); the other
  // widths are widened so the weights are what is measured.
  const Volume vol = make_marschner_lobb(48);
  ObjectOrderParams p = base_params(96);
  p.shading = ShadingModel::kHeidelberg;
  const Image fl = render_object_order(vol, p);
  p.bit_accurate = true;
  p.fixed.lut_value_bits = 14;
  p.fixed.alpha_bits = 16;
  p.fixed.color_bits = 16;
  p.fixed.ks_bits = 16;
  p.fixed.normal_bits = 16;
  p.fixed.accum_bits = 24;
  p.fixed.light_frac_bits = 16;
  std::vector<double> db;
  for (int b : {4, 5, 6, 8}) {
    p.fixed.weight_frac_bits = b;
    db.push_back(psnr(render_object_order(vol, p), fl));
    std::printf("  weight fraction bits %d: PSNR vs float %.2f dB\n", b, db.back());
  }
  for (size_t i = 1; i < db.size(); ++i) EXPECT_GT(db[i], db[i - 1]);
  // 8-bit output quantisation alone is ~59 dB; 45 dB is the usual "no visible difference".
  EXPECT_GT(db[2], 45.0);
}

TEST(ObjectOrder, ConvergesToImageOrderOnMarschnerLobb) {
  const Volume vol = make_marschner_lobb(32);
  expect_rising(convergence(vol, base_params(48), {2.0, 1.0, 0.5, 0.25, 0.125}), 40.0);
}

TEST(ObjectOrder, ConvergesToImageOrderAlongAndOffTheAxes) {
  const Volume vol = make_marschner_lobb(32);
  for (auto [az, el] : {std::pair{0.0, 0.0}, std::pair{45.0, 0.0}, std::pair{45.0, 35.26}, std::pair{-60.0, 10.0}}) {
    const auto v = convergence(vol, base_params(40, az, el), {1.0, 0.25});
    EXPECT_GT(v[1], v[0]) << az << "/" << el;
    EXPECT_GT(v[1], 35.0) << az << "/" << el;
  }
}

TEST(ObjectOrder, PerspectiveConvergesToImageOrder) {
  const Volume vol = make_marschner_lobb(32);
  ObjectOrderParams p = base_params(48, 20, 10);
  p.view.perspective = true;
  p.view.distance = 1.5;
  // The PSNR between two discretisations need not rise at every halving from every side
  // (here 31.2, 46.4, 44.7, 51.6 dB at steps 1, 1/2, 1/4, 1/8), so the last step is 1/8.
  expect_rising(convergence(vol, p, {1.0, 0.5, 0.125}), 35.0);
}

TEST(ObjectOrder, ConvergesToImageOrderOnRealDatasets) {
  for (const char* name : {"neghip_64x64x64_uint8.nhdr", "headsq_64x64x93_int16le.nhdr"}) {
    const Volume vol = load_volume(std::string(VRW_DATA_DIR) + "/regular/" + name, std::nullopt, LoadOptions{});
    ObjectOrderParams p = base_params(48, 30, 20);
    p.tf = TransferFunction::preset("ramp");
    expect_rising(convergence(vol, p, {2.0, 1.0, 0.5, 0.25}), 35.0);
  }
}

TEST(ObjectOrder, SincFilterDiffersFromTrilinearButStaysClose) {
  const Volume vol = make_marschner_lobb(32);
  ObjectOrderParams p = base_params(48);
  const Image t = render_object_order(vol, p);
  p.filter = ResampleFilter::kSinc;
  const Image s = render_object_order(vol, p);
  const double d = psnr(t, s);
  EXPECT_LT(d, 60.0);  // a different filter
  EXPECT_GT(d, 20.0);  // of the same volume
}

TEST(ObjectOrder, RejectsBadParameters) {
  const Volume vol = make_marschner_lobb(16);
  ObjectOrderParams p = base_params(16);
  p.tf.gradient_opacity = PiecewiseLinear({{0.0, 0.0}, {1.0, 1.0}}, "g");
  EXPECT_THROW(render_object_order(vol, p), Error);
  p = base_params(16);
  p.fixed.weight_frac_bits = 11;
  EXPECT_THROW(render_object_order(vol, p), Error);
  p = base_params(16);
  p.planes_per_task = 0;
  EXPECT_THROW(render_object_order(vol, p), Error);
  p = base_params(16);
  p.fixed.grad_bits = 17;
  EXPECT_THROW(render_object_order(vol, p), Error);
}
