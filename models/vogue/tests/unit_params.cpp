// Every VOGUE block refuses each parameter out of range when it is constructed: one line, exit
// code 2 (kExitUsage), naming the block (its module name) and the value. Each case constructs the
// block itself, so removing a check (or the constructor's call of validate) fails here. The
// command-line options reach the same checks through the real binary (tests/cli.cmake).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "models/vogue/rtl_models/asq.h"
#include "models/vogue/rtl_models/colossus.h"
#include "models/vogue/rtl_models/comet.h"
#include "models/vogue/rtl_models/luts.h"
#include "models/vogue/rtl_models/rex.h"
#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/rtl_models/volumem.h"
#include "models/vogue/tlm/multi_unit.h"
#include "tests/common/sc_test_kit.h"

using namespace vrw;
using namespace vrw::rtl::vogue;
using vrw::tlmc::vogue::Interconnect;
using vrw::tlmc::vogue::MultiUnitModel;
using vrw::tlmc::vogue::MultiUnitParams;

class VogueParamRefusal : public vrw::test::ParamRefusal {};

TEST_F(VogueParamRefusal, AsqRexLutsColossusComet) {
  auto asq = [&](std::function<void(AsqParams&)> f, const std::string& needle) {
    AsqParams p;
    f(p);
    const std::string n = name("asq");
    refused([&] { ASQ b(n.c_str(), p); }, n + ": " + needle);
  };
  asq([](auto& p) { p.pos_frac_bits = 3; }, "pos_frac_bits 3");
  asq([](auto& p) { p.pos_frac_bits = 25; }, "pos_frac_bits 25");
  asq([](auto& p) { p.weight_bits = 0; }, "weight_bits 0");
  asq([](auto& p) { p.weight_bits = 17; }, "weight_bits 17");  // more than pos_frac_bits (16)
  asq([](auto& p) { p.windows = 0; }, "REX window credits 0");
  asq([](auto& p) { p.windows = 65; }, "REX window credits 65");

  auto rex = [&](std::function<void(RexParams&)> f, const std::string& needle) {
    RexParams p;
    f(p);
    const std::string n = name("rex");
    refused([&] { REX b(n.c_str(), p); }, n + ": " + needle);
  };
  rex([](auto& p) { p.voxel_bits = 3; }, "voxel_bits 3");
  rex([](auto& p) { p.voxel_bits = 17; }, "voxel_bits 17");
  rex([](auto& p) { p.weight_bits = 0; }, "weight_bits 0");
  rex([](auto& p) { p.weight_bits = 25; }, "weight_bits 25");
  rex([](auto& p) { p.grad_bits = 5; }, "grad_bits 5");
  rex([](auto& p) { p.grad_bits = 19; }, "grad_bits 19");  // more than voxel_bits + 2
  rex([](auto& p) { p.windows = 0; }, "window FIFO depth 0");
  rex([](auto& p) { p.stencil_corners_per_clock = 9; }, "stencil corners per clock 9");

  auto luts = [&](std::function<void(LutParams&)> f, const std::string& needle) {
    LutParams p;
    f(p);
    const std::string n = name("luts");
    refused([&] { LUTs b(n.c_str(), p); }, n + ": " + needle);
  };
  luts([](auto& p) { p.voxel_bits = 17; }, "voxel_bits 17");
  luts([](auto& p) { p.lut_value_bits = 0; }, "lut_value_bits 0");
  luts([](auto& p) { p.lut_value_bits = 13; }, "lut_value_bits 13");
  luts([](auto& p) { p.lut_grad_bits = 11; }, "lut_grad_bits 11");

  auto colossus = [&](std::function<void(ColossusParams&)> f, const std::string& needle) {
    ColossusParams p;
    f(p);
    const std::string n = name("colossus");
    refused([&] { COLOSSUS b(n.c_str(), p); }, n + ": " + needle);
  };
  colossus([](auto& p) { p.index = 4; }, "cascade index 4");
  colossus([](auto& p) { p.index = -1; }, "cascade index -1");
  colossus([](auto& p) { p.normal_bits = 17; }, "normal_bits 17");
  colossus([](auto& p) { p.accum_bits = 7; }, "accum_bits 7");
  colossus([](auto& p) { p.color_bits = 0; }, "color_bits 0");
  colossus([](auto& p) { p.ks_bits = 17; }, "ks_bits 17");  // more than accum_bits

  auto comet = [&](std::function<void(CometParams&)> f, const std::string& needle) {
    CometParams p;
    f(p);
    const std::string n = name("comet");
    refused([&] { COMET b(n.c_str(), p); }, n + ": " + needle);
  };
  comet([](auto& p) { p.accum_bits = 25; }, "accum_bits 25");
  comet([](auto& p) { p.alpha_bits = 1; }, "alpha_bits 1");
  comet([](auto& p) { p.alpha_bits = 17; }, "alpha_bits 17");
}

TEST_F(VogueParamRefusal, VoluMemAndTheUnit) {
  auto mem = [&](std::function<void(VoluMemParams&)> f, const std::string& needle) {
    VoluMemParams p;
    f(p);
    const std::string n = name("volumem");
    refused([&] { VoluMem b(n.c_str(), p); }, n + ": " + needle);
  };
  mem([](auto& p) { p.dims[1] = 0; }, "volume dim y 0");
  mem([](auto& p) { p.dims[2] = (1 << 14) + 1; }, "volume dim z 16385");
  mem([](auto& p) { p.bank_cycle = 65; }, "bank cycle 65");
  mem([](auto& p) { p.capacity_bytes = 0; }, "capacity 0 bytes");
  mem([](auto& p) { p.capacity_bytes = 100; }, "volume 16x16x16 needs 8192 bytes, more than the capacity 100 bytes");

  auto unit = [&](std::function<void(VogueParams&)> f, const std::string& needle) {
    VogueParams p;
    f(p);
    const std::string n = name("vogue");
    refused([&] { Vogue b(n.c_str(), p); }, n + needle);
  };
  unit([](auto& p) { p.width = 0; }, ": frame width 0");
  unit([](auto& p) { p.height = 8193; }, ": frame height 8193");
  unit([](auto& p) { p.colossus_units = 5; }, ": COLOSSUS units 5");
  unit([](auto& p) { p.rex_windows = 0; }, ": REX window FIFO depth 0");
  unit([](auto& p) { p.stencil_corners_per_clock = 0; }, ": stencil corners per clock 0");
  unit([](auto& p) { p.clock_mhz = 0; }, ": clock MHz 0");
  unit([](auto& p) { p.clock_mhz = -40; }, ": clock MHz -40");
  unit([](auto& p) { p.max_count = 0; }, ": samples per ray 0");
  unit([](auto& p) { p.trace_bank = 8; }, ": traced bank 8");
  unit([](auto& p) { p.memory.bank_cycle = 0; }, ".VoluMem: bank cycle 0");  // the unit checks its memory
}

TEST_F(VogueParamRefusal, MultiUnitNetwork) {
  auto multi = [&](std::function<void(MultiUnitParams&)> f, const std::string& needle) {
    MultiUnitParams mp;
    f(mp);
    const std::string n = name("multi");
    refused([&] { MultiUnitModel b(n.c_str(), VogueParams{}, mp); }, n + ": " + needle);
  };
  multi([](auto& p) { p.units = 2; }, "units 2 must be 1, 8");
  multi([](auto& p) { p.units = 64; }, "the multi-master bus serves up to 8 units, not 64");
  multi(
      [](auto& p) {
        p.units = 8;
        p.interconnect = Interconnect::kRing;
      },
      "the ring-connected cubic network is 4x4x4 (64 units), not 8");
  multi([](auto& p) { p.link_mbps = 0; }, "link bandwidth 0");
  multi([](auto& p) { p.link_mbps = -1; }, "link bandwidth -1");
  multi([](auto& p) { p.link_latency_ns = -1; }, "link latency -1");
}
