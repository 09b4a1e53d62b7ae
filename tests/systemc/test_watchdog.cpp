// The deadlock watchdog under Simulation::run: a clocked design that stops moving is stopped
// with one line naming the waiting valid/ready pair; a design that keeps moving, or is quiet
// for less than the limit, runs to its end with its time unchanged.
#include <gtest/gtest.h>

#include "reference/error.h"
#include "testbench/common/simulation.h"

using namespace sc_core;

namespace {

// A producer that offers a word from cycle `start_at` on, and a consumer that takes one only
// when `accept` says so; `stop_after` words end the simulation.
SC_MODULE(Link) {
  sc_clock clk{"clk", 10, SC_NS};
  sc_signal<bool> word_valid{"word_valid"}, word_ready{"word_ready"};
  sc_signal<unsigned> taken{"taken"};
  uint64_t cycle = 0, start_at = 0, quiet_from = ~0ull, quiet_until = 0;
  unsigned stop_after = ~0u;
  bool accept = true;
  SC_CTOR(Link) {
    SC_METHOD(tick);
    sensitive << clk.posedge_event();
    dont_initialize();
  }
  void tick() {
    ++cycle;
    if (word_valid.read() && word_ready.read()) taken.write(taken.read() + 1);
    if (taken.read() >= stop_after) sc_stop();
    word_valid.write(cycle >= start_at);
    const bool quiet = cycle >= quiet_from && cycle < quiet_until;
    word_ready.write(accept && !quiet);
  }
};

}  // namespace

TEST(Watchdog, ADeadlockStopsWithTheWaitingPairNamed) {
  Link link("link");
  link.accept = false;  // the consumer never takes the word: the producer waits forever
  vrw::sc::SimulationOptions o;
  o.stall_cycles = 1000;
  vrw::sc::Simulation sim("watchdog test", o);
  try {
    sim.run();
    FAIL() << "the deadlock was not detected";
  } catch (const vrw::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("watchdog test: deadlock: no signal changed for"), std::string::npos) << m;
    EXPECT_NE(m.find("link.word_valid high, link.word_ready low"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
  }
  EXPECT_LT(sc_time_stamp(), sc_time(10 * 2000, SC_NS)) << "stopped within the limit and a check interval";
}

TEST(Watchdog, AQuietSpellShorterThanTheLimitIsNotADeadlock) {
  Link link("link");
  link.quiet_from = 100;  // nothing moves for 900 cycles, then the words flow again
  link.quiet_until = 1000;
  link.stop_after = 3000;
  vrw::sc::SimulationOptions o;
  o.stall_cycles = 1000;
  vrw::sc::Simulation sim("watchdog test", o);
  EXPECT_NO_THROW(sim.run());
  EXPECT_EQ(link.taken.read(), 3001u);  // the edge that sees 3000 stops, and takes one more
  // Slicing the run for the watchdog does not move the end: 3000 words + 900 quiet cycles.
  EXPECT_EQ(link.cycle, 3000u + 900u + 2u) << "now at " << sc_time_stamp();
}
