// The views the Cube-3 timing tests run: a 32x32 image of Marschner-Lobb's thin shell, the
// bit-accurate datapath, one golden thread (the frame's timing does not depend on the image).
#pragma once
#include "reference/hybrid/hybrid_params.h"
#include "reference/transfer_function.h"

namespace vrw::bench::cube3 {

inline HybridParams view(double az, double el) {
  HybridParams p;
  p.render.view.azimuth = az;
  p.render.view.elevation = el;
  p.render.view.width = p.render.view.height = 32;
  p.render.tf = TransferFunction::preset("ml");
  p.render.bit_accurate = true;
  p.render.threads = 1;
  return p;
}

}  // namespace vrw::bench::cube3
