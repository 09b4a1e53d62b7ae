// Transfer functions: piecewise-linear control points over the normalised data
// value (opacity, RGB, specular k_s) and over the normalised gradient magnitude
// (a gradient-opacity factor; VOGUE indexes its LUTs by value and gradient).
// Opacity here is per unit reference length (one voxel of the smallest
// spacing); casters correct it for their step length.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace vrw {

struct Volume;

// f(x) through points (x_i, y_i), x strictly increasing in [0,1], y in [0,1];
// constant beyond the end points.
class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;
  explicit PiecewiseLinear(double constant) : pts_{{0.0, constant}} {}
  // Validates; `what` names the function in the error message.
  PiecewiseLinear(std::vector<std::pair<double, double>> pts, const std::string& what);
  double operator()(double x) const;
  const std::vector<std::pair<double, double>>& points() const { return pts_; }

 private:
  std::vector<std::pair<double, double>> pts_{{0.0, 0.0}};
};

struct TransferFunction {
  PiecewiseLinear opacity{0.0};
  std::array<PiecewiseLinear, 3> color{PiecewiseLinear(1.0), PiecewiseLinear(1.0), PiecewiseLinear(1.0)};
  PiecewiseLinear gradient_opacity{1.0};  // over |g| / gradient_max
  PiecewiseLinear specular{0.3};          // k_s over value
  // Gradient magnitude (normalised value per reference length) mapped to 1.0.
  double gradient_max = 0.5;

  // Presets: "ramp" (opacity rising over the upper range, grey), "ml" (a shell
  // around 0.5 for Marschner-Lobb), "ct" (bone-like for CT scans).
  static TransferFunction preset(const std::string& name);
  // JSON: {"units": "native"|"normalized", "opacity": [[v,a],...],
  //        "color": [[v,r,g,b],...] (or "red"/"green"/"blue": [[v,c],...]), "specular": [[v,ks],...],
  //        "gradient_opacity": [[g,a],...], "gradient_max": 0.5}
  // Native units (the default) are converted with vol.normalize(); points
  // outside the volume's value window are an error.
  static TransferFunction from_json(const nlohmann::json& j, const Volume* vol, const std::string& what);
  static TransferFunction load(const std::string& path, const Volume* vol);
  nlohmann::json to_json() const;
};

// Parse "v:a,v:a,..." (2 fields) or "v:r:g:b,..." (4 fields) into points.
std::vector<std::vector<double>> parse_point_list(const std::string& s, size_t fields, const std::string& what);

}  // namespace vrw
