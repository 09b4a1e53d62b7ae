#include "testbench/common/simulation.h"

#include <tlm_utils/tlm_quantumkeeper.h>

#include <algorithm>
#include <cstdio>

#include "reference/error.h"
#include "reference/progress.h"
#include "testbench/common/watchdog.h"

namespace vrw::sc {

Simulation::Simulation(const std::string& who, const SimulationOptions& o)
    : who_(who), stall_cycles_(o.stall_cycles), t0_(std::chrono::steady_clock::now()) {
  install_report_handler();
  claim_elaboration(who);
  tlm_utils::tlm_quantumkeeper::set_global_quantum(o.quantum);
  vcd_ = std::make_unique<VcdTrace>(o.vcd);
  vcd_path_ = vcd_->path();
}

Simulation::~Simulation() = default;

namespace {
// sc_start, with an exception a process threw rethrown as itself (not as SystemC's report).
template <typename Start>
void start(Start&& fn) {
  try {
    fn();
  } catch (...) {
    if (std::exception_ptr p = take_pending_exception()) std::rethrow_exception(p);
    throw;
  }
}
}  // namespace

void Simulation::run() { run_until(nullptr); }

void Simulation::run(const sc_core::sc_time& duration) { run_until(&duration); }

void Simulation::run_until(const sc_core::sc_time* duration) {
  using namespace sc_core;
  Progress bar(who_);
  StallWatchdog watchdog(stall_cycles_);
  if (vcd_ && vcd_->windowed()) {
    // The window is given in cycles of the fastest clock; an unclocked (TLM) design has none.
    const sc_time period = watchdog.clock_period();
    if (period == SC_ZERO_TIME)
      throw param_error(who_ + ": --trace-from/--trace-cycles count clock cycles, and this model has no clock");
    const TraceWindow w = trace_window();
    vcd_->set_window(period * double(w.from), w.cycles ? period * double(w.from + w.cycles) : sc_max_time());
  }
  if (!bar.active() && !watchdog.armed()) {
    start([&] { duration ? sc_start(*duration) : sc_start(); });
  } else {
    // The same simulation in slices of simulated time, with the progress shown and the
    // watchdog checked between them. EXIT_ON_STARVATION keeps time where the last event
    // left it, so the frame's time is the one an unsliced run gives.
    const sc_time end = duration ? sc_time_stamp() + *duration : sc_max_time();
    const sc_time most = watchdog.check_interval();
    sc_time slice = std::min(sc_time(1, SC_US), most);
    do {
      const sc_time left = end - sc_time_stamp();
      if (left == SC_ZERO_TIME) break;
      const auto w0 = std::chrono::steady_clock::now();
      start([&] { sc_start(std::min(left, slice), SC_EXIT_ON_STARVATION); });
      watchdog.check(who_);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      if (wall < 0.05) slice = std::min(slice * 2, most);  // a few updates a second
      if (wall > 0.5 && slice > sc_time(2, SC_NS)) slice = slice / 2;
      char t[48];
      std::snprintf(t, sizeof t, "%.3f ms simulated", sc_time_stamp().to_seconds() * 1e3);
      bar.update(-1, t);
    } while (sc_get_status() != SC_STOPPED && sc_pending_activity());
  }
  vcd_.reset();  // closes the trace file: a VCD is complete when run() returns
}

double Simulation::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

}  // namespace vrw::sc
