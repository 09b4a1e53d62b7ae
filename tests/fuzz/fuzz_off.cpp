// Tetrahedral meshes in .off text ("nv nt", vertices "x y z s", cells of four indices), through
// vrw::vfray::read_mesh as `vrw vfray x.off` and `vrw cell x.off` call it (reading and
// finish_mesh: validation, connectivity, boundary orientation).
#include "tests/fuzz/fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vrw::fuzz::mesh_target(data, size, "in.off");
}
