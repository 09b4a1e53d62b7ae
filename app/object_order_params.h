// The shared render options mapped onto the object-order (VIRIM, Heidelberg model) parameters,
// for `vrw object-order` and the VIRIM model's `vrw virim`, which render the same way.
#pragma once
#include <string>

#include "reference/object_order/object_order_params.h"
#include "reference/render_params.h"

namespace vrw::cli {

// View, TF, step, shading constants and threads from `rp`; filter, shading model, data cube,
// z-gradient and the second light from the named choices (validated by their parsers).
vrw::oo::ObjectOrderParams object_order_params(const RenderParams& rp, const std::string& filter,
                                               const std::string& shading, const std::string& cube,
                                               const std::string& zgrad, double light_angle, bool light_right);

}  // namespace vrw::cli
