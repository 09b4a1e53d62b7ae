#include "reference/generators.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "reference/error.h"

namespace vrw {
namespace {

uint16_t to_datapath(double t) {
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return uint16_t(std::lround(t * 65535.0));
}

Volume blank(int n, const std::string& name) {
  Volume v = make_volume({n, n, n}, {1, 1, 1}, name);
  v.source_type = VoxelType::kFloat32;
  v.window_lo = 0;
  v.window_hi = 1;
  return v;
}

}  // namespace

double marschner_lobb(double x, double y, double z, double fm, double alpha) {
  const double r = std::sqrt(x * x + y * y);
  const double pr = std::cos(2 * M_PI * fm * std::cos(M_PI * r / 2));
  return (1 - std::sin(M_PI * z / 2) + alpha * (1 + pr)) / (2 * (1 + alpha));
}

Volume make_marschner_lobb(int n) {
  Volume v = blank(n, "gen:ml:" + std::to_string(n));
  const double h = n > 1 ? 2.0 / (n - 1) : 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        v.data[v.index(i, j, k)] = to_datapath(marschner_lobb(-1 + i * h, -1 + j * h, -1 + k * h));
  return v;
}

Volume make_sphere(int n, double radius) {
  Volume v = blank(n, "gen:sphere:" + std::to_string(n));
  const double c = (n - 1) / 2.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double d = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        v.data[v.index(i, j, k)] = to_datapath(radius - d + 0.5);
      }
  return v;
}

Volume make_slab(int n, double value, int z0, int z1) {
  Volume v = blank(n, "gen:slab:" + std::to_string(n));
  const uint16_t d = to_datapath(value);
  for (int k = std::max(0, z0); k <= std::min(n - 1, z1); ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.data[v.index(i, j, k)] = d;
  return v;
}

Volume make_ramp(int n, int axis) {
  if (axis < 0 || axis > 2) throw param_error("ramp axis must be 0, 1 or 2");
  Volume v = blank(n, "gen:ramp:" + std::to_string(n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int c = axis == 0 ? i : (axis == 1 ? j : k);
        v.data[v.index(i, j, k)] = to_datapath(n > 1 ? double(c) / (n - 1) : 0);
      }
  return v;
}

Volume make_point(int n, int i, int j, int k) {
  Volume v = blank(n, "gen:point:" + std::to_string(n));
  v.data[v.index(i, j, k)] = 65535;
  return v;
}

Volume generate_volume(const std::string& spec) {
  std::vector<std::string> f;
  std::stringstream ss(spec);
  for (std::string s; std::getline(ss, s, ':');) f.push_back(s);
  const std::string usage =
      "bad generated volume '" + spec +
      "' (use gen:ml:N, gen:sphere:N[:radius], gen:slab:N[:value], gen:ramp:N[:axis] or gen:point:N, 2 <= N <= 1024)";
  if (f.size() < 3 || f.size() > 4) throw param_error(usage);
  auto num = [&](const std::string& s) {
    try {
      size_t pos = 0;
      double d = std::stod(s, &pos);
      if (pos != s.size() || !std::isfinite(d)) throw 0;
      return d;
    } catch (...) {
      throw param_error(usage);
    }
  };
  const double nd = num(f[2]);
  if (nd != std::floor(nd) || nd < 2 || nd > 1024) throw param_error(usage);
  const int n = int(nd);
  const std::string& kind = f[1];
  const bool extra = f.size() == 4;
  if (kind == "ml" && !extra) return make_marschner_lobb(n);
  if (kind == "sphere") return make_sphere(n, extra ? num(f[3]) : 0.4 * (n - 1));
  if (kind == "slab") {
    const double val = extra ? num(f[3]) : 0.5;
    if (val < 0 || val > 1) throw param_error(usage);
    return make_slab(n, val, 0, n - 1);
  }
  if (kind == "ramp") return make_ramp(n, extra ? int(num(f[3])) : 0);
  if (kind == "point" && !extra) return make_point(n, n / 2, n / 2, n / 2);
  throw param_error(usage);
}

}  // namespace vrw
