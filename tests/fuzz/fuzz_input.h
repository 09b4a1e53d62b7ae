// Shared by the fuzz targets: the parsers take paths, as vrw gives them, so each input is written
// to a file of a per-process directory in memory (/dev/shm when there is one), and a failure must
// be a vrw::Error of one line (the README's promise). Anything else escaping a parser (another
// exception type, a sanitizer report, an allocation above libFuzzer's -malloc_limit_mb) is a
// finding.
#pragma once
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "reference/error.h"

namespace vrw::fuzz {

// Volumes in the fuzz targets stay small, so an execution is fast; the size checks are what is
// being exercised, not the allocator.
inline constexpr size_t kMaxVolumeBytes = size_t(4) << 20;

class WorkDir {
 public:
  WorkDir() {
    const char* base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    dir_ = std::string(base) + "/vrw_fuzz_" + std::to_string(getpid());
    mkdir(dir_.c_str(), 0700);
  }
  ~WorkDir() {
    for (const File& f : files_) {
      ::close(f.fd);
      std::remove(f.path.c_str());
    }
    rmdir(dir_.c_str());
  }
  // Writes `size` bytes to <dir>/<name> and returns the path. Each file stays open from its first
  // input on and is rewritten in place (pwrite, ftruncate): an fopen/fclose per input cost 15-25 %
  // of a target's CPU (20,000 inputs from the seeds: fuzz_off 1.62 -> 1.23 s, fuzz_tf_json
  // 2.83 -> 2.44 s, user + system, three runs each, interleaved).
  std::string write(const std::string& name, const uint8_t* data, size_t size) {
    const std::string p = dir_ + "/" + name;
    int fd = -1;
    for (const File& f : files_)
      if (f.path == p) fd = f.fd;
    if (fd < 0) {
      fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd < 0) std::abort();
      files_.push_back({p, fd});
    }
    for (size_t done = 0; done < size;) {
      const ssize_t n = ::pwrite(fd, data + done, size - done, off_t(done));
      if (n <= 0) std::abort();
      done += size_t(n);
    }
    if (::ftruncate(fd, off_t(size)) != 0) std::abort();
    return p;
  }
  const std::string& dir() const { return dir_; }

 private:
  struct File {
    std::string path;
    int fd;
  };
  std::string dir_;
  std::vector<File> files_;
};

inline WorkDir& work_dir() {
  static WorkDir d;
  return d;
}

// VRW_FUZZ_VERBOSE=1: say for each input whether it was accepted or why it was refused (to check
// that the seeds reach past the first check).
inline bool verbose() {
  static const bool v = std::getenv("VRW_FUZZ_VERBOSE") != nullptr;
  return v;
}
// Set by the replay for regression inputs: each of them must be refused.
inline bool& must_refuse() {
  static bool b = false;
  return b;
}
inline void accepted() {
  if (verbose()) std::fprintf(stderr, "fuzz: accepted\n");
  if (must_refuse()) {
    std::fprintf(stderr, "fuzz: a regression input that must be refused was accepted\n");
    std::abort();
  }
}

// A refused input: one line, not empty. A message of two lines breaks vrw's stderr promise.
inline void check_refusal(const vrw::Error& e) {
  const char* m = e.what();
  if (verbose()) std::fprintf(stderr, "fuzz: refused: %s\n", m);
  if (m[0] == '\0' || std::strchr(m, '\n') != nullptr) {
    std::fprintf(stderr, "fuzz: refusal is not one line: [%s]\n", m);
    std::abort();
  }
}

}  // namespace vrw::fuzz
