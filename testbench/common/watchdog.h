// The deadlock watchdog every clocked simulation runs under (Simulation::run).
//
// A clocked RTL model never runs out of events: a deadlocked one would simulate its idle clock
// forever. Between slices of simulated time the watchdog takes a snapshot of every signal in the
// design but the clocks; when none has changed for `stall_cycles` periods of the fastest clock,
// it stops the run with one line naming the valid/ready pairs that are waiting (valid high,
// ready low: the producer is blocked by that consumer). Event-driven (TLM) designs without a
// clock end by starvation instead and are not watched.
#pragma once
#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

namespace vrw::sc {

class StallWatchdog {
 public:
  // Collects the signals and the clocks of the elaborated design.
  explicit StallWatchdog(uint64_t stall_cycles);
  bool armed() const { return period_ != sc_core::SC_ZERO_TIME && !signals_.empty() && stall_cycles_ > 0; }
  // The fastest clock's period (zero when the design has no clock).
  sc_core::sc_time clock_period() const { return period_; }
  // The simulated time the watchdog may let pass between two checks.
  sc_core::sc_time check_interval() const;
  // After a slice: throws vrw::Error (exit code internal) when the design has stalled.
  void check(const std::string& who);
  // "A_valid high, A_ready low; ...": the waiting pairs now.
  std::string waiting_pairs() const;

 private:
  std::string snapshot() const;
  uint64_t stall_cycles_;
  sc_core::sc_time period_ = sc_core::SC_ZERO_TIME;
  std::vector<sc_core::sc_object*> signals_;
  std::string last_;
  sc_core::sc_time last_change_ = sc_core::SC_ZERO_TIME;
};

}  // namespace vrw::sc
