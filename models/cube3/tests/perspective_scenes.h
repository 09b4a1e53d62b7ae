// Perspective scenes for the Cube-3 bench tests: the golden hybrid's perspective frame (per-ray
// templates, RS table, per-ray LEN/V/H, projective warp) through the pin-level model, bit-exact,
// with the TLM timing model elaborated beside it (its cycles must equal the RTL's).
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "models/cube3/testbench/bench.h"
#include "reference/transfer_function.h"
#include "reference/volume_io.h"

namespace vrw::bench::cube3 {

inline HybridParams perspective_view(double az, double el, double distance, const std::string& tf = "ml",
                                     int size = 48) {
  HybridParams p;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  p.render.view.perspective = true;
  p.render.view.distance = distance;
  p.render.view.width = p.render.view.height = size;
  p.render.tf = TransferFunction::preset(tf);
  p.render.bit_accurate = true;
  p.render.threads = 1;
  return p;
}

inline Volume regular_volume(const std::string& file) {
  return load_volume(std::string(VRW_DATA_DIR) + "/regular/" + file, {}, {});
}

// Resampled by 2x2x2 averaging (a real dataset at a smaller n).
inline Volume halved(const Volume& v) {
  Volume h = v;
  h.dims = {v.dims[0] / 2, v.dims[1] / 2, v.dims[2] / 2};
  h.data.assign(h.voxel_count(), 0);
  for (int z = 0; z < h.dims[2]; ++z)
    for (int y = 0; y < h.dims[1]; ++y)
      for (int x = 0; x < h.dims[0]; ++x) {
        uint32_t s = 0;
        for (int d = 0; d < 8; ++d) s += v.at(2 * x + (d & 1), 2 * y + ((d >> 1) & 1), 2 * z + (d >> 2));
        h.data[h.index(x, y, z)] = uint16_t((s + 4) / 8);
      }
  return h;
}

// Renders through the model (and its TLM twin) and checks: perspective frame, bit-exact base
// plane and final image, TLM cycles = RTL cycles, no conflicts, a non-empty image.
inline Cube3RtlResult expect_perspective_exact(const Volume& vol, const HybridParams& p, Cube3Options o = {}) {
  o.with_timing_model = true;
  const Cube3RtlResult r = run_cube3_rtl(vol, p, o);
  EXPECT_TRUE(r.setup.geometry.perspective);
  EXPECT_GT(r.setup.geometry.KAP, 0);
  const GoldenCheck c = check_against_golden(vol, p, r);
  for (const auto& im : c.images) EXPECT_TRUE(im.exact()) << im.summary();
  int64_t sum = 0;
  for (int64_t v : r.image) sum += v;
  EXPECT_GT(sum, 0) << "empty final image";
  EXPECT_TRUE(r.have_timing);
  EXPECT_EQ(r.timing.frame_cycles, r.stats.frame_cycles);
  EXPECT_EQ(r.timing.beams, r.stats.beams);
  EXPECT_EQ(r.stats.cfb_conflicts[0] + r.stats.cfb_conflicts[1] + r.stats.cfb_conflicts[2], 0u);
  EXPECT_EQ(r.stats.pixels, uint64_t(r.setup.geometry.width()) * uint64_t(r.setup.geometry.height()));
  return r;
}

}  // namespace vrw::bench::cube3
