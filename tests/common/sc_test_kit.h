// The SystemC test kit: what a block test needs to drive one block at its ports.
//
// - ScTest: a fixture whose SetUp claims the process's one elaboration (a second TEST in the
//   same process fails with a message saying to run through ctest), so block tests read
//   TEST_F(ScTest, FastBusThroughput) { ... build, bind, sim(), check ... }.
// - Clocked: calls a function at every rising edge (an ad-hoc stimulus or monitor).
// - StreamDriver<T> / StreamMonitor<T>: the producer and consumer sides of a valid/ready port
//   (rtl_models/common/handshake.h rules: a transfer at an edge where valid and ready were both
//   high). The driver sends a list of items, optionally idling by a pattern; the monitor
//   collects what it receives and can hold ready low by a pattern (back-pressure).
#pragma once
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <systemc>
#include <vector>

#include "reference/error.h"
#include "testbench/common/sc_support.h"

namespace vrw::test {

class ScTest : public testing::Test {
 protected:
  void SetUp() override {
    vrw::sc::install_report_handler();
    vrw::sc::claim_elaboration(testing::UnitTest::GetInstance()->current_test_info()->name());
  }
};

// Parameter refusal: `make` constructs a block with one bad parameter; it must throw a one-line
// usage error (exit code 2) containing `needle` ("<block>: <parameter> <value>").
inline void expect_refused(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "accepted: " << needle;
  } catch (const vrw::Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.code(), vrw::kExitUsage) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << "'" << m << "' lacks '" << needle << "'";
  }
}

// A fixture for refusal tests: expect_refused, and a fresh module name per construction
// (SystemC refuses a name twice).
class ParamRefusal : public ScTest {
 protected:
  void refused(const std::function<void()>& make, const std::string& needle) { expect_refused(make, needle); }
  std::string name(const std::string& base) { return base + std::to_string(n_++); }

 private:
  int n_ = 0;
};

struct Clocked : sc_core::sc_module {
  sc_core::sc_in<bool> clk{"clk"};
  std::function<void()> fn;
  SC_HAS_PROCESS(Clocked);
  Clocked(sc_core::sc_module_name n, std::function<void()> f) : sc_module(n), fn(std::move(f)) {
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }
  void tick() { fn(); }
};

// Drives `items` on valid/data; `stall(cycle)` true idles that cycle (no valid).
template <typename T>
struct StreamDriver : sc_core::sc_module {
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_out<bool> valid{"valid"};
  sc_core::sc_in<bool> ready{"ready"};
  sc_core::sc_out<T> data{"data"};
  std::vector<T> items;
  std::function<bool(uint64_t)> stall;
  size_t sent = 0;
  uint64_t cycle = 0;
  SC_HAS_PROCESS(StreamDriver);
  StreamDriver(sc_core::sc_module_name n, std::vector<T> it, std::function<bool(uint64_t)> st = nullptr)
      : sc_module(n), items(std::move(it)), stall(std::move(st)) {
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }
  bool done() const { return sent == items.size(); }
  void tick() {
    if (valid.read() && ready.read()) ++sent;  // the item on the wires was taken at this edge
    ++cycle;
    const bool go = sent < items.size() && !(stall && stall(cycle));
    valid.write(go);
    if (go) data.write(items[sent]);
  }
};

// Collects items; `backpressure(cycle)` true holds ready low that cycle.
template <typename T>
struct StreamMonitor : sc_core::sc_module {
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_in<bool> valid{"valid"};
  sc_core::sc_out<bool> ready{"ready"};
  sc_core::sc_in<T> data{"data"};
  std::vector<T> received;
  std::vector<uint64_t> cycles;  // the edge of each transfer
  std::function<bool(uint64_t)> backpressure;
  uint64_t cycle = 0;
  SC_HAS_PROCESS(StreamMonitor);
  StreamMonitor(sc_core::sc_module_name n, std::function<bool(uint64_t)> bp = nullptr)
      : sc_module(n), backpressure(std::move(bp)) {
    SC_METHOD(tick);
    sensitive << clk.pos();
    dont_initialize();
  }
  void tick() {
    ++cycle;
    if (valid.read() && ready.read()) received.push_back(data.read()), cycles.push_back(cycle);
    ready.write(!(backpressure && backpressure(cycle)));
  }
};

}  // namespace vrw::test
