// Every VIRIM parameter out of range is refused when its block is constructed: one line, exit
// code 2 (kExitUsage), naming the block (its module name) and the value. The pin-level module
// (Virim) and the TLM module (VirimLt) refuse the same values; each case constructs the block, so
// removing a check or the constructor's call of validate fails here. The command-line options
// reach the same checks through the real binary (tests/cli.cmake).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/bus.h"
#include "models/virim/rtl_models/density_lut.h"
#include "models/virim/rtl_models/dsp_array.h"
#include "models/virim/rtl_models/interpolator.h"
#include "models/virim/rtl_models/neighbour_memory.h"
#include "models/virim/rtl_models/sobel.h"
#include "models/virim/rtl_models/virim.h"
#include "models/virim/rtl_models/weight_memory.h"
#include "models/virim/testbench/bench.h"
#include "models/virim/tlm/module_model.h"
#include "tests/common/sc_test_kit.h"

using namespace vrw;
using namespace vrw::rtl::virim;

class VirimParamRefusal : public vrw::test::ParamRefusal {};

namespace {
// The module-level parameters with the block each one belongs to (relative to the module).
struct ModuleCase {
  std::function<void(VirimParams&)> set;
  std::string block, needle;
};
const std::vector<ModuleCase>& module_cases() {
  static const std::vector<ModuleCase> c = {
      {[](auto& p) { p.clock_mhz = 0; }, "", "clock MHz 0"},
      {[](auto& p) { p.clock_mhz = -40; }, "", "clock MHz -40"},
      {[](auto& p) { p.fifo_depth = 0; }, "", "FIFO depth 0"},
      {[](auto& p) { p.dsp.dsps = 0; }, "", "DSPs 0"},
      {[](auto& p) { p.dsp.dsps = 257; }, "", "DSPs 257"},
      {[](auto& p) { p.trace_dsp = 16; }, "", "traced DSP 16"},
      {[](auto& p) { p.voxel_bits = 17; }, "", "voxel bits 17"},
      {[](auto& p) { p.weight_frac_bits = 9; }, "", "weight fraction bits 9"},
      {[](auto& p) { p.weight_bits = 3; }, "", "weight bits 3"},
      {[](auto& p) { p.density_bits = 17; }, "", "density bits 17"},
      {[](auto& p) { p.grad_bits = 5; }, "", "gradient bits 5"},
      {[](auto& p) { p.trace_bank = 8; }, "", "traced bank 8"},
      {[](auto& p) { p.memory.page_words = 3; }, ".memory", "page size (words) 3"},
      {[](auto& p) { p.memory.page_hit_cycles = 0; }, ".memory", "page hit cycles 0"},
      {[](auto& p) { p.memory.page_miss_cycles = 0; }, ".memory", "page miss cycles 0"},  // below the hit time
      {[](auto& p) { p.memory.words_per_bank = 0; }, ".memory", "DRAM words per bank 0"},
      {[](auto& p) { p.dsp.cycles_per_element = 0; }, ".dsps", "cycles per element 0"},
      {[](auto& p) { p.dsp.light_pass_cycles = 10001; }, ".dsps", "light pass cycles per column 10001"},
      {[](auto& p) { p.master.link_mbytes_per_s = 0; }, ".master_cpu", "host link MB/s 0"},
  };
  return c;
}
}  // namespace

TEST_F(VirimParamRefusal, PinLevelModule) {
  for (const ModuleCase& c : module_cases()) {
    VirimParams p;
    c.set(p);
    const std::string n = name("virim");
    refused([&] { Virim m(n.c_str(), p); }, n + c.block + ": " + c.needle);
  }
}

TEST_F(VirimParamRefusal, TlmModule) {
  for (const ModuleCase& c : module_cases()) {
    VirimParams p;
    c.set(p);
    const std::string n = name("virim_lt");
    refused([&] { vrw::tlmc::virim::VirimLt m(n.c_str(), p); }, n + c.block + ": " + c.needle);
  }
}

TEST_F(VirimParamRefusal, Blocks) {
  auto one = [&](const std::string& base, const std::function<void(const char*)>& make, const std::string& needle) {
    const std::string n = name(base);
    refused([&] { make(n.c_str()); }, n + ": " + needle);
  };
  one(
      "bus", [](const char* n) { Bus b(n, BusParams{0}); }, "DSPs 0");
  DspArrayParams dp;
  dp.cycles_per_element = 10001;
  one(
      "dsps", [&](const char* n) { DspArray b(n, dp); }, "cycles per element 10001");
  NeighbourMemoryParams mp;
  mp.page_miss_cycles = 257;
  one(
      "memory", [&](const char* n) { NeighbourMemory b(n, mp); }, "page miss cycles 257");
  one(
      "memory", [](const char* n) { NeighbourMemory b(n, NeighbourMemoryParams{}, -1); }, "traced bank -1");
  one(
      "lut", [](const char* n) { DensityLut b(n, 3); }, "voxel bits 3");
  one(
      "weights", [](const char* n) { WeightMemory b(n, 0); }, "weight fraction bits 0");
  one(
      "interp", [](const char* n) { Interpolator b(n, 17, 16); }, "weight bits 17");
  one(
      "interp", [](const char* n) { Interpolator b(n, 16, 7); }, "density bits 7");
  one(
      "sobel", [](const char* n) { Sobel b(n, 16, 17); }, "gradient bits 17");
  // The address generator's registers are per frame: refused when the frame is configured.
  AddressConfig ac;
  ac.rows = 2;
  one(
      "ag",
      [&](const char* n) {
        AddressGenerator b(n);
        b.configure(ac);
      },
      "rows 2");
}

TEST_F(VirimParamRefusal, BenchOptions) {
  bench::virim::VirimOptions o;
  o.modules = 0;
  refused([&] { o.validate(); }, "virim: modules 0");
  o = {};
  o.host.bytes_per_cycle = 0;
  refused([&] { o.validate(); }, "virim host link: host link width");
}
