#include "app/options.h"

#include <algorithm>

#include <cmath>
#include <sstream>

#include "reference/error.h"
#include "reference/histogram.h"

namespace vrw::cli {

std::string path_stem(const std::string& path) {
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path;
  return path.substr(0, dot);
}

void VolumeOptions::add(CLI::App& app) {
  app.add_option("volume", spec,
                 "Volume: a .nrrd/.nhdr file, a raw file (with --raw-dims/--raw-type), or a generated one: "
                 "gen:ml:N (Marschner-Lobb), gen:sphere:N[:r], gen:slab:N[:value], gen:ramp:N[:axis], gen:point:N")
      ->capture_default_str();
  app.add_option("--raw-dims", raw_dims, "Raw file dims nx,ny,nz (x fastest)")->delimiter(',')->expected(3);
  app.add_option("--raw-type", raw_type, "Raw voxel type: uint8, uint16, int16, float32")->capture_default_str();
  app.add_flag("--big-endian", big_endian, "Raw file is big-endian (default little)");
  app.add_option("--raw-header-bytes", raw_header, "Bytes to skip at the start of a raw file");
  app.add_option("--spacing", spacing, "Voxel spacing sx,sy,sz (raw files)")->delimiter(',')->expected(3);
  app.add_option("--window", window,
                 "Native value window lo:hi mapped to the 16-bit datapath range (default: the type's full range; "
                 "float data: its min:max)");
  app.add_option("--max-memory", max_memory_mib, "Refuse volumes larger than this many MiB")->capture_default_str();
}

Volume VolumeOptions::load() const {
  if (!(max_memory_mib > 0) || !std::isfinite(max_memory_mib)) throw param_error("--max-memory must be positive");
  LoadOptions opt;
  opt.max_bytes = size_t(max_memory_mib * 1024 * 1024);
  if (!window.empty()) {
    const auto pts = parse_point_list(window, 2, "--window");
    if (pts.size() != 1) throw param_error("--window takes one lo:hi pair");
    opt.window = std::array<double, 2>{pts[0][0], pts[0][1]};
  }
  std::optional<RawLayout> raw;
  if (!raw_dims.empty()) {
    RawLayout l;
    l.dims = {raw_dims[0], raw_dims[1], raw_dims[2]};
    l.type = voxel_type_from_string(raw_type);
    l.big_endian = big_endian;
    l.header_bytes = raw_header;
    if (!spacing.empty()) l.spacing = {spacing[0], spacing[1], spacing[2]};
    raw = l;
  } else if (!spacing.empty()) {
    throw param_error("--spacing applies to raw files only (NRRD headers carry their own)");
  }
  return load_volume(spec, raw, opt);
}

void ViewOptions::add(CLI::App& app, bool with_perspective) {
  app.add_option("--size", size, "Image size WxH (default 256x256)");
  app.add_option("--azimuth", azimuth,
                 "View azimuth in degrees, as vtkCamera::Azimuth: turns the camera about the view-up (0: looking "
                 "along -z, +x right, +y up)");
  app.add_option("--elevation", elevation, "View elevation in degrees, as vtkCamera::Elevation (positive: from above)");
  app.add_option("--view-up", view_up, "World direction shown upward x,y,z (default 0,1,0)");
  app.add_option("--zoom", zoom, "Zoom (1: the diagonal of the data's bounding box fills the image)");
  if (with_perspective) {
    app.add_flag("--perspective", perspective, "Perspective projection (default orthographic)");
    app.add_option("--distance", distance, "Perspective eye distance in diagonals");
  }
}

ViewParams ViewOptions::build() const {
  ViewParams v;
  if (!size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    std::stringstream ss(size);
    if (!(ss >> w >> x >> h) || x != 'x' || (ss >> extra)) throw param_error("--size must be WxH, e.g. 512x512");
    v.width = w;
    v.height = h;
  }
  v.azimuth = azimuth;
  v.elevation = elevation;
  v.zoom = zoom;
  v.perspective = perspective;
  v.distance = distance;
  if (!view_up.empty()) {
    double c[3];
    char comma1 = 0, comma2 = 0, extra = 0;
    std::stringstream ss(view_up);
    if (!(ss >> c[0] >> comma1 >> c[1] >> comma2 >> c[2]) || comma1 != ',' || comma2 != ',' || (ss >> extra))
      throw param_error("--view-up must be x,y,z, e.g. 0,0,1");
    v.view_up = {c[0], c[1], c[2]};
  }
  v.validate();
  return v;
}

void check_repeat(int repeat) {
  if (repeat < 1 || repeat > 1000) throw param_error("--repeat must be in [1, 1000]");
}

double repeat_median(int repeat, double first, const std::function<double()>& frame, std::vector<double>& all) {
  check_repeat(repeat);
  all = {first};
  for (int r = 1; r < repeat; ++r) all.push_back(frame());
  std::vector<double> sorted = all;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  return sorted[sorted.size() / 2];
}

void RenderOptions::add(CLI::App& app) {
  app.add_option(
      "--tf", tf,
      "Transfer function: a preset (auto, ramp, ml, iso, ct) or a JSON file (see README). Default: auto (from "
      "the data's histogram, see vrw info) for files, ml for gen:ml, ramp for other gen: volumes");
  app.add_option("--opacity", opacity, "Opacity points value:alpha,... in the data's native units (overrides --tf)");
  app.add_option("--color", color, "Colour points value:r:g:b,... in native units (overrides --tf)");
  app.add_option("--gradient-opacity", gradient_opacity,
                 "Gradient-opacity points g:factor,... (g = |grad|/gradient-max)");
  app.add_option("--gradient-max", gradient_max, "Gradient magnitude (normalised value per voxel) mapped to 1");
  ViewOptions::add(app);
  app.add_option("--step", step, "Sample distance in voxels (of the smallest spacing)")->capture_default_str();
  app.add_option("--gradient", gradient, "Gradient mode: fast (8 voxels), central4 (32), stencil7 (56)")
      ->capture_default_str();
  app.add_option("--projection", projection, "composite, mip, first-opaque, last-opaque, weighted-sum")
      ->capture_default_str();
  app.add_flag("--no-shading", no_shading, "Unshaded: classified colour only");
  app.add_option("--light", lights,
                 "Point light x,y,z[,intensity] in the camera frame (right, down, forward) in volume diagonals "
                 "from the centre; repeat for up to 4. Default -1,-1,-2");
  app.add_option("--ambient", ambient, "Ambient coefficient")->capture_default_str();
  app.add_option("--diffuse", diffuse, "Diffuse coefficient")->capture_default_str();
  app.add_option("--specular-power", specular_power, "Phong exponent")->capture_default_str();
  app.add_option("--depth-cue", depth_cue, "Depth cueing strength 0..1 (1: the back is black)");
  app.add_option("--ert", ert, "Early ray termination opacity")->capture_default_str();
  app.add_option("--opaque-threshold", opaque, "Opacity that counts as opaque for first/last-opaque")
      ->capture_default_str();
  app.add_option("--xray-gain", xray_gain, "Gain of the weighted-sum projection");
  app.add_option("--threads", threads, "Threads (0: all cores)");
  app.add_flag("--bit-accurate", bit_accurate, "Use the bit-accurate integer datapath");
  app.add_option("--bits", bits,
                 "Datapath widths name=bits,... (voxel, pos, weight, grad, lut_value, lut_grad, alpha, color, ks, "
                 "normal, accum); implies --bit-accurate");
}

void apply_named_bits(const std::string& spec, const std::function<int*(const std::string&)>& field,
                      const std::string& what) {
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw param_error("--bits: expected name=bits, got '" + item + "'");
    const std::string name = item.substr(0, eq);
    int v;
    try {
      size_t pos;
      v = std::stoi(item.substr(eq + 1), &pos);
      if (pos != item.size() - eq - 1) throw 0;
    } catch (...) {
      throw param_error("--bits: '" + item.substr(eq + 1) + "' is not an integer");
    }
    int* f = field(name);
    if (!f) throw param_error("--bits: unknown " + what + " '" + name + "'");
    *f = v;
  }
}

void apply_bits(FixedPointConfig& cfg, const std::string& spec) {
  apply_named_bits(
      spec,
      [&](const std::string& name) -> int* {
        return name == "voxel"       ? &cfg.voxel_bits
               : name == "pos"       ? &cfg.pos_frac_bits
               : name == "weight"    ? &cfg.weight_bits
               : name == "grad"      ? &cfg.grad_bits
               : name == "lut_value" ? &cfg.lut_value_bits
               : name == "lut_grad"  ? &cfg.lut_grad_bits
               : name == "alpha"     ? &cfg.alpha_bits
               : name == "color"     ? &cfg.color_bits
               : name == "ks"        ? &cfg.ks_bits
               : name == "normal"    ? &cfg.normal_bits
               : name == "accum"     ? &cfg.accum_bits
                                     : nullptr;
      },
      "width");
  // A narrower voxel also narrows the gradient unless given explicitly.
  if (spec.find("grad=") == std::string::npos) cfg.grad_bits = std::min(cfg.grad_bits, cfg.voxel_bits + 2);
  if (spec.find("lut_value=") == std::string::npos) cfg.lut_value_bits = std::min(cfg.lut_value_bits, cfg.voxel_bits);
  cfg.validate();
}

TransferFunction transfer_function_for(const Volume& vol, const std::string& tf) {
  // Generated volumes have known values and a preset made for them; a file's
  // values are unknown, so its default comes from its histogram.
  std::string name = tf;
  // A mesh's frame volume has no voxels: its meshes keep the ramp.
  if (name.empty())
    name = vol.name.rfind("gen:ml", 0) == 0                     ? "ml"
           : vol.name.rfind("gen:", 0) == 0 || vol.data.empty() ? "ramp"
                                                                : "auto";
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) return TransferFunction::load(name, &vol);
  if (name == "auto") return derive_transfer_function(ValueHistogram(vol));
  return TransferFunction::preset(name);
}

RenderParams RenderOptions::build(const Volume& vol) const {
  RenderParams p;
  p.view = ViewOptions::build();
  p.tf = transfer_function_for(vol, tf);
  auto curve = [&](const std::string& s, size_t fields, int channel, bool native, const char* what) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& pt : parse_point_list(s, fields, what)) {
      double x = pt[0];
      if (native) {
        if (x < vol.window_lo || x > vol.window_hi)
          throw param_error(std::string(what) + ": point at " + std::to_string(x) + " is outside the data range [" +
                            std::to_string(vol.window_lo) + ", " + std::to_string(vol.window_hi) + "]");
        x = vol.normalize(x);
      }
      pts.emplace_back(x, pt[size_t(channel) + 1]);
    }
    return PiecewiseLinear(pts, what);
  };
  if (!opacity.empty()) p.tf.opacity = curve(opacity, 2, 0, true, "--opacity");
  if (!color.empty())
    for (int c = 0; c < 3; ++c) p.tf.color[size_t(c)] = curve(color, 4, c, true, "--color");
  if (!gradient_opacity.empty()) p.tf.gradient_opacity = curve(gradient_opacity, 2, 0, false, "--gradient-opacity");
  if (gradient_max != 0) {
    if (!(gradient_max > 0) || !std::isfinite(gradient_max)) throw param_error("--gradient-max must be positive");
    p.tf.gradient_max = gradient_max;
  }
  p.step = step;
  p.gradient = gradient_mode_from_string(gradient);
  p.projection = projection_from_string(projection);
  p.shading = !no_shading;
  if (!lights.empty()) {
    p.lights.clear();
    for (const auto& l : lights) {
      std::vector<double> v;
      std::stringstream ss(l);
      for (std::string n; std::getline(ss, n, ',');) {
        try {
          size_t pos;
          v.push_back(std::stod(n, &pos));
          if (pos != n.size()) throw 0;
        } catch (...) {
          throw param_error("--light: '" + n + "' is not a number");
        }
      }
      if (v.size() != 3 && v.size() != 4) throw param_error("--light takes x,y,z or x,y,z,intensity");
      p.lights.push_back(Light{{v[0], v[1], v[2]}, v.size() == 4 ? v[3] : 1.0});
    }
  }
  p.ambient = ambient;
  p.diffuse = diffuse;
  p.specular_power = specular_power;
  p.depth_cue = depth_cue;
  p.ert_threshold = ert;
  p.opaque_threshold = opaque;
  p.xray_gain = xray_gain;
  p.threads = threads;
  p.bit_accurate = bit_accurate || !bits.empty();
  if (!bits.empty()) apply_bits(p.fixed, bits);
  p.validate();
  return p;
}

}  // namespace vrw::cli
