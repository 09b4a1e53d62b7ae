// NRRD with an attached header (.nrrd): header and data in one file, any encoding teem reads
// (raw, ascii, hex, gzip), through vrw::load_nrrd as `vrw render x.nrrd` calls it.
#include "reference/volume_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = vrw::fuzz::work_dir().write("in.nrrd", data, size);
  vrw::LoadOptions opt;
  opt.max_bytes = vrw::fuzz::kMaxVolumeBytes;
  try {
    const vrw::Volume v = vrw::load_nrrd(path, opt);
    if (v.data.size() != v.voxel_count()) std::abort();
    vrw::fuzz::accepted();
  } catch (const vrw::Error& e) {
    vrw::fuzz::check_refusal(e);
  }
  return 0;
}
