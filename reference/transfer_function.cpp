#include "reference/transfer_function.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reference/error.h"
#include "reference/volume.h"

namespace vrw {

PiecewiseLinear::PiecewiseLinear(std::vector<std::pair<double, double>> pts, const std::string& what)
    : pts_(std::move(pts)) {
  if (pts_.empty()) throw param_error(what + ": no control points");
  for (size_t i = 0; i < pts_.size(); ++i) {
    const auto [x, y] = pts_[i];
    if (!std::isfinite(x) || x < 0 || x > 1)
      throw param_error(what + ": point " + std::to_string(i) + " has position " + std::to_string(x) +
                        " outside the value range");
    if (!std::isfinite(y) || y < 0 || y > 1)
      throw param_error(what + ": point " + std::to_string(i) + " has value " + std::to_string(y) + " outside [0, 1]");
    if (i > 0 && !(x > pts_[i - 1].first))
      throw param_error(what + ": points out of order at point " + std::to_string(i) +
                        " (positions must strictly increase)");
  }
}

double PiecewiseLinear::operator()(double x) const {
  if (x <= pts_.front().first) return pts_.front().second;
  if (x >= pts_.back().first) return pts_.back().second;
  size_t i = 1;
  while (pts_[i].first < x) ++i;
  const auto [x0, y0] = pts_[i - 1];
  const auto [x1, y1] = pts_[i];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

TransferFunction TransferFunction::preset(const std::string& name) {
  TransferFunction tf;
  if (name == "ramp") {
    tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.15, 0.0}, {1.0, 0.6}}, "ramp opacity");
    tf.color = {PiecewiseLinear({{0.0, 0.3}, {1.0, 1.0}}, "ramp red"),
                PiecewiseLinear({{0.0, 0.3}, {1.0, 0.9}}, "ramp green"),
                PiecewiseLinear({{0.0, 0.4}, {1.0, 0.8}}, "ramp blue")};
  } else if (name == "ml") {
    tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.4, 0.0}, {0.5, 0.6}, {0.6, 0.0}, {1.0, 0.0}}, "ml opacity");
    tf.color = {PiecewiseLinear({{0.4, 1.0}, {0.6, 0.9}}, "ml red"),
                PiecewiseLinear({{0.4, 0.8}, {0.6, 0.9}}, "ml green"),
                PiecewiseLinear({{0.4, 0.5}, {0.6, 1.0}}, "ml blue")};
  } else if (name == "iso") {
    // A soft iso-surface at 0.5: smooth enough in value to render without
    // wood-grain at step 0.5 (the "ml" shell is deliberately hard to sample).
    tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.42, 0.0}, {0.58, 0.85}, {1.0, 0.85}}, "iso opacity");
    tf.color = {PiecewiseLinear({{0.4, 0.95}, {0.7, 0.6}}, "iso red"),
                PiecewiseLinear({{0.4, 0.75}, {0.7, 0.8}}, "iso green"),
                PiecewiseLinear({{0.4, 0.45}, {0.7, 1.0}}, "iso blue")};
  } else if (name == "ct") {
    tf.opacity =
        PiecewiseLinear({{0.0, 0.0}, {0.2, 0.0}, {0.35, 0.08}, {0.5, 0.0}, {0.6, 0.5}, {1.0, 0.9}}, "ct opacity");
    tf.color = {PiecewiseLinear({{0.2, 0.9}, {0.4, 0.8}, {0.6, 1.0}}, "ct red"),
                PiecewiseLinear({{0.2, 0.5}, {0.4, 0.6}, {0.6, 0.95}}, "ct green"),
                PiecewiseLinear({{0.2, 0.3}, {0.4, 0.4}, {0.6, 0.85}}, "ct blue")};
  } else {
    throw param_error("unknown transfer-function preset '" + name + "' (use ramp, ml, iso or ct)");
  }
  return tf;
}

namespace {

PiecewiseLinear curve_from_json(const nlohmann::json& arr, int channel, bool value_axis, const Volume* vol, bool native,
                                const std::string& what) {
  if (!arr.is_array() || arr.empty()) throw param_error(what + ": expected a non-empty array of points");
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : arr) {
    if (!p.is_array() || p.size() < size_t(channel + 2))
      throw param_error(what + ": each point needs " + std::to_string(channel + 2) + " numbers");
    for (const auto& e : p)
      if (!e.is_number()) throw param_error(what + ": point coordinates must be numbers");
    double x = p[0].get<double>();
    if (value_axis && native && vol) {
      if (x < std::min(vol->window_lo, vol->window_hi) || x > std::max(vol->window_lo, vol->window_hi))
        throw param_error(what + ": point at " + std::to_string(x) + " is outside the data range [" +
                          std::to_string(vol->window_lo) + ", " + std::to_string(vol->window_hi) + "]");
      x = vol->normalize(x);
    }
    pts.emplace_back(x, p[size_t(channel) + 1].get<double>());
  }
  return PiecewiseLinear(pts, what);
}

}  // namespace

TransferFunction TransferFunction::from_json(const nlohmann::json& j, const Volume* vol, const std::string& what) {
  if (!j.is_object()) throw input_error(what, "transfer function must be a JSON object");
  TransferFunction tf;
  bool native = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "units" && k != "opacity" && k != "color" && k != "specular" && k != "gradient_opacity" &&
        k != "gradient_max" && k != "red" && k != "green" && k != "blue")
      // The key as JSON text: a key may hold a newline, and the error is one line.
      throw input_error(what, "unknown key " + nlohmann::json(k).dump());
  }
  if (j.contains("units")) {
    const std::string u = j["units"].is_string() ? j["units"].get<std::string>() : "";
    if (u != "native" && u != "normalized") throw input_error(what, "units must be \"native\" or \"normalized\"");
    native = u == "native";
  }
  try {
    if (j.contains("opacity")) tf.opacity = curve_from_json(j["opacity"], 0, true, vol, native, what + " opacity");
    if (j.contains("color"))
      for (int c = 0; c < 3; ++c)
        tf.color[size_t(c)] = curve_from_json(j["color"], c, true, vol, native, what + " color");
    const char* channel_keys[3] = {"red", "green", "blue"};  // per-channel form, as to_json() writes
    for (int c = 0; c < 3; ++c)
      if (j.contains(channel_keys[c]))
        tf.color[size_t(c)] = curve_from_json(j[channel_keys[c]], 0, true, vol, native, what + " " + channel_keys[c]);
    if (j.contains("specular")) tf.specular = curve_from_json(j["specular"], 0, true, vol, native, what + " specular");
    if (j.contains("gradient_opacity"))
      tf.gradient_opacity = curve_from_json(j["gradient_opacity"], 0, false, vol, native, what + " gradient_opacity");
  } catch (const Error& e) {
    throw Error(kExitInput, e.what());
  }
  if (j.contains("gradient_max")) {
    if (!j["gradient_max"].is_number() || !(j["gradient_max"].get<double>() > 0) ||
        !std::isfinite(j["gradient_max"].get<double>()))
      throw input_error(what, "gradient_max must be a positive number");
    tf.gradient_max = j["gradient_max"].get<double>();
  }
  return tf;
}

TransferFunction TransferFunction::load(const std::string& path, const Volume* vol) {
  std::ifstream f(path);
  if (!f) throw input_error(path, "cannot open transfer-function file");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception& e) {
    throw input_error(path, std::string("malformed JSON: ") + e.what());
  }
  return from_json(j, vol, path);
}

nlohmann::json TransferFunction::to_json() const {
  auto curve = [](const PiecewiseLinear& c) {
    nlohmann::json a = nlohmann::json::array();
    for (auto [x, y] : c.points()) a.push_back({x, y});
    return a;
  };
  return {{"units", "normalized"},
          {"opacity", curve(opacity)},
          {"red", curve(color[0])},
          {"green", curve(color[1])},
          {"blue", curve(color[2])},
          {"specular", curve(specular)},
          {"gradient_opacity", curve(gradient_opacity)},
          {"gradient_max", gradient_max}};
}

std::vector<std::vector<double>> parse_point_list(const std::string& s, size_t fields, const std::string& what) {
  std::vector<std::vector<double>> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    std::vector<double> p;
    std::stringstream is(item);
    for (std::string num; std::getline(is, num, ':');) {
      try {
        size_t pos = 0;
        p.push_back(std::stod(num, &pos));
        while (pos < num.size() && num[pos] == ' ') ++pos;
        if (pos != num.size()) throw 0;
      } catch (...) {
        throw param_error(what + ": '" + num + "' is not a number");
      }
    }
    if (p.size() != fields)
      throw param_error(what + ": each point needs " + std::to_string(fields) + " ':'-separated numbers, got '" + item +
                        "'");
    out.push_back(p);
  }
  if (out.empty()) throw param_error(what + ": no points");
  return out;
}

}  // namespace vrw
