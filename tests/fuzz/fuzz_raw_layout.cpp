// Raw volumes with the layout options: the input is vrw's volume options, one token per line
// (e.g. "--raw-dims\n4,4,2\n--raw-type\nuint16\n--big-endian"), a NUL byte, then the raw file's
// bytes. The options go through the same CLI11 definitions as `vrw render` (app/options.cpp) and
// VolumeOptions::load(); the volume is always the file written here, never a generator.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstring>

#include "app/options.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t asize = nul ? size_t(nul - data) : size;
  const std::string path = vrw::fuzz::work_dir().write("d.raw", nul ? nul + 1 : data, nul ? size - asize - 1 : 0);
  std::vector<std::string> args;  // CLI11 takes them last first
  const std::string text(reinterpret_cast<const char*>(data), asize);
  size_t start = 0;
  while (start <= text.size() && args.size() < 64) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) args.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::reverse(args.begin(), args.end());
  CLI::App app;
  vrw::cli::VolumeOptions vo;
  vo.add(app);
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    return 0;  // vrw prints CLI11's message and exits 2
  }
  vo.spec = path;
  if (!(vo.max_memory_mib <= double(vrw::fuzz::kMaxVolumeBytes >> 20)))
    vo.max_memory_mib = double(vrw::fuzz::kMaxVolumeBytes >> 20);
  try {
    const vrw::Volume v = vo.load();
    if (v.data.size() != v.voxel_count()) std::abort();
    vrw::fuzz::accepted();
  } catch (const vrw::Error& e) {
    vrw::fuzz::check_refusal(e);
  }
  return 0;
}
