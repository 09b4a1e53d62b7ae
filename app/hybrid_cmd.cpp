// vrw hybrid: render with the golden hybrid (Cube-3) caster; writes the final
// image, the base-plane image and a stats JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/hybrid_bits.h"
#include "app/options.h"
#include "app/registry.h"
#include "reference/error.h"
#include "reference/hybrid/hybrid.h"
#include "reference/image.h"
#include "reference/image_order.h"

namespace vrw::cli {

void apply_hybrid_bits(HybridFixedConfig& c, const std::string& spec) {
  apply_named_bits(
      spec,
      [&](const std::string& n) -> int* {
        return n == "voxel"         ? &c.voxel_bits
               : n == "pos"         ? &c.pos_frac_bits
               : n == "weight"      ? &c.weight_bits
               : n == "grad"        ? &c.grad_bits
               : n == "lut_value"   ? &c.lut_value_bits
               : n == "lut_grad"    ? &c.lut_grad_bits
               : n == "depth"       ? &c.depth_frac_bits
               : n == "tau"         ? &c.tau_bits
               : n == "color"       ? &c.color_bits
               : n == "ks"          ? &c.ks_bits
               : n == "normal"      ? &c.normal_bits
               : n == "accum"       ? &c.accum_bits
               : n == "warp"        ? &c.warp_frac_bits
               : n == "warp_weight" ? &c.warp_weight_bits
                                    : nullptr;
      },
      "hybrid width");
  if (spec.find("grad=") == std::string::npos) c.grad_bits = std::min(c.grad_bits, c.voxel_bits + 2);
  if (spec.find("lut_value=") == std::string::npos) c.lut_value_bits = std::min(c.lut_value_bits, c.voxel_bits);
  c.validate();
}

namespace {

double finite_or(double p) { return std::isfinite(p) ? p : 999.0; }

struct HybridCmd {
  VolumeOptions vo;
  RenderOptions ro;
  std::string out = "hybrid.png", base, stats, exr, shading = "phong", rpc = "tree";
  int slice_samples = 1, oversample = 1, repeat = 1, abc_samples = 6;
  bool vs_float = false, vs_image_order = false, quiet = false, preclassified = false;

  int run() const {
    const Volume vol = vo.load();
    RenderOptions r = ro;
    r.bits.clear();  // --bits names the hybrid's widths here, parsed below
    HybridParams p;
    p.render = r.build(vol);
    p.render.progress = !quiet;
    if (!ro.bits.empty()) {
      apply_hybrid_bits(p.fixed, ro.bits);
      p.render.bit_accurate = true;
    }
    p.slice_samples = slice_samples;
    p.ray_oversample = oversample;
    p.abc_samples = abc_samples;
    p.preclassified = preclassified;
    p.shading_model = hybrid_shading_from_string(shading);
    if (rpc != "tree" && rpc != "sequential") throw param_error("--rpc must be tree or sequential");
    p.rpc_order = rpc == "tree" ? RpcOrder::kTree : RpcOrder::kSequential;
    p.validate();
    const std::string base_path = base.empty() ? path_stem(out) + "_base.png" : base;
    const std::string stats_path = stats.empty() ? path_stem(out) + ".json" : stats;
    check_writable(out);
    check_writable(base_path);
    check_writable(stats_path);
    if (!exr.empty()) check_writable(exr);
    check_repeat(repeat);
    VolumeAccel accel;            // the block ranges for space leaping, kept across --repeat frames
    HybridClassified classified;  // --preclassified: the classified volume, kept the same way
    HybridResult res = render_hybrid(vol, p, &accel, &classified);
    std::vector<double> times, warps = {res.stats.warp_seconds};
    res.stats.render.seconds = repeat_median(
        repeat, res.stats.render.seconds,
        [&] {
          HybridParams q = p;
          q.render.progress = false;
          const HybridStats s = render_hybrid(vol, q, &accel, &classified).stats;
          warps.push_back(s.warp_seconds);
          return s.render.seconds;
        },
        times);
    // The frame times are the median frame's, as every caster's (the first, cold frame faults
    // its images in: its warp took 9-12 ms of a 512^2 frame against 2 ms warm). The counts are
    // every frame's; classify_seconds stays the first frame's, the one that classified.
    res.stats.warp_seconds =
        warps[size_t(std::find(times.begin(), times.end(), res.stats.render.seconds) - times.begin())];
    nlohmann::json j = {
        {"caster", "hybrid"},
        {"volume", {{"name", vol.name}, {"dims", vol.dims}, {"spacing", vol.spacing}, {"checksum", vol.checksum()}}},
        {"params", p.to_json()},
        {"stats", res.stats.to_json()},
        {"image", out},
        {"base_image", base_path},
        {"repeat", repeat},
        {"seconds_all", times}};
    if (vs_float && p.render.bit_accurate) {
      HybridParams pf = p;
      pf.render.bit_accurate = false;
      const HybridResult f = render_hybrid(vol, pf);
      const CompareResult c = compare_images(res.image, f.image), cb = compare_images(res.base, f.base);
      j["vs_float"] = {
          {"psnr_db", finite_or(c.psnr)}, {"max_error", c.max_error}, {"base_psnr_db", finite_or(cb.psnr)}};
    }
    if (vs_image_order) {
      const Image io = render_image_order(vol, hybrid_equivalent_image_order(vol, p), nullptr);
      const CompareResult c = compare_images(res.image, io);
      j["vs_image_order"] = {{"psnr_db", finite_or(c.psnr)}, {"max_error", c.max_error}};
    }
    write_image(res.image, out);
    write_image(res.base, base_path);
    if (!exr.empty()) write_image(res.image, exr);
    write_text_file(stats_path, j.dump(2) + "\n");
    if (!quiet) {
      const HybridStats& s = res.stats;
      std::printf(
          "hybrid %s: base plane %dx%d (major axis %s), %d samples/ray, %lld samples in %.3f s (%.1f Msamples/s)\n",
          p.render.bit_accurate ? "bit-accurate"
          : p.preclassified     ? "float pre-classified"
                                : "float",
          s.base_width, s.base_height, j["stats"]["major_axis"].get<std::string>().c_str(), s.samples_per_ray,
          s.render.samples, s.render.seconds, s.render.samples_per_second() / 1e6);
      if (p.preclassified)
        std::printf("classified: %lld voxels of non-zero opacity of %lld, run-length encoded in %.3f s\n",
                    s.classified_voxels, s.volume_voxels, classified.build_seconds);
      else
        std::printf("CFB: %lld beams, %lld voxels fetched of %lld; RPC: %d leaves, %d VCUs, %d levels\n",
                    s.beams_fetched, s.voxels_fetched, s.volume_voxels, s.rpc_leaves, s.rpc_vcus, s.rpc_levels);
      if (j.contains("vs_float"))
        std::printf("bit-accurate vs float: PSNR %.2f dB\n", j["vs_float"]["psnr_db"].get<double>());
      if (j.contains("vs_image_order"))
        std::printf("vs image-order caster: PSNR %.2f dB\n", j["vs_image_order"]["psnr_db"].get<double>());
      std::printf("wrote %s, %s and %s\n", out.c_str(), base_path.c_str(), stats_path.c_str());
    }
    return kExitOk;
  }
};

}  // namespace

void register_hybrid(CLI::App& root, std::vector<Command>& out) {
  auto cmd = std::make_shared<HybridCmd>();
  CLI::App* app = root.add_subcommand(
      "hybrid",
      "Render with the golden hybrid (Cube-3) caster: base plane, Bresenham discrete rays, sheared interpolation, "
      "ABC gradients, one parallel light, RPC tree, 2D warp. Parallel or perspective projection (--perspective, "
      "--distance; per-ray templates from the eye and a projective warp). Non-cubic volumes are "
      "rendered as if zero-padded to a cube (the result is the same). --bits takes the hybrid widths: voxel, pos, "
      "weight, grad, lut_value, lut_grad, depth, tau, color, ks, normal, accum, warp, warp_weight");
  cmd->vo.add(*app);
  cmd->ro.add(*app);
  app->add_option("-o,--output", cmd->out, "Final image (.png, .exr)")->capture_default_str();
  app->add_option("--base", cmd->base, "Base-plane image (default: <output>_base.png)");
  app->add_option("--stats", cmd->stats, "Stats JSON (default: <output>.json)");
  app->add_option("--exr", cmd->exr, "Also write the final float image as EXR");
  app->add_option("--repeat", cmd->repeat, "Render N times and report the median time (benchmarking)");
  app->add_option("--abc-samples", cmd->abc_samples,
                  "ABC gradient estimator (Table 4): 6 (central differences), 10 (slice-plane Sobel) or 12 (edge "
                  "stencil) samples from the neighbouring rays; reference/hybrid/abc.h defines them")
      ->capture_default_str();
  app->add_option("--slice-samples", cmd->slice_samples, "Samples per slice along the ray (1 = Cube-3)")
      ->capture_default_str();
  app->add_option("--ray-oversample", cmd->oversample, "Continuous rays per voxel per base-plane axis (1 = Cube-3)")
      ->capture_default_str();
  app->add_option("--shading-model", cmd->shading, "phong or gouraud")->capture_default_str();
  app->add_option("--rpc", cmd->rpc, "RPC evaluation: tree (the VCU tree) or sequential (equal bit for bit)")
      ->capture_default_str();
  app->add_flag("--preclassified", cmd->preclassified,
                "Float path: classify the voxels once and interpolate classified voxels (shear-warp's "
                "pre-classified volume: faster, a different image at sharp TF edges; composite, parallel, one "
                "slice sample, one ray per voxel)");
  app->add_flag("--vs-float", cmd->vs_float, "Bit-accurate: also render the float path and report PSNR");
  app->add_flag("--vs-image-order", cmd->vs_image_order, "Also render the image-order caster and report PSNR");
  app->add_flag("-q,--quiet", cmd->quiet, "No progress or summary");
  out.push_back({app, [cmd] { return cmd->run(); }});
}

VRW_REGISTER_COMMANDS(20, register_hybrid)

}  // namespace vrw::cli
