// NRRD with a detached header (.nhdr) and its data file. The input is the header, a NUL byte, then
// the data file's bytes (d.raw beside the header; the seeds' headers name it "data file: d.raw").
// Without a NUL the whole input is the header and the data file is empty.
#include <cstring>

#include "reference/volume_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t hsize = nul ? size_t(nul - data) : size;
  auto& wd = vrw::fuzz::work_dir();
  const std::string hdr = wd.write("h.nhdr", data, hsize);
  wd.write("d.raw", nul ? nul + 1 : data, nul ? size - hsize - 1 : 0);
  vrw::LoadOptions opt;
  opt.max_bytes = vrw::fuzz::kMaxVolumeBytes;
  try {
    const vrw::Volume v = vrw::load_nrrd(hdr, opt);
    if (v.data.size() != v.voxel_count()) std::abort();
    vrw::fuzz::accepted();
  } catch (const vrw::Error& e) {
    vrw::fuzz::check_refusal(e);
  }
  return 0;
}
