// Value statistics (vrw info) and the default transfer function derived from
// them: exact on hand-made volumes, and on every real dataset the default shows
// an object rather than a box of noise.
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "reference/histogram.h"
#include "reference/image_order.h"
#include "reference/volume.h"
#include "reference/volume_io.h"

using namespace vrw;

namespace {
// Background noise in [1000, 3000], material in [40000, 50000], half and half.
Volume two_classes() {
  Volume v = make_volume({32, 32, 32}, {1, 1, 1}, "two classes");
  for (size_t i = 0; i < v.data.size(); ++i)
    v.data[i] = uint16_t(i % 2 ? 1000 + (i * 7919) % 2001 : 40000 + (i * 104729) % 10001);
  return v;
}
}  // namespace

TEST(Histogram, RangePercentilesAndBins) {
  Volume v = make_volume({10, 1, 1}, {1, 1, 1}, "ten");
  for (int i = 0; i < 10; ++i) v.data[size_t(i)] = uint16_t(100 * (i + 1));
  const ValueHistogram h(v);
  EXPECT_EQ(h.min(), 100);
  EXPECT_EQ(h.max(), 1000);
  EXPECT_EQ(h.percentile(0.5), 500);  // 5 of 10 voxels are <= 500
  EXPECT_EQ(h.percentile(0.51), 600);
  EXPECT_EQ(h.percentile(1.0), 1000);
  EXPECT_DOUBLE_EQ(h.fraction_at_or_below(300), 0.3);
  const auto bins = h.binned(3);
  EXPECT_EQ(bins[0] + bins[1] + bins[2], 10u);
  EXPECT_EQ(bins[0], 4u);  // 100, 200, 300, 400: the first third of 100..1000 ends at 400.3
}

TEST(Histogram, OtsuSplitsTwoClassesAndTheDefaultHidesTheBackground) {
  const ValueHistogram h(two_classes());
  EXPECT_GE(h.otsu(), 3000);
  EXPECT_LT(h.otsu(), 40000);
  const TransferFunction tf = derive_transfer_function(h);
  EXPECT_EQ(tf.opacity(3000 / 65535.0), 0.0) << "the noise must be transparent";
  EXPECT_GT(tf.opacity(45000 / 65535.0), 0.0) << "the material must be visible";
  EXPECT_NEAR(tf.opacity(50000 / 65535.0), 0.6, 0.02);
  // JSON round trip: what the stats write is what --tf reads back.
  const TransferFunction back = TransferFunction::from_json(tf.to_json(), nullptr, "tf");
  EXPECT_EQ(back.opacity.points(), tf.opacity.points());
}

TEST(Histogram, ConstantVolumeFallsBackToTheRampPreset) {
  Volume v = make_volume({4, 4, 4}, {1, 1, 1}, "constant");
  std::fill(v.data.begin(), v.data.end(), uint16_t(1234));
  const TransferFunction tf = derive_transfer_function(ValueHistogram(v));
  EXPECT_EQ(tf.opacity.points(), TransferFunction::preset("ramp").opacity.points());
}

// The "grey box" of the old default: with it every ray through the tooth met
// opaque noise. The derived default must leave the background inside the
// volume's silhouette clear and still show material, on every real dataset.
TEST(Histogram, EveryRealDatasetShowsAnObjectByDefault) {
  const std::string dir = std::string(VRW_DATA_DIR) + "/regular/";
  DIR* d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr) << dir;
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if ((n.size() > 5 && n.substr(n.size() - 5) == ".nhdr") || (n.size() > 5 && n.substr(n.size() - 5) == ".nrrd"))
      files.push_back(n);
  }
  closedir(d);
  ASSERT_GE(files.size(), 6u);
  for (const auto& f : files) {
    const Volume vol = load_volume(dir + f);
    RenderParams p;
    p.view.width = p.view.height = 64;
    p.view.azimuth = 30;
    p.view.elevation = 20;
    p.tf = derive_transfer_function(ValueHistogram(vol));
    const Image img = render_image_order(vol, p, nullptr);
    // The same view with everything opaque: the silhouette of the data cube.
    RenderParams box = p;
    box.tf.opacity = PiecewiseLinear(1.0);
    const Image all = render_image_order(vol, box, nullptr);
    int inside = 0, clear = 0, solid = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        if (all.px(x, y)[3] < 0.5f) continue;
        ++inside;
        const float a = img.px(x, y)[3];
        clear += a < 0.1f;
        solid += a > 0.5f;
      }
    ASSERT_GT(inside, 500) << f;
    EXPECT_GT(solid, inside / 50) << f << ": the default shows no material";
    EXPECT_GT(clear, inside / 50) << f << ": the default fills the whole box";
  }
}
