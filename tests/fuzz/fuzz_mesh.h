// The mesh targets' one body (.off and legacy VTK): the file through vrw::vfray::read_mesh as
// `vrw vfray` and `vrw cell` read it; an accepted mesh has every cell's vertices in range, and
// anything else must be a one-line refusal.
#pragma once
#include "reference/vfray/mesh_io.h"
#include "tests/fuzz/fuzz_input.h"

namespace vrw::fuzz {

inline int mesh_target(const uint8_t* data, size_t size, const char* file_name) {
  const std::string path = work_dir().write(file_name, data, size);
  try {
    const vfray::TetMesh m = vfray::read_mesh(path);
    for (const auto& c : m.lc)
      for (int v : c.v)
        if (v < 0 || size_t(v) >= m.lv.size()) std::abort();
    accepted();
  } catch (const Error& e) {
    check_refusal(e);
  }
  return 0;
}

}  // namespace vrw::fuzz
