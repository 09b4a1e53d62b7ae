// The view the VIRIM bench tests render: bit-accurate object order, the "ml" shell TF, one
// sample per voxel spacing unless given.
#pragma once
#include "reference/object_order/object_order_params.h"
#include "reference/transfer_function.h"

namespace vrw::virim_tests {

inline oo::ObjectOrderParams view(int w, int h, double az, double el, double step = 1.0) {
  oo::ObjectOrderParams p;
  p.view.width = w, p.view.height = h, p.view.azimuth = az, p.view.elevation = el;
  p.step = step;
  p.tf = TransferFunction::preset("ml");
  p.bit_accurate = true;
  return p;
}

}  // namespace vrw::virim_tests
