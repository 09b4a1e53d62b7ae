#include "testbench/common/vcd_window.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "reference/error.h"

namespace vrw::sc {

VcdWindowFilter::VcdWindowFilter(const std::string& pipe_path, const std::string& out_path,
                                 const std::string& date_text)
    : pipe_(pipe_path), out_(out_path), date_(date_text) {
  std::remove(pipe_.c_str());
  if (mkfifo(pipe_.c_str(), 0600) != 0) throw output_error(pipe_, "cannot create the pipe for the VCD window");
  thread_ = std::thread([this] { run(); });
}

VcdWindowFilter::~VcdWindowFilter() { finish(); }

bool VcdWindowFilter::finish() {
  if (finished_) return ok_;
  finished_ = true;
  // SystemC may never have opened its file (refused before the first time step): then open the
  // writing end ourselves, so the thread's blocking open returns and it sees the end of the
  // stream. A non-blocking open succeeds only once the thread waits in its open: retry until then.
  while (!opened_) {
    const int fd = open(pipe_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) {
      close(fd);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  thread_.join();
  std::remove(pipe_.c_str());
  return ok_;
}

namespace {
// The identifier of a value-change line: "1!" -> "!", "b101 #" -> "#", "r0.5 %" -> "%".
std::string id_of(const std::string& line) {
  if (line.empty()) return "";
  const char c = line[0];
  if (c == 'b' || c == 'B' || c == 'r' || c == 'R') {
    const size_t sp = line.find(' ');
    return sp == std::string::npos ? "" : line.substr(sp + 1);
  }
  return line.substr(1);
}
}  // namespace

void VcdWindowFilter::run() {
  FILE* in = std::fopen(pipe_.c_str(), "r");  // blocks until SystemC (or finish()) opens the other end
  opened_ = true;
  if (!in) return;
  FILE* out = std::fopen(out_.c_str(), "w");
  enum { kHeader, kBefore, kIn, kAfter } phase = kHeader;
  std::map<std::string, std::string> value;  // id -> its last value-change line
  bool in_date = false, good = out != nullptr;
  char* buf = nullptr;
  size_t cap = 0;
  ssize_t n;
  while ((n = getline(&buf, &cap, in)) > 0) {
    std::string line(buf, size_t(n));
    if (!line.empty() && line.back() == '\n') line.pop_back();
    if (!out) continue;  // drain, so SystemC never blocks on a full pipe
    if (phase == kHeader) {
      if (in_date) {
        if (line.find("$end") != std::string::npos) in_date = false;
        continue;
      }
      if (line.rfind("$date", 0) == 0) {
        std::fprintf(out, "$date\n     %s\n$end\n", date_.c_str());
        in_date = line.find("$end") == std::string::npos;
        continue;
      }
      std::fprintf(out, "%s\n", line.c_str());
      if (line.find("$enddefinitions") != std::string::npos) {
        phase = kBefore;
        std::fprintf(out, "$comment\nCycle window of the run: values from time %llu to %llu only.\n$end\n",
                     (unsigned long long)from_.load(), (unsigned long long)to_.load());
      }
      continue;
    }
    if (line.empty()) continue;
    if (line[0] == '#') {
      const uint64_t t = std::strtoull(line.c_str() + 1, nullptr, 10);
      if (phase == kBefore && t >= from_) {
        std::fprintf(out, "#%llu\n$dumpvars\n", (unsigned long long)from_.load());
        for (const auto& [id, v] : value) std::fprintf(out, "%s\n", v.c_str());
        std::fprintf(out, "$end\n");
        phase = kIn;
        if (t == from_) continue;
      }
      if (phase == kIn && t >= to_) {
        std::fprintf(out, "#%llu\n", (unsigned long long)to_.load());
        phase = kAfter;
      }
      if (phase == kIn) std::fprintf(out, "%s\n", line.c_str());
      continue;
    }
    if (line[0] == '$') {  // $dumpvars, $end, $comment of the dump itself
      if (phase == kIn) std::fprintf(out, "%s\n", line.c_str());
      continue;
    }
    if (phase == kBefore) {
      value[id_of(line)] = line;
    } else if (phase == kIn) {
      std::fprintf(out, "%s\n", line.c_str());
    }
  }
  std::free(buf);
  std::fclose(in);
  if (out) good = std::fclose(out) == 0 && good;
  ok_ = good;
}

}  // namespace vrw::sc
