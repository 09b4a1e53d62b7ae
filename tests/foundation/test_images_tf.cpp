// Images (OIIO write/read/compare, atomic writes) and transfer functions.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "reference/error.h"
#include "reference/generators.h"
#include "reference/image.h"
#include "reference/transfer_function.h"

using namespace vrw;

namespace {
bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}
Image gradient_image(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = img.px(x, y);
      p[0] = float(x) / w;
      p[1] = float(y) / h;
      p[2] = 0.25f;
      p[3] = 1;
    }
  return img;
}
}  // namespace

TEST(Images, PngAndExrRoundTrip) {
  const Image img = gradient_image(40, 30);
  const std::string png = testing::TempDir() + "vrw_rt" + std::to_string(getpid()) + ".png",
                    exr = testing::TempDir() + "vrw_rt" + std::to_string(getpid()) + ".exr";
  write_image(img, png);
  write_image(img, exr);
  const Image a = read_image(png), b = read_image(exr);
  ASSERT_EQ(a.width, 40);
  ASSERT_EQ(a.height, 30);
  const CompareResult ca = compare_images(a, img);
  EXPECT_LE(ca.max_error, 0.5 / 255 + 1e-6);  // 8-bit quantisation only
  const CompareResult cb = compare_images(b, img);
  EXPECT_EQ(cb.max_error, 0.0);  // EXR keeps float exactly
  EXPECT_TRUE(std::isinf(cb.psnr));
  EXPECT_EQ(cb.differing_pixels, 0);
}

TEST(Images, CompareCountsPsnrAndSize) {
  Image a = gradient_image(20, 10), b = a;
  b.px(3, 4)[1] += 0.5f;
  b.px(7, 2)[0] += 0.01f;
  const CompareResult c = compare_images(a, b);
  EXPECT_EQ(c.differing_pixels, 2);
  EXPECT_NEAR(c.max_error, 0.5, 1e-6);
  // PSNR over RGB: MSE = (0.25 + 1e-4) / (200 pixels * 3 channels).
  EXPECT_NEAR(c.psnr, 10 * std::log10(600 / (0.25 + 1e-4)), 0.01);
  EXPECT_EQ(compare_images(a, b, 0.1).differing_pixels, 1);
  EXPECT_THROW(compare_images(a, gradient_image(20, 11)), Error);
}

TEST(Images, FailedWriteLeavesNothing) {
  const Image img = gradient_image(4, 4);
  EXPECT_THROW(write_image(img, "/nonexistent-dir/x.png"), Error);
  const std::string bad = testing::TempDir() + "vrw_bad.unknownext";
  EXPECT_THROW(write_image(img, bad), Error);
  EXPECT_FALSE(exists(bad));
  EXPECT_THROW(check_writable("/nonexistent-dir/x.json"), Error);
}

TEST(TransferFunctions, PiecewiseLinearAndValidation) {
  const PiecewiseLinear f({{0.2, 0.0}, {0.6, 0.8}}, "f");
  EXPECT_DOUBLE_EQ(f(0.0), 0.0);
  EXPECT_DOUBLE_EQ(f(0.4), 0.4);
  EXPECT_DOUBLE_EQ(f(1.0), 0.8);
  EXPECT_THROW(PiecewiseLinear({{0.5, 0.1}, {0.4, 0.2}}, "order"), Error);
  EXPECT_THROW(PiecewiseLinear({{0.5, 0.1}, {0.5, 0.2}}, "dup"), Error);
  EXPECT_THROW(PiecewiseLinear({{1.5, 0.1}}, "range"), Error);
  EXPECT_THROW(PiecewiseLinear({{0.5, 1.1}}, "value"), Error);
  EXPECT_THROW(PiecewiseLinear({{std::nan(""), 0.1}}, "nan"), Error);
}

TEST(TransferFunctions, JsonInNativeUnits) {
  Volume v = make_volume({2, 2, 2}, {1, 1, 1}, "v");
  v.window_lo = 0;
  v.window_hi = 255;
  const auto j = nlohmann::json::parse(R"({"opacity": [[0, 0], [51, 0.5], [255, 1]],
                                          "color": [[0, 1, 0, 0], [255, 0, 0, 1]], "gradient_max": 0.25})");
  const TransferFunction tf = TransferFunction::from_json(j, &v, "tf.json");
  EXPECT_NEAR(tf.opacity(0.2), 0.5, 1e-12);
  EXPECT_NEAR(tf.color[2](1.0), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(tf.gradient_max, 0.25);
  // Round trip through to_json().
  const TransferFunction back = TransferFunction::from_json(tf.to_json(), &v, "back");
  EXPECT_NEAR(back.opacity(0.3), tf.opacity(0.3), 1e-12);
  EXPECT_NEAR(back.color[0](0.5), tf.color[0](0.5), 1e-12);
  EXPECT_THROW(TransferFunction::from_json(nlohmann::json::parse(R"({"opacity": [[300, 0.5]]})"), &v, "t"), Error);
  EXPECT_THROW(TransferFunction::from_json(nlohmann::json::parse(R"({"opacity": [[100, 0.5], [50, 0.2]]})"), &v, "t"),
               Error);
  EXPECT_THROW(TransferFunction::from_json(nlohmann::json::parse(R"({"opacty": []})"), &v, "t"), Error);
  EXPECT_THROW(TransferFunction::preset("nope"), Error);
}
