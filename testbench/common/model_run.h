// The result of one simulated frame of any model, in one shape for the CLI, the tests, the
// speed tables and the sweeps: images, frame timing at the model's clock, per-block statistics,
// simulation speed and the golden-check outcome, serialised to the stats JSON by to_json.
//
// Per-block statistics are the blocks' own stats structs, serialised with nlohmann-json's type
// macros beside each struct (NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE), so adding a statistic is a
// field in the struct and its name in the macro below it; add_block() stores the JSON.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "reference/image.h"
#include "testbench/common/golden_check.h"

namespace vrw::bench {

struct FrameTiming {
  uint64_t frame_cycles = 0;
  double clock_mhz = 0, frame_seconds = 0, frame_rate_hz = 0;
  void set(uint64_t cycles, double mhz);  // derives seconds and rate
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FrameTiming, frame_cycles, clock_mhz, frame_seconds, frame_rate_hz)

struct SimulationSpeed {
  double wall_seconds = 0;  // this run (the median with --repeat)
  std::vector<double> wall_seconds_all;
  uint64_t simulated_cycles = 0;      // clock cycles simulated (frame, plus load and read-back)
  double cycles_per_wall_second = 0;  // frame cycles per wall second
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SimulationSpeed, wall_seconds, wall_seconds_all, simulated_cycles,
                                   cycles_per_wall_second)

struct NamedImage {
  std::string role;  // "image" (the final image, written to -o), "base", ...
  Image image;
};

struct ModelRun {
  std::string model;              // "cube3-rtl", "cube3-tlm"
  nlohmann::json options;         // the model's configuration as run
  nlohmann::json volume, params;  // what was rendered
  FrameTiming frame;
  nlohmann::json blocks = nlohmann::json::object();   // block name -> its stats struct
  nlohmann::json details = nlohmann::json::object();  // model-specific sections (geometry, host link)
  std::string bottleneck;                             // the block that bounds the frame, and why
  SimulationSpeed simulation;
  std::optional<GoldenCheck> golden;
  std::vector<NamedImage> images;  // first: the final image
  std::string vcd;                 // VCD written, if any

  template <typename Stats>
  void add_block(const std::string& name, const Stats& s) {
    blocks[name] = s;
  }
  const Image* image(const std::string& role) const;
};
void to_json(nlohmann::json& j, const ModelRun& r);

}  // namespace vrw::bench
