// --bits for the hybrid datapath widths, shared by `vrw hybrid` and the Cube-3 model (which
// implements the same datapath): "name=bits,..." over HybridFixedConfig (voxel, pos, weight,
// grad, lut_value, lut_grad, depth, tau, color, ks, normal, accum, warp, warp_weight).
#pragma once
#include <string>

#include "reference/hybrid/hybrid_params.h"

namespace vrw::cli {

void apply_hybrid_bits(HybridFixedConfig& c, const std::string& spec);

}  // namespace vrw::cli
