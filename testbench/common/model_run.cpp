#include "testbench/common/model_run.h"

namespace vrw::bench {

void FrameTiming::set(uint64_t cycles, double mhz) {
  frame_cycles = cycles;
  clock_mhz = mhz;
  frame_seconds = mhz > 0 ? double(cycles) / (mhz * 1e6) : 0;
  frame_rate_hz = frame_seconds > 0 ? 1.0 / frame_seconds : 0;
}

const Image* ModelRun::image(const std::string& role) const {
  for (const auto& i : images)
    if (i.role == role) return &i.image;
  return nullptr;
}

void to_json(nlohmann::json& j, const ModelRun& r) {
  j = {{"model", r.model},           {"options", r.options}, {"volume", r.volume},   {"params", r.params},
       {"frame", r.frame},           {"blocks", r.blocks},   {"details", r.details}, {"bottleneck", r.bottleneck},
       {"simulation", r.simulation}, {"vcd", r.vcd}};
  if (r.golden) j["golden_check"] = *r.golden;
}

}  // namespace vrw::bench
