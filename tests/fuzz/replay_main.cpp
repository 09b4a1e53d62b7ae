// Replays fuzz inputs without libFuzzer: each argument is a file or a directory of files, fed to
// the target's LLVMFuzzerTestOneInput in name order. After "--refused", every input must be
// refused (the regressions: each was a finding that is now a clear one-line refusal). The regression tests run the
// committed findings and hand-written seeds this way in every build (and under the sanitizers in CI).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::path, bool>> files;  // (input, must be refused)
  bool refused = false;
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (std::string(argv[i]) == "--refused") {
      refused = true;
    } else if (fs::is_directory(p)) {
      std::vector<fs::path> in;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file()) in.push_back(e.path());
      std::sort(in.begin(), in.end());
      for (const auto& f : in) files.emplace_back(f, refused);
    } else if (fs::is_regular_file(p)) {
      files.emplace_back(p, refused);
    } else {
      std::fprintf(stderr, "replay: %s is neither a file nor a directory\n", argv[i]);
      return 2;
    }
  }
  for (const auto& [f, must_refuse] : files) {
    vrw::fuzz::must_refuse() = must_refuse;
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replay: %zu inputs, no finding\n", files.size());
  return files.empty() ? 1 : 0;
}
