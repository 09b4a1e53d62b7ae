// The skeleton's bench: a host (HostDriver) loads an image's rows into the input memory over
// TLM, writes the registers, starts, waits for done and reads the output back; the result is
// the kit's ModelRun. The golden is the scaling written out in plain C++ (golden_scale).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "models/passthrough/rtl_models/machine.h"
#include "testbench/common/golden_check.h"
#include "testbench/common/model_run.h"

namespace vrw::bench::passthrough {

struct PassthroughOptions {
  int lanes = 4;
  uint32_t gain = 3, shift = 1;
  double clock_mhz = 100;
  std::string vcd;           // without .vcd
  bool with_timing = false;  // also run the loosely-timed twin beside the machine
};

struct PassthroughResult {
  std::vector<uint16_t> output;
  uint64_t frame_cycles = 0, tlm_frame_cycles = 0;
  ModelRun run;
};

// `input`: width x height 16-bit values (width a multiple of lanes).
PassthroughResult run_passthrough(const std::vector<uint16_t>& input, int width, int height,
                                  const PassthroughOptions& o);
std::vector<uint16_t> golden_scale(const std::vector<uint16_t>& input, uint32_t gain, uint32_t shift);
GoldenCheck check_against_golden(const std::vector<uint16_t>& input, int width, int height, const PassthroughOptions& o,
                                 const PassthroughResult& r);

}  // namespace vrw::bench::passthrough
