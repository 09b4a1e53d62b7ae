// The view every Cell image test renders: emission-absorption (VF-Ray has no shading), one
// thread (the golden is bit-identical for any count; one keeps the tests light).
#pragma once
#include <string>

#include "reference/render_params.h"

namespace vrw::cell_tests {

// The tetrahedral meshes (../shared/data/tetra/).
inline const std::string kTetra = std::string(VRW_DATA_DIR) + "/tetra/";

inline RenderParams view(int size, double az = 30, double el = 20) {
  RenderParams p;
  p.shading = false;
  p.view.width = p.view.height = size;
  p.view.azimuth = az;
  p.view.elevation = el;
  p.threads = 1;
  return p;
}

}  // namespace vrw::cell_tests
