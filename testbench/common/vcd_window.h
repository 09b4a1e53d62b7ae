// A cycle window on a VCD: SystemC writes the whole dump into a named pipe, and a thread keeps
// only [from, to) of it in the real file (the header, the values at `from` as a $dumpvars, the
// changes in the window), so a frame of billions of value changes gives a small file and never
// a large temporary one. It also fixes the $date, as VcdTrace does for whole dumps.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace vrw::sc {

class VcdWindowFilter {
 public:
  // Creates the pipe at `pipe_path` (what SystemC opens) and starts the thread writing `out_path`.
  VcdWindowFilter(const std::string& pipe_path, const std::string& out_path, const std::string& date_text);
  ~VcdWindowFilter();  // finish() if not done
  VcdWindowFilter(const VcdWindowFilter&) = delete;
  VcdWindowFilter& operator=(const VcdWindowFilter&) = delete;
  // The window in VCD time units; set before the simulation writes its first time step.
  void set_window(uint64_t from, uint64_t to) {
    from_ = from;
    to_ = to;
  }
  // After SystemC closed its file: waits for the thread, removes the pipe. True when the output
  // was written completely.
  bool finish();

 private:
  void run();
  std::string pipe_, out_, date_;
  std::atomic<uint64_t> from_{0}, to_{UINT64_MAX};
  std::atomic<bool> opened_{false}, ok_{false};
  std::thread thread_;
  bool finished_ = false;
};

}  // namespace vrw::sc
