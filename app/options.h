// Command-line options shared by the subcommands that render: the volume, the
// transfer function, the view and the caster parameters, turned into a
// Volume and RenderParams. Kept apart from main so every caster and model
// subcommand parses the same flags the same way.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reference/render_params.h"
#include "reference/volume.h"
#include "reference/volume_io.h"

namespace vrw::cli {

struct VolumeOptions {
  std::string spec = "gen:ml:64";
  std::vector<int64_t> raw_dims;
  std::string raw_type = "uint8";
  bool big_endian = false;
  int64_t raw_header = 0;
  std::vector<double> spacing;
  std::string window;
  double max_memory_mib = 4096;  // what a laptop survives
  void add(CLI::App& app);
  Volume load() const;
};

// The view: image size, vtkCamera-style azimuth/elevation/view-up (reference/camera.h),
// zoom and projection. Every caster and model takes these flags the same way.
struct ViewOptions {
  std::string size;
  double azimuth = 0, elevation = 0, zoom = 1, distance = 2;
  std::string view_up;  // "x,y,z"; empty: +y
  bool perspective = false;
  // Adds --size, --azimuth, --elevation, --view-up, --zoom and, for a command that
  // projects in perspective, --perspective and --distance.
  void add(CLI::App& app, bool with_perspective = true);
  ViewParams build() const;
};

struct RenderOptions : ViewOptions {
  std::string tf = "";  // preset name or JSON file; default depends on the volume
  std::string opacity, color, gradient_opacity;
  double gradient_max = 0;
  double step = 0.5;
  std::string gradient = "central4", projection = "composite";
  bool no_shading = false;
  std::vector<std::string> lights;
  double ambient = 0.25, diffuse = 0.7, specular_power = 24, depth_cue = 0, ert = 0.99, opaque = 0.5, xray_gain = 1;
  int threads = 0;
  bool bit_accurate = false;
  std::string bits;
  void add(CLI::App& app);
  RenderParams build(const Volume& vol) const;
};

// The transfer function `tf` names for `vol` (a preset, "auto" or a .json file); empty:
// the volume's default ("auto" for files: derived from the histogram).
TransferFunction transfer_function_for(const Volume& vol, const std::string& tf);

// --repeat N for benchmarks. check_repeat refuses N outside [1, 1000] (before any frame);
// repeat_median: `frame` renders once more and returns its seconds; it runs N-1 more times
// after the first frame (`first` seconds). Returns the median of the N and fills `all` with
// them in frame order (the first frame is the cold one: it builds what later frames reuse).
void check_repeat(int repeat);
double repeat_median(int repeat, double first, const std::function<double()>& frame, std::vector<double>& all);

// The path without its extension ("out/a.png" -> "out/a"): where a command's other outputs go.
std::string path_stem(const std::string& path);

// Parses "name=bits,..." and calls field(name) for the int each name sets
// (nullptr: unknown name, reported with `what`). Shared by every caster's --bits.
void apply_named_bits(const std::string& spec, const std::function<int*(const std::string&)>& field,
                      const std::string& what);

// "name=value,..." over FixedPointConfig fields (voxel, pos, weight, grad,
// lut_value, lut_grad, alpha, color, ks, normal, accum).
void apply_bits(FixedPointConfig& cfg, const std::string& spec);

}  // namespace vrw::cli
