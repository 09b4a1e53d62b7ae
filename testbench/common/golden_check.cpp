#include "testbench/common/golden_check.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vrw::bench {

std::string ImageCheck::summary() const {
  char b[256];
  if (differing == 0) {
    std::snprintf(b, sizeof b, "%s: bit-exact (%lld pixels)", name.c_str(), pixels);
  } else if (first_x < 0) {
    std::snprintf(b, sizeof b, "%s: sizes differ", name.c_str());
  } else {
    std::snprintf(b, sizeof b,
                  "%s: %lld of %lld pixels differ, first at (%d,%d) channel %d: model %lld vs golden %lld, "
                  "max %lld, PSNR %.2f dB",
                  name.c_str(), differing, pixels, first_x, first_y, first_channel, (long long)first_model,
                  (long long)first_golden, (long long)max_diff, psnr_db);
  }
  return b;
}

ImageCheck compare_integer_images(const std::string& name, const std::vector<int64_t>& model,
                                  const std::vector<int64_t>& golden, int width, int height, int channels,
                                  double peak) {
  ImageCheck c;
  c.name = name, c.width = width, c.height = height, c.channels = channels;
  c.pixels = (long long)width * height;
  const size_t n = size_t(c.pixels) * size_t(channels);
  if (model.size() != n || golden.size() != n) {
    c.differing = c.pixels > 0 ? c.pixels : 1;
    c.psnr_db = 0;
    return c;
  }
  double se = 0;
  for (size_t p = 0; p < size_t(c.pixels); ++p) {
    bool d = false;
    for (int q = 0; q < channels; ++q) {
      const size_t i = p * size_t(channels) + size_t(q);
      const int64_t e = std::llabs(model[i] - golden[i]);
      if (e == 0) continue;
      se += double(e) * double(e);
      if (e > c.max_diff) c.max_diff = e;
      if (!d && c.first_x < 0) {
        c.first_x = int(p % size_t(width)), c.first_y = int(p / size_t(width)), c.first_channel = q;
        c.first_model = model[i], c.first_golden = golden[i];
      }
      d = true;
    }
    c.differing += d;
  }
  if (se > 0) c.psnr_db = 10 * std::log10(peak * peak / (se / double(n)));
  return c;
}

bool GoldenCheck::exact() const {
  for (const auto& i : images)
    if (!i.exact()) return false;
  return !images.empty();
}

std::string GoldenCheck::summary() const {
  std::string s = "vs golden " + golden + ": " + (exact() ? "bit-exact" : "MISMATCH");
  for (const auto& i : images)
    if (!i.exact()) s += "; " + i.summary();
  return s;
}

void to_json(nlohmann::json& j, const GoldenCheck& c) {
  j = {{"golden", c.golden}, {"bit_exact", c.exact()}, {"images", c.images}};
}

}  // namespace vrw::bench
