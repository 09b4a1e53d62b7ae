// Progress on the terminal for anything that may run over a second: casters,
// VF-Ray, every model's simulation. It shows nothing when stderr is not a
// terminal, when the run is quiet, or until a second has passed, so short runs
// and logs stay clean; the line is cleared when the run ends.
#pragma once
#include <chrono>
#include <string>

namespace vrw {

// Process-wide switch: --quiet turns it off (models have no RenderParams to carry it).
void set_progress_enabled(bool on);
bool progress_enabled();

class Progress {
 public:
  // Shown only when `enabled`, progress_enabled() and stderr is a terminal.
  Progress(std::string what, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // fraction in [0, 1], or < 0 when unknown; detail is printed after it.
  // Cheap to call often: prints at most five times a second.
  void update(double fraction, const std::string& detail = "");
  bool active() const { return on_; }

 private:
  std::string what_;
  bool on_ = false, shown_ = false;
  std::chrono::steady_clock::time_point t0_, last_;
};

}  // namespace vrw
