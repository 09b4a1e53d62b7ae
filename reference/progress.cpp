#include "reference/progress.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>

namespace vrw {

namespace {
std::atomic<bool> g_enabled{true};
}

void set_progress_enabled(bool on) { g_enabled = on; }
bool progress_enabled() { return g_enabled; }

Progress::Progress(std::string what, bool enabled)
    : what_(std::move(what)),
      on_(enabled && g_enabled && isatty(STDERR_FILENO)),
      t0_(std::chrono::steady_clock::now()),
      last_(t0_) {}

Progress::~Progress() {
  if (shown_) std::fprintf(stderr, "\r%*s\r", 79, "");
}

void Progress::update(double fraction, const std::string& detail) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - t0_).count();
  if (since < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.2) return;
  last_ = now;
  shown_ = true;
  char pct[16] = "";
  if (fraction >= 0) std::snprintf(pct, sizeof pct, " %3d%%", std::min(100, int(fraction * 100)));
  std::fprintf(stderr, "\r%-.40s%s %s (%.0f s)   ", what_.c_str(), pct, detail.c_str(), since);
  std::fflush(stderr);
}

}  // namespace vrw
