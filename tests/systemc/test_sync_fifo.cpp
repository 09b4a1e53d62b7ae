// Elaborates a producer -> SyncFifo -> consumer with back-pressure, simulates
// it, checks the words arrive in order with the expected occupancy, and traces
// every port to a VCD that is checked for the signals and value changes.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "rtl_models/common/sync_fifo.h"
#include "testbench/common/sc_support.h"

using namespace sc_core;

namespace {

SC_MODULE(Producer) {
  sc_in<bool> clk, ready;
  sc_out<bool> valid;
  sc_out<unsigned> data;
  unsigned next = 0, count = 0;
  SC_CTOR(Producer) {
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }
  void tick() {
    // The word offered last cycle moved if ready was high at this edge.
    if (valid.read() && ready.read()) ++next;
    valid.write(next < count);
    data.write(next);
  }
};

SC_MODULE(Consumer) {
  sc_in<bool> clk, valid;
  sc_in<unsigned> data;
  sc_out<bool> ready;
  std::vector<unsigned> got;
  unsigned cycle = 0;
  SC_CTOR(Consumer) {
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }
  void tick() {
    if (valid.read() && ready.read()) got.push_back(data.read());
    ready.write((++cycle % 3) != 0);  // stall one cycle in three
  }
};

}  // namespace

TEST(SyncFifo, OrderBackPressureAndVcd) {
  vrw::sc::claim_elaboration("SyncFifo test");
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst{"rst"}, in_valid{"in_valid"}, in_ready{"in_ready"}, out_valid{"out_valid"},
      out_ready{"out_ready"};
  sc_signal<unsigned> in_data{"in_data"}, out_data{"out_data"};
  vrw::rtl::SyncFifo<unsigned> fifo("fifo", {3});
  Producer prod("prod");
  Consumer cons("cons");
  prod.count = 50;
  fifo.clk(clk);
  fifo.rst(rst);
  fifo.in_valid(in_valid);
  fifo.in_data(in_data);
  fifo.in_ready(in_ready);
  fifo.out_valid(out_valid);
  fifo.out_data(out_data);
  fifo.out_ready(out_ready);
  prod.clk(clk);
  prod.ready(in_ready);
  prod.valid(in_valid);
  prod.data(in_data);
  cons.clk(clk);
  cons.valid(out_valid);
  cons.data(out_data);
  cons.ready(out_ready);
  const std::string vcd = std::string(VRW_BINARY_DIR) + "/test_sync_fifo";
  {
    vrw::sc::VcdTrace tf(vcd);
    tf.trace(clk, "clk");
    fifo.trace(tf);
    sc_start(1000, SC_NS);
  }
  ASSERT_EQ(cons.got.size(), 50u);
  for (unsigned i = 0; i < 50; ++i) EXPECT_EQ(cons.got[i], i);
  EXPECT_EQ(fifo.stats().pushes, 50u);
  EXPECT_EQ(fifo.stats().pops, 50u);
  EXPECT_GE(fifo.stats().max_occupancy, 2u);  // the consumer's stalls back the FIFO up
  EXPECT_LE(fifo.stats().max_occupancy, 3u);
  std::ifstream f(vcd + ".vcd");
  ASSERT_TRUE(f) << "VCD not written";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("$enddefinitions"), std::string::npos);
  EXPECT_NE(text.find("occupancy"), std::string::npos);
  EXPECT_NE(text.find("out_data"), std::string::npos);
  EXPECT_GT(std::count(text.begin(), text.end(), '#'), 50);  // many time steps recorded
}

TEST(SyncFifo, ZeroDepthIsRejected) {
  vrw::sc::claim_elaboration("SyncFifo depth test");
  EXPECT_THROW(vrw::rtl::SyncFifo<unsigned>("bad", {0}), vrw::Error);
}
