// `vrw vfray`: render a tetrahedral mesh (or a volume split into tetrahedra)
// with the golden VF-Ray caster; stats JSON with the bytes of every data
// structure; `--pixel X Y` traces one ray cell by cell.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/options.h"
#include "app/registry.h"
#include "reference/error.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/parallel.h"
#include "reference/vfray/mesh_io.h"
#include "reference/vfray/vfray.h"
#include "reference/volume_io.h"

namespace vrw::cli {
namespace {

using nlohmann::json;

struct VfrayOptions {
  std::string mesh;
  std::string scalar, window, precision = "float";
  double unit_length = 0;
  int split = 5;
  std::string tf, opacity, color, projection = "composite";
  ViewOptions view;
  double ert = 0.99, xray_gain = 1, step = 0.25;
  int threads = 0, face_buffer = 1024, repeat = 1;
  std::vector<int> pixel;
  std::string out = "vfray.png", exr, stats;
  bool quiet = false, vs_double = false, vs_image_order = false;
};

double psnr_json(double p) { return std::isfinite(p) ? p : 999.0; }

int run(const VfrayOptions& o) {
  const size_t rss0 = vfray::peak_rss_bytes();
  check_repeat(o.repeat);
  vfray::ReadOptions ro;
  ro.scalar = o.scalar;
  ro.mesh.unit_length = o.unit_length;
  if (o.unit_length < 0 || !std::isfinite(o.unit_length)) throw param_error("--unit-length must be positive");
  if (!o.window.empty()) {
    const auto pts = parse_point_list(o.window, 2, "--window");
    if (pts.size() != 1) throw param_error("--window takes one lo:hi pair");
    ro.mesh.window_given = true;
    ro.mesh.window_lo = pts[0][0];
    ro.mesh.window_hi = pts[0][1];
  }
  // A mesh file, or any volume the other casters read, split into tetrahedra.
  vfray::TetMesh mesh;
  Volume vol;
  const bool from_volume = !vfray::is_mesh_file(o.mesh);
  if (from_volume) {
    if (!o.scalar.empty()) throw param_error("--scalar applies to VTK meshes only");
    LoadOptions lo;
    if (ro.mesh.window_given) lo.window = std::array<double, 2>{ro.mesh.window_lo, ro.mesh.window_hi};
    vol = load_volume(o.mesh, {}, lo);
    mesh = vfray::tetrahedralize(vol, o.split);
    if (o.unit_length > 0) mesh.unit_length = o.unit_length;
  } else {
    if (o.vs_image_order) throw param_error("--vs-image-order needs a volume input (the mesh is then its tetrahedra)");
    mesh = vfray::read_mesh(o.mesh, ro);
  }
  const size_t rss_loaded = vfray::peak_rss_bytes();

  // The shared render options parse the TF (native units through the mesh's
  // value window) and the view exactly as `vrw render` does.
  RenderOptions r;
  static_cast<ViewOptions&>(r) = o.view;
  r.tf = o.tf;
  r.opacity = o.opacity;
  r.color = o.color;
  r.projection = o.projection;
  r.no_shading = true;
  r.ert = o.ert;
  r.xray_gain = o.xray_gain;
  r.threads = o.threads;
  r.step = o.step;
  const Volume frame = vfray::frame_volume(mesh);
  RenderParams p = r.build(from_volume ? vol : frame);
  p.progress = !o.quiet;
  vfray::VfrayParams vp;
  if (o.precision == "float")
    vp.precision = vfray::Precision::kFloat;
  else if (o.precision == "double")
    vp.precision = vfray::Precision::kDouble;
  else
    throw param_error("--precision must be float or double");
  vp.face_buffer = o.face_buffer;
  vp.validate();

  if (!o.pixel.empty()) {
    const vfray::Trace tr = vfray::trace_pixel(mesh, p, vp, o.pixel[0], o.pixel[1]);
    if (o.quiet) {
      std::cout << tr.to_json().dump() << "\n";
      return kExitOk;
    }
    std::printf("pixel (%d, %d): %zu segment(s), rgba %.6f %.6f %.6f %.6f\n", tr.x, tr.y, tr.segments.size(),
                tr.rgba[0], tr.rgba[1], tr.rgba[2], tr.rgba[3]);
    for (const auto& s : tr.segments) {
      std::printf("segment entering by external face %d%s: rgba %.6f %.6f %.6f %.6f\n", s.entry_face,
                  s.failed ? " (WALK FAILED)" : "", s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]);
      std::printf("  %9s %5s %9s %12s %12s %9s %9s %10s %10s\n", "cell", "exit", "next", "t_in", "t_out", "s_in",
                  "s_out", "alpha", "acc");
      for (const auto& t : s.steps)
        std::printf("  %9d %5d %9d %12.6f %12.6f %9.6f %9.6f %10.3e %10.6f\n", t.cell, t.exit_face, t.next_cell, t.t_in,
                    t.t_out, t.s_in, t.s_out, t.alpha, t.accumulated);
    }
    return kExitOk;
  }

  const std::string stats_path = o.stats.empty() ? path_stem(o.out) + ".json" : o.stats;
  check_writable(o.out);
  check_writable(stats_path);
  if (!o.exr.empty()) check_writable(o.exr);
  // As every caster: the stats are the median frame's, and every frame's time is beside them.
  std::vector<vfray::VfrayStats> frames;
  Image img;
  std::vector<double> times;
  for (int i = 0; i < o.repeat; ++i) {
    vfray::VfrayStats st;
    img = Image();  // release the previous frame first: one image alive at a time
    img = vfray::render_vfray(mesh, p, vp, &st);
    times.push_back(st.base.seconds);
    frames.push_back(st);
  }
  std::vector<size_t> order(frames.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return times[a] < times[b]; });
  const vfray::VfrayStats& med = frames[order[order.size() / 2]];
  const size_t rss_rendered = vfray::peak_rss_bytes();
  json j = {{"caster", "vfray"},
            {"mesh", mesh.to_json()},
            {"params", p.to_json()},
            {"precision", vfray::to_string(vp.precision)},
            {"face_buffer_entries", vp.face_buffer},
            {"threads", resolve_threads(p.threads)},
            {"stats", med.to_json()},
            {"seconds_all", times},
            {"memory",
             {{"data_structures_bytes", med.bytes_total()},
              {"peak_rss_bytes", rss_rendered},
              {"rss_before_load_bytes", rss0},
              {"peak_rss_after_load_bytes", rss_loaded}}},
            {"image", o.out}};
  if (o.vs_double && vp.precision == vfray::Precision::kFloat) {
    vfray::VfrayParams vd = vp;
    vd.precision = vfray::Precision::kDouble;
    const Image ref = vfray::render_vfray(mesh, p, vd, nullptr);
    const CompareResult c = compare_images(img, ref);
    j["vs_double"] = {{"psnr_db", psnr_json(c.psnr)}, {"max_error", c.max_error}};
  }
  if (o.vs_image_order) {
    RenderParams pi = p;
    pi.ert_threshold = p.ert_threshold;
    RenderStats ist;
    const Image ref = render_image_order(vol, pi, &ist);
    const CompareResult c = compare_images(img, ref);
    j["vs_image_order"] = {{"psnr_db", psnr_json(c.psnr)},
                           {"max_error", c.max_error},
                           {"mean_error", c.mean_error},
                           {"step", p.step},
                           {"image_order_seconds", ist.seconds}};
  }
  write_image(img, o.out);
  if (!o.exr.empty()) write_image(img, o.exr);
  write_text_file(stats_path, j.dump(2) + "\n");
  if (!o.quiet) {
    std::printf(
        "vfray %s: %s, %zu cells, %dx%d, %lld rays, %lld cells integrated in %.3f s, %.3f s CPU (median of %d; %.3f s "
        "preprocessing)\n",
        vfray::to_string(vp.precision), mesh.name.c_str(), mesh.lc.size(), img.width, img.height, med.base.rays,
        med.base.samples, med.base.seconds, med.cpu_seconds, o.repeat, mesh.preprocess_seconds);
    std::printf(
        "memory: data structures %.2f MiB (L_v %.2f, L_c %.2f and its links %.2f, L_ext %.2f, image %.2f), peak RSS "
        "%.2f MiB\n",
        med.bytes_total() / 1048576.0, med.bytes_lv / 1048576.0, med.bytes_lc / 1048576.0,
        med.bytes_lc_links / 1048576.0, med.bytes_lext / 1048576.0, med.bytes_image / 1048576.0,
        rss_rendered / 1048576.0);
    if (med.walk_failures) std::printf("WARNING: %lld ray walks failed\n", med.walk_failures);
    if (j.contains("vs_double"))
      std::printf("float vs double: PSNR %.2f dB\n", j["vs_double"]["psnr_db"].get<double>());
    if (j.contains("vs_image_order"))
      std::printf("vs image order (step %g): PSNR %.2f dB\n", p.step, j["vs_image_order"]["psnr_db"].get<double>());
    std::printf("wrote %s%s%s and %s\n", o.out.c_str(), o.exr.empty() ? "" : ", ", o.exr.c_str(), stats_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void register_vfray(CLI::App& root, std::vector<Command>& out) {
  auto o = std::make_shared<VfrayOptions>();
  auto* app = root.add_subcommand("vfray",
                                  "Render a tetrahedral mesh with the golden VF-Ray caster (visible faces raycasting)");
  app->add_option("mesh", o->mesh,
                  "A .off or legacy .vtk tetrahedral mesh, or a volume (gen:..., .nrrd/.nhdr) split into tetrahedra")
      ->required();
  app->add_option("--scalar", o->scalar,
                  "VTK point array to render (default: the first point scalar; vectors: magnitude)");
  app->add_option("--window", o->window, "Native scalar window lo:hi mapped to the TF domain [0,1] (default: min:max)");
  app->add_option("--unit-length", o->unit_length,
                  "World length the TF opacity is per (default: mean cell edge; split volumes: the voxel spacing)");
  app->add_option("--split", o->split, "Volumes: tetrahedra per cube, 5 or 6")->capture_default_str();
  app->add_option("--tf", o->tf, "Transfer function: a preset (ramp, ml, ct) or a JSON file");
  app->add_option("--opacity", o->opacity, "Opacity points value:alpha,... in native units (overrides --tf)");
  app->add_option("--color", o->color, "Colour points value:r:g:b,... in native units (overrides --tf)");
  o->view.add(*app);
  app->add_option("--projection", o->projection, "composite, mip or weighted-sum")->capture_default_str();
  app->add_option("--ert", o->ert, "Early ray termination opacity")->capture_default_str();
  app->add_option("--xray-gain", o->xray_gain, "Gain of the weighted-sum projection");
  app->add_option("--threads", o->threads, "Threads (0: all cores)");
  app->add_option("--precision", o->precision, "float (single precision, as the SPEs) or double")
      ->capture_default_str();
  app->add_option("--face-buffer", o->face_buffer, "Face-buffer entries per thread (power of two; 0: none)")
      ->capture_default_str();
  app->add_option("--repeat", o->repeat, "Render N times and report the median time (benchmarking)");
  app->add_option("--pixel", o->pixel, "Trace the ray of pixel X Y: cells, entry/exit parameters (no image)")
      ->expected(2);
  app->add_option("-o,--output", o->out, "Output image (.png 8-bit, .exr float)")->capture_default_str();
  app->add_option("--exr", o->exr, "Also write the float image as EXR");
  app->add_option("--stats", o->stats, "Stats JSON (default: output name with .json)");
  app->add_flag("--vs-double", o->vs_double, "Also render the double path and report the PSNR of float against it");
  app->add_flag("--vs-image-order", o->vs_image_order,
                "Volume input: also render the golden image-order caster (unshaded, --step) and report the PSNR");
  app->add_option("--step", o->step, "Image-order step in voxels for --vs-image-order")->capture_default_str();
  app->add_flag("-q,--quiet", o->quiet, "No summary (with --pixel: JSON)");
  out.push_back({app, [o] { return run(*o); }});
}

VRW_REGISTER_COMMANDS(40, register_vfray)

}  // namespace vrw::cli
