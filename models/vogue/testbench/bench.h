// VOGUE benches: a scene through the pin-level unit (host -> TLM host interface -> unit ->
// frame buffer -> host), its result as a ModelRun, and the golden check against the
// image-order caster's bit-accurate path (integer pixels, bit for bit).
//
// One elaboration per process: run_vogue_rtl elaborates and simulates a design, so call it
// once per process (the CLI does; every test is its own ctest process).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/testbench/host_setup.h"
#include "models/vogue/tlm/host_interface.h"
#include "models/vogue/tlm/unit_model.h"
#include "reference/render_params.h"
#include "reference/volume.h"
#include "testbench/common/golden_check.h"
#include "testbench/common/model_run.h"

namespace vrw::bench::vogue {

// The unit clock Table 2 implies (testbench/table2.h: derived from the 1-unit row).
constexpr double kDefaultClockMhz = 41;

struct VogueOptions {
  rtl::vogue::BankMapping mapping = rtl::vogue::BankMapping::kParity;
  int bank_cycle = 1;
  uint64_t capacity_bytes = uint64_t(256) << 20;
  int colossus_units = 4;
  int rex_windows = 8;
  int stencil_corners_per_clock = 1;
  double clock_mhz = kDefaultClockMhz;
  std::string vcd;  // path without .vcd; empty: none
  int trace_bank = 0;
  tlmc::vogue::HostLinkParams host;
  bool with_timing_model = false;  // RTL bench: also run the TLM unit model on the frame, side by side
  // The unit's parameters for this scene (frame buffer = image, VoluMem = the volume); validates.
  rtl::vogue::VogueParams unit_params(const Volume& vol, const RenderParams& p) const;
  nlohmann::json to_json() const;
};

struct VogueRtlResult {
  ModelRun run;
  std::vector<int64_t> pixels;  // frame buffer read back: R, G, B, A per pixel
  rtl::vogue::VogueStats stats;
  VogueSetup setup;
  bool have_timing = false;  // with_timing_model: the TLM unit model's frame
  tlmc::vogue::UnitModelStats timing;
  std::vector<int64_t> timing_pixels;
};
// `p` must be bit-accurate (the model is the bit-accurate datapath).
VogueRtlResult run_vogue_rtl(const Volume& vol, const RenderParams& p, const VogueOptions& opt);

struct VogueTlmResult {
  ModelRun run;
  std::vector<int64_t> pixels;
  tlmc::vogue::UnitModelStats stats;
  rtl::vogue::VoluMemStats volumem;
};
// The loosely-timed unit model alone (the volume loaded into its VoluMem target untimed).
VogueTlmResult run_vogue_tlm(const Volume& vol, const RenderParams& p, const VogueOptions& opt);

// The golden bit-accurate image-order path, pixel by pixel (the checker).
std::vector<int64_t> golden_pixels(const Volume& vol, const RenderParams& p);
GoldenCheck check_against_golden(const Volume& vol, const RenderParams& p, const std::vector<int64_t>& pixels);

}  // namespace vrw::bench::vogue
