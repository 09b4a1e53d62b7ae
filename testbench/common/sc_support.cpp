#include "testbench/common/sc_support.h"

#include "testbench/common/vcd_window.h"

#include <sysc/tracing/sc_tracing_ids.h>  // SC_ID_TRACING_CLOSE_EMPTY_FILE_

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "reference/error.h"
#include "reference/image.h"  // check_writable

namespace vrw::sc {
namespace {

void (*warning_hook)(const std::string&) = nullptr;
std::exception_ptr pending;  // an exception a process threw, while SystemC reports it

void handler(const sc_core::sc_report& rep, const sc_core::sc_actions& actions) {
  const auto sev = rep.get_severity();
  if (sev == sc_core::SC_INFO) return;
  if (sev == sc_core::SC_WARNING) {
    // Warnings stay visible but do not stop a run.
    sc_core::sc_report_handler::default_handler(rep,
                                                actions & ~(sc_core::SC_THROW | sc_core::SC_ABORT | sc_core::SC_STOP));
    if (warning_hook) warning_hook(std::string("SystemC warning ") + rep.get_msg_type() + ": " + rep.get_msg());
    return;
  }
  if (std::string(rep.get_msg_type()) == "uncaught exception" && std::current_exception()) {
    // A process threw (a host's failed access, a block's internal error). SystemC is inside its
    // own catch block and expects an sc_report back; keep the original exception, let the
    // default handler throw the report, and take_pending_exception() rethrows the original
    // after sc_start (Simulation::run does), so its message and exit code survive.
    pending = std::current_exception();
    sc_core::sc_report_handler::default_handler(rep, actions & ~(sc_core::SC_DISPLAY | sc_core::SC_ABORT));
    return;
  }
  throw Error(kExitInternal, std::string("SystemC ") + rep.get_msg_type() + ": " + rep.get_msg());
}

bool claimed = false;
std::string claimed_by;

}  // namespace

std::exception_ptr take_pending_exception() {
  std::exception_ptr p = pending;
  pending = nullptr;
  return p;
}

void set_warning_hook(void (*hook)(const std::string&)) { warning_hook = hook; }

void install_report_handler() { sc_core::sc_report_handler::set_handler(handler); }

void claim_elaboration(const std::string& who) {
  if (claimed || sc_core::sc_get_status() != sc_core::SC_ELABORATION)
    throw Error(kExitInternal, "SystemC elaborates once per process: " + who + " cannot be built after " +
                                   (claimed_by.empty() ? std::string("a started simulation") : claimed_by) +
                                   "; run each SystemC test in its own process (ctest does)");
  claimed = true;
  claimed_by = who;
}

namespace {
TraceWindow g_window;
}

void set_trace_window(uint64_t from_cycle, uint64_t cycles) {
  g_window.set = true;
  g_window.from = from_cycle;
  g_window.cycles = cycles;
}
TraceWindow trace_window() { return g_window; }

VcdTrace::VcdTrace(const std::string& path) : path_(path), exceptions_(std::uncaught_exceptions()) {
  if (!path.empty()) {
    check_writable(path + ".vcd");
    // Written under a temporary name beside the target and renamed when closed, as every other
    // output is: a run that fails leaves no half-written waveform.
    tmp_ = path + ".partial-" + std::to_string(getpid());
    // With a window SystemC writes into a pipe and a filter keeps the window (vcd_window.h).
    if (g_window.set) window_ = std::make_unique<VcdWindowFilter>(tmp_ + ".vcd", tmp_ + ".window.vcd", kVcdDate);
    tf_ = sc_core::sc_create_vcd_trace_file(tmp_.c_str());
    if (!tf_) throw output_error(path + ".vcd", "cannot create VCD trace file");
    tf_->set_time_unit(1, sc_core::SC_PS);
  }
}

void VcdTrace::set_window(const sc_core::sc_time& from, const sc_core::sc_time& to) {
  // The VCD's time unit is 1 ps (set_time_unit above).
  if (window_)
    window_->set_window(uint64_t(from.to_seconds() * 1e12 + 0.5),
                        to == sc_core::sc_max_time() ? UINT64_MAX : uint64_t(to.to_seconds() * 1e12 + 0.5));
}

namespace {

// SystemC heads a VCD with the local date and time; the same run must give the same file
// (tests/determinism/), so the date is overwritten in place, with the same length, by a fixed text.
void drop_vcd_date(const std::string& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  char head[128] = {};
  f.read(head, sizeof head);
  const std::string h(head, size_t(f.gcount()));
  const std::string open = "$date\n";
  const size_t end = h.find("\n$end");
  if (h.compare(0, open.size(), open) != 0 || end == std::string::npos) return;
  std::string text = "     " + std::string(kVcdDate);
  text.resize(end - open.size(), ' ');
  f.clear();
  f.seekp(std::streamoff(open.size()));
  f.write(text.data(), std::streamsize(text.size()));
}

}  // namespace

VcdTrace::~VcdTrace() {
  if (!tf_) return;
  // A run refused before its first cycle closes an empty trace file: the refusal is the one
  // line the user sees, not SystemC's warning about the empty file.
  if (std::uncaught_exceptions() > exceptions_)
    sc_core::sc_report_handler::set_actions(sc_core::SC_ID_TRACING_CLOSE_EMPTY_FILE_, sc_core::SC_DO_NOTHING);
  sc_core::sc_close_vcd_trace_file(tf_);
  std::string tmp = tmp_ + ".vcd";
  bool ok = true;
  if (window_) {
    ok = window_->finish();  // the pipe is gone; the window is in its own file
    tmp = tmp_ + ".window.vcd";
  } else {
    drop_vcd_date(tmp);
  }
  if (!ok || std::uncaught_exceptions() > exceptions_ || std::rename(tmp.c_str(), (path_ + ".vcd").c_str()) != 0)
    std::remove(tmp.c_str());  // closed by a failure (or the rename failed): no partial VCD stays
}

}  // namespace vrw::sc
