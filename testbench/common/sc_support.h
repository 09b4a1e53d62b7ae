// SystemC support shared by every bench and SystemC test.
//
// - SystemC reports of severity error/fatal become vrw::Error exceptions
//   (kExitInternal), so a bench exits with one clear line and a test fails
//   instead of the process aborting.
// - One elaboration per process: SystemC cannot rebuild a design after
//   sc_start. claim_elaboration() throws a clear error when a second design is
//   built in one process (run SystemC tests through ctest, which starts one
//   process per test, or with --gtest_filter naming one test).
// - Warnings are printed; set_warning_hook() lets the test kit turn them into failures.
// - VcdTrace opens a VCD trace file and closes it when it goes out of scope. It writes under a
//   temporary name and renames it when closed, or removes it when closed by an exception. Its
//   $date is a fixed text (kVcdDate), so the same run gives the same file.
#pragma once
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <systemc>

namespace vrw::sc {

void install_report_handler();
// The exception a SystemC process threw during sc_start, if any (see sc_support.cpp); the
// caller of sc_start rethrows it (Simulation::run does).
std::exception_ptr take_pending_exception();
// Called with each SystemC warning (besides printing it). The test kit sets a hook that fails the
// running test, so a warning in a model is a test failure; a bench leaves it unset.
void set_warning_hook(void (*hook)(const std::string& message));
void claim_elaboration(const std::string& who);

// What a VCD's $date holds instead of the time of the run: the same run gives the same file.
inline constexpr const char* kVcdDate = "no date (reproducible)";

// A cycle window for every VCD of this process (--trace-from, --trace-cycles): only cycles
// [from, from + cycles) of the fastest clock are kept (vcd_window.h); cycles 0: to the end.
// Set before the bench runs.
struct TraceWindow {
  bool set = false;
  uint64_t from = 0, cycles = 0;
};
void set_trace_window(uint64_t from_cycle, uint64_t cycles);
TraceWindow trace_window();

class VcdWindowFilter;

class VcdTrace {
 public:
  // `path` without the .vcd suffix (SystemC appends it); empty = no tracing.
  explicit VcdTrace(const std::string& path);
  ~VcdTrace();
  VcdTrace(const VcdTrace&) = delete;
  VcdTrace& operator=(const VcdTrace&) = delete;
  sc_core::sc_trace_file* file() const { return tf_; }
  explicit operator bool() const { return tf_ != nullptr; }
  std::string path() const { return path_.empty() ? "" : path_ + ".vcd"; }
  // With a trace window: the window in simulated time (Simulation::run gives it from the clock).
  bool windowed() const { return window_ != nullptr; }
  void set_window(const sc_core::sc_time& from, const sc_core::sc_time& to);
  template <typename T>
  void trace(const T& obj, const std::string& name) {
    if (tf_) sc_core::sc_trace(tf_, obj, name);
  }

 private:
  sc_core::sc_trace_file* tf_ = nullptr;
  std::unique_ptr<VcdWindowFilter> window_;
  std::string path_, tmp_;
  int exceptions_ = 0;
};

}  // namespace vrw::sc
