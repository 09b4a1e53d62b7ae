// Legacy VTK unstructured grids, ASCII and BINARY (the seeds hold both), through
// vrw::vfray::read_mesh as `vrw vfray x.vtk` calls it.
#include "tests/fuzz/fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vrw::fuzz::mesh_target(data, size, "in.vtk");
}
