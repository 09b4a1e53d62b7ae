// Tetrahedral meshes in .off text ("nv nt", vertices "x y z s", cells of four indices), through
// vrw::vfray::read_mesh as `vrw vfray x.off` and `vrw cell x.off` call it (reading and
// finish_mesh: validation, connectivity, boundary orientation).
#include "reference/vfray/mesh_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = vrw::fuzz::work_dir().write("in.off", data, size);
  try {
    const vrw::vfray::TetMesh m = vrw::vfray::read_mesh(path);
    for (const auto& c : m.lc)
      for (int v : c.v)
        if (v < 0 || size_t(v) >= m.lv.size()) std::abort();
    vrw::fuzz::accepted();
  } catch (const vrw::Error& e) {
    vrw::fuzz::check_refusal(e);
  }
  return 0;
}
