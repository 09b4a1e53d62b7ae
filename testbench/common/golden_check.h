// The scoreboard of every bench: a model's integer image against the golden caster's
// bit-accurate image of the same frame. Counts differing pixels, finds the first one (with
// both values), the largest difference and the PSNR over the integer range, per image (a model
// may have several: Cube-3's base plane and final image). `exact()` is the bit-exact verdict.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vrw::bench {

struct ImageCheck {
  std::string name;
  int width = 0, height = 0, channels = 0;
  long long pixels = 0, differing = 0;
  int64_t max_diff = 0;
  double psnr_db = 999;  // over the value range; 999 when equal (JSON has no infinity)
  int first_x = -1, first_y = -1, first_channel = -1;
  int64_t first_model = 0, first_golden = 0;
  bool exact() const { return differing == 0; }
  std::string summary() const;  // "base plane: 3 of 900 pixels differ, first at (4,7) ch 0: 12 vs 11, max 1"
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ImageCheck, name, width, height, channels, pixels, differing, max_diff, psnr_db,
                                   first_x, first_y, first_channel, first_model, first_golden)

// `model` and `golden` are width x height x channels integers, row-major; `peak` the largest
// value a channel can take (for PSNR). Sizes that differ are a mismatch, not an exception.
ImageCheck compare_integer_images(const std::string& name, const std::vector<int64_t>& model,
                                  const std::vector<int64_t>& golden, int width, int height, int channels, double peak);

struct GoldenCheck {
  std::string golden;  // which caster and path: "hybrid bit-accurate"
  std::vector<ImageCheck> images;
  bool exact() const;
  std::string summary() const;  // one line
};
void to_json(nlohmann::json& j, const GoldenCheck& c);

}  // namespace vrw::bench
