// The model kit's own tests, on the skeleton model: the clocked block under the stream driver
// and monitor with back-pressure, the register file (round trip, range errors naming the
// field), the address map, a contention point, the golden check's first difference, and the
// whole bench (RTL, TLM twin with equal cycles, ModelRun, VCD closed). One elaboration per TEST.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "models/passthrough/rtl_models/scaler.h"
#include "models/passthrough/testbench/bench.h"
#include "rtl_models/common/params.h"
#include "tests/common/sc_test_kit.h"
#include "tlm/common/address_map.h"
#include "tlm/common/resource.h"

using namespace sc_core;
using namespace vrw;
using namespace vrw::rtl;
using namespace vrw::rtl::passthrough;

namespace {
class KitBlock : public vrw::test::ScTest {};
class KitElaboration : public vrw::test::ScTest {};

LaneVec<uint16_t> word(uint16_t base) {
  LaneVec<uint16_t> w(4);
  for (size_t i = 0; i < 4; ++i) w[i] = uint16_t(base + i);
  return w;
}
}  // namespace

TEST_F(KitBlock, ScalerStreamsEveryWordUnderBackpressure) {
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst");
  Handshake<LaneVec<uint16_t>> in("in"), out("out");
  in.data.write(word(0));
  Scaler s("Scaler", ScalerParams{4});
  s.configure({3, 1});
  s.clk(clk), s.rst(rst);
  in.bind_consumer(s.in_valid, s.in_ready, s.in_data);
  out.bind_producer(s.out_valid, s.out_ready, s.out_data);
  std::vector<LaneVec<uint16_t>> items;
  for (int i = 0; i < 40; ++i) items.push_back(word(uint16_t(1000 * i)));
  vrw::test::StreamDriver<LaneVec<uint16_t>> drv("drv", items, [](uint64_t c) { return c % 7 == 3; });
  vrw::test::StreamMonitor<LaneVec<uint16_t>> mon("mon", [](uint64_t c) { return c % 3 == 0; });
  drv.clk(clk), drv.valid(in.valid), drv.ready(in.ready), drv.data(in.data);
  mon.clk(clk), mon.valid(out.valid), mon.ready(out.ready), mon.data(out.data);
  sc_start(2, SC_US);
  ASSERT_EQ(mon.received.size(), items.size()) << "a word was lost or duplicated under back-pressure";
  for (size_t i = 0; i < items.size(); ++i)
    for (size_t l = 0; l < 4; ++l)
      EXPECT_EQ(mon.received[i][l], uint16_t(std::min<uint64_t>(65535, uint64_t(items[i][l]) * 3 >> 1)));
  EXPECT_GT(s.stats().output_full_cycles, 0u) << "the monitor's back-pressure filled the output register";
}

TEST(KitRegisters, RoundTripAndRangeErrorsNameTheField) {
  MachineParams p;
  p.max_words = 100;
  const auto l = register_layout(p);
  MachineFrame f;
  f.scaler = {7, 3};
  f.words = 42;
  auto w = l.encode(f);
  ASSERT_EQ(w.size(), l.words());
  MachineFrame g;
  l.decode(w, g);
  EXPECT_EQ(g.scaler.gain, 7u);
  EXPECT_EQ(g.scaler.shift, 3u);
  EXPECT_EQ(g.words, 42u);
  w[l.fields()[3].offset] = 101;  // words > max_words
  try {
    l.decode(w, g);
    FAIL() << "out-of-range words accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "passthrough registers: words = 101 is out of range 1..100");
    EXPECT_EQ(e.code(), kExitUsage);
  }
  w[0] = 0;
  EXPECT_THROW(l.decode(w, g), Error) << "bad magic accepted";
  EXPECT_NE(l.describe().find("scaler.gain"), std::string::npos);
}

TEST(KitTlm, AddressMapDecodesAlignsAndRefusesOverlap) {
  vrw::tlmc::AddressMap m("map");
  m.add({"a", 0x100, 0x100, 4, true, true, ""});
  m.add({"b", 0x200, 0x10, 2, true, false, ""});
  uint64_t off = 0;
  EXPECT_EQ(m.decode(0x104, 8, false, off), 0);
  EXPECT_EQ(off, 4u);
  EXPECT_EQ(m.decode(0x102, 4, false, off), -1) << "unaligned";
  EXPECT_EQ(m.decode(0x1fc, 8, false, off), -1) << "runs past the region";
  EXPECT_EQ(m.decode(0x200, 2, true, off), -1) << "read-only region written";
  EXPECT_EQ(m.decode(0x200, 2, false, off), 1);
  EXPECT_THROW(m.add({"c", 0x1f0, 0x20, 1, true, true, ""}), Error);
}

TEST(KitTlm, ResourceSerialisesAndCountsWaits) {
  vrw::tlmc::Resource r;
  EXPECT_EQ(r.acquire(0, 4), 0u);
  EXPECT_EQ(r.acquire(2, 4), 4u);    // busy until 4: waits 2
  EXPECT_EQ(r.acquire(10, 1), 10u);  // idle gap: no wait
  EXPECT_EQ(r.stats().wait_cycles, 2u);
  EXPECT_EQ(r.stats().busy_cycles, 9u);
  EXPECT_EQ(r.stats().grants, 3u);
}

TEST(KitGolden, FirstDifferenceAndPsnr) {
  std::vector<int64_t> a(12, 5), b(12, 5);
  b[7] = 9;  // pixel 1 of row 1 (width 2, 3 channels): channel 1
  const auto c = vrw::bench::compare_integer_images("t", a, b, 2, 2, 3, 255);
  EXPECT_EQ(c.differing, 1);
  EXPECT_EQ(c.first_x, 0);
  EXPECT_EQ(c.first_y, 1);
  EXPECT_EQ(c.first_channel, 1);
  EXPECT_EQ(c.first_model, 5);
  EXPECT_EQ(c.first_golden, 9);
  EXPECT_EQ(c.max_diff, 4);
  EXPECT_LT(c.psnr_db, 100);
  EXPECT_TRUE(vrw::bench::compare_integer_images("t", a, a, 2, 2, 3, 255).exact());
  EXPECT_FALSE(vrw::bench::compare_integer_images("t", a, std::vector<int64_t>(3), 2, 2, 3, 255).exact());
}

TEST(KitParams, CheckRangeNamesBlockParameterAndValue) {
  try {
    check_range<int>("top.FIFO", "depth", 0, 1, 16);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "top.FIFO: depth 0 must be between 1 and 16");
  }
  EXPECT_THROW(Scaler("s", ScalerParams{0}), Error);
}

TEST(KitBench, SkeletonIsExactAndItsTwinHasTheSameCycles) {
  std::vector<uint16_t> in(64 * 8);
  for (size_t i = 0; i < in.size(); ++i) in[i] = uint16_t(i * 911);
  vrw::bench::passthrough::PassthroughOptions o;
  o.with_timing = true;
  o.vcd = testing::TempDir() + "kit_skeleton_" + std::to_string(getpid());
  const auto r = vrw::bench::passthrough::run_passthrough(in, 64, 8, o);
  EXPECT_TRUE(vrw::bench::passthrough::check_against_golden(in, 64, 8, o, r).exact());
  const uint64_t words = in.size() / 4;
  EXPECT_EQ(r.frame_cycles, words + 3) << "one word per clock plus reader, scaler and writer";
  EXPECT_EQ(r.tlm_frame_cycles, r.frame_cycles) << "the loosely-timed twin shares the latencies";
  EXPECT_EQ(r.run.blocks["scaler"]["words"].get<uint64_t>(), words);
  EXPECT_EQ(r.run.frame.frame_cycles, r.frame_cycles);
  // The VCD was closed when the run returned: its last line is complete.
  std::ifstream v(r.run.vcd);
  std::string all((std::istreambuf_iterator<char>(v)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("out_valid"), std::string::npos);
  EXPECT_NE(all.find("$enddefinitions"), std::string::npos);
  EXPECT_EQ(all.back(), '\n');
  // Wrong data must be caught: the check is not circular.
  auto bad = r;
  bad.output[17] ^= 1;
  EXPECT_FALSE(vrw::bench::passthrough::check_against_golden(in, 64, 8, o, bad).exact());
}

TEST_F(KitElaboration, SecondElaborationInOneProcessIsRefusedClearly) {
  std::vector<uint16_t> in(16, 1);
  vrw::bench::passthrough::PassthroughOptions o;
  try {
    vrw::bench::passthrough::run_passthrough(in, 4, 4, o);  // the fixture already claimed it
    FAIL() << "a second elaboration was allowed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SystemC elaborates once per process"), std::string::npos);
  }
}
