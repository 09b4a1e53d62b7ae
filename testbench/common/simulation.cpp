#include "testbench/common/simulation.h"

#include <tlm_utils/tlm_quantumkeeper.h>

namespace vrw::sc {

Simulation::Simulation(const std::string& who, const SimulationOptions& o)
    : who_(who), t0_(std::chrono::steady_clock::now()) {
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

void Simulation::run() {
  start([] { sc_core::sc_start(); });
  vcd_.reset();  // closes the trace file: a VCD is complete when run() returns
}

void Simulation::run(const sc_core::sc_time& duration) {
  start([&] { sc_core::sc_start(duration); });
  vcd_.reset();
}

double Simulation::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

}  // namespace vrw::sc
