#include "app/object_order_params.h"

namespace vrw::cli {

vrw::oo::ObjectOrderParams object_order_params(const RenderParams& rp, const std::string& filter,
                                               const std::string& shading, const std::string& cube,
                                               const std::string& zgrad, double light_angle, bool light_right) {
  namespace oo = vrw::oo;
  oo::ObjectOrderParams p;
  p.view = rp.view;
  p.tf = rp.tf;
  p.step = rp.step;
  p.ambient = rp.ambient;
  p.diffuse = rp.diffuse;
  p.specular_power = rp.specular_power;
  p.ert_threshold = rp.ert_threshold;
  p.threads = rp.threads;
  p.bit_accurate = rp.bit_accurate;
  p.filter = oo::filter_from_string(filter);
  p.shading = rp.shading ? oo::shading_model_from_string(shading) : oo::ShadingModel::kNone;
  p.cube = oo::data_cube_from_string(cube);
  p.z_gradient = oo::z_gradient_from_string(zgrad);
  p.light_angle = light_angle;
  p.light_from_left = !light_right;
  return p;
}

}  // namespace vrw::cli
