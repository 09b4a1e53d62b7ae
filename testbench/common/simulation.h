// The elaboration runner every bench uses: one object per simulated design.
//
//   Simulation sim("Cube-3 RTL bench", {vcd_stem});   // claims the process's one elaboration,
//   ... build modules ...                              // routes SystemC reports into vrw::Error,
//   machine.trace(sim.vcd());                          // sets the global quantum once
//   sim.run();                                         // sc_start(); closes the VCD; wall time
//
// The global TLM quantum is set here, by the bench, never inside a module.
#pragma once
#include <chrono>
#include <memory>
#include <string>
#include <systemc>

#include "testbench/common/sc_support.h"

namespace vrw::sc {

struct SimulationOptions {
  std::string vcd;  // VCD path without .vcd; empty: no waveform
  sc_core::sc_time quantum = sc_core::sc_time(10, sc_core::SC_US);
  // Deadlock watchdog (watchdog.h): a clocked design in which no signal changes for this many
  // cycles of its fastest clock stops with an error naming the waiting valid/ready pairs.
  // 0 turns it off. Ten million cycles is seconds of wall time and no real frame's quiet spell.
  uint64_t stall_cycles = 10'000'000;
};

class Simulation {
 public:
  Simulation(const std::string& who, const SimulationOptions& o = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  VcdTrace& vcd() { return *vcd_; }
  // Runs to completion (sc_stop or no more events), or for `duration`; closes the VCD.
  // On a terminal (and not --quiet) it shows the simulated time after a second; a clocked
  // design that deadlocks stops with an Error naming what waits (SimulationOptions).
  void run();
  void run(const sc_core::sc_time& duration);
  double wall_seconds() const;  // since construction (elaboration included)
  std::string vcd_path() const { return vcd_path_; }

 private:
  void run_until(const sc_core::sc_time* duration);
  std::string who_;
  uint64_t stall_cycles_;
  std::unique_ptr<VcdTrace> vcd_;
  std::string vcd_path_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace vrw::sc
