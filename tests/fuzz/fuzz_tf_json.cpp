// Transfer-function JSON files (`--tf file.json`), through TransferFunction::load against a
// small uint8 volume (native units are checked against its window, as for real data), then the
// curves are evaluated: a loaded function must give finite values in [0, 1].
#include <cmath>
#include <nlohmann/json.hpp>

#include "reference/transfer_function.h"
#include "reference/volume.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vrw::Volume vol = [] {
    vrw::Volume v = vrw::make_volume({2, 2, 2}, {1, 1, 1}, "fuzz", 1 << 20);
    v.source_type = vrw::VoxelType::kUInt8;
    v.window_lo = 0;
    v.window_hi = 255;
    return v;
  }();
  const std::string path = vrw::fuzz::work_dir().write("tf.json", data, size);
  try {
    const vrw::TransferFunction tf = vrw::TransferFunction::load(path, &vol);
    for (double x = -0.25; x <= 1.25; x += 0.0625) {
      const double ys[] = {tf.opacity(x),  tf.color[0](x), tf.color[1](x),
                           tf.color[2](x), tf.specular(x), tf.gradient_opacity(x)};
      for (double y : ys)
        if (!(y >= 0 && y <= 1)) std::abort();
    }
    if (!(tf.gradient_max > 0) || !std::isfinite(tf.gradient_max)) std::abort();
    (void)tf.to_json().dump();
    vrw::fuzz::accepted();
  } catch (const vrw::Error& e) {
    vrw::fuzz::check_refusal(e);
  }
  return 0;
}
