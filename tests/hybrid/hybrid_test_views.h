// Shared by the parallel and perspective hybrid tests: the PSNR against the golden image-order
// caster, a sweep of views along and off the axes (counting base-plane changes, and the two
// sides of the 45-degree switch), and every projection scheme against image order.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "reference/hybrid/hybrid.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/volume_io.h"

namespace vrw {

// The int16 head through the full-range window (air is 0.5), and an opacity
// that is transparent up to ~500.
inline const Volume& headsq() {
  static const Volume v = load_volume(std::string(VRW_DATA_DIR) + "/regular/headsq_64x64x93_int16le.nhdr");
  return v;
}
inline PiecewiseLinear head_opacity() {
  return PiecewiseLinear({{0.0, 0.0}, {0.508, 0.0}, {0.53, 0.6}, {1.0, 0.6}}, "head opacity");
}

// PSNR of the hybrid's final image against the image-order caster (same eye, TF, light,
// central sample length).
inline double psnr_vs_image_order(const Volume& v, const HybridParams& p) {
  const Image h = render_hybrid(v, p).image;
  const Image io = render_image_order(v, hybrid_equivalent_image_order(v, p), nullptr);
  return compare_images(h, io).psnr;
}

// Every projection scheme at S = 4, B = 2 against image order, float and bit-accurate (the
// bit-accurate bound 1 dB lower): `bounds` in the order composite, MIP, first opaque, last
// opaque, weighted sum.
inline void expect_every_scheme_matches_image_order(const Volume& v, const HybridParams& base,
                                                    const std::array<double, 5>& bounds) {
  const Projection schemes[] = {Projection::kComposite, Projection::kMip, Projection::kFirstOpaque,
                                Projection::kLastOpaque, Projection::kWeightedSum};
  for (size_t i = 0; i < 5; ++i) {
    HybridParams p = base;
    p.render.projection = schemes[i];
    p.slice_samples = 4;
    p.ray_oversample = 2;
    EXPECT_GT(psnr_vs_image_order(v, p), bounds[i]) << to_string(schemes[i]);
    p.render.bit_accurate = true;  // and the bit-accurate path renders it too
    EXPECT_GT(psnr_vs_image_order(v, p), bounds[i] - 1) << to_string(schemes[i]) << " bit-accurate";
  }
}

inline void expect_views_match_image_order(const Volume& v, const std::vector<std::pair<double, double>>& views,
                                           const std::function<HybridParams(double, double)>& make, double min_psnr,
                                           bool perspective) {
  int changes = 0, last_axis = -1;
  for (const auto& [az, el] : views) {
    HybridParams p = make(az, el);
    p.slice_samples = 2;
    const HybridResult r = render_hybrid(v, p);
    if (perspective) {
      EXPECT_TRUE(r.geometry.perspective);
    }
    const Image io = render_image_order(v, hybrid_equivalent_image_order(v, p), nullptr);
    EXPECT_GT(compare_images(r.image, io).psnr, min_psnr) << az << "/" << el;
    if (last_axis >= 0 && r.stats.major_axis != last_axis) ++changes;
    last_axis = r.stats.major_axis;
  }
  EXPECT_GE(changes, 5);
  // Either side of the 45-degree switch the images agree with each other.
  HybridParams a = make(44.9, 0), b = make(45.1, 0);
  a.slice_samples = b.slice_samples = 2;
  const HybridResult ra = render_hybrid(v, a), rb = render_hybrid(v, b);
  EXPECT_NE(ra.stats.major_axis, rb.stats.major_axis);
  EXPECT_GT(compare_images(ra.image, rb.image).psnr, 30.0);
}

}  // namespace vrw
