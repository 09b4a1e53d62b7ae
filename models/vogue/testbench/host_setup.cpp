#include "models/vogue/testbench/host_setup.h"

#include <algorithm>

#include "reference/image_order_fixed.h"

namespace vrw::bench::vogue {

using rtl::vogue::RayEntry;
using rtl::vogue::VogueFrame;

VogueSetup make_vogue_setup(const Volume& vol, const RenderParams& p) {
  const FrameSetup fs(vol, p);
  const FixedFrame ff(vol, p, fs);  // the golden's host-side frame setup
  VogueSetup s;
  VogueFrame& f = s.frame;
  f.gradient = ff.gradient;
  f.projection = ff.projection;
  f.shading = ff.shading;
  f.width = p.view.width;
  f.height = p.view.height;
  f.alpha = ff.alpha, f.opaque = ff.opaque, f.rgb = ff.rgb, f.ks = ff.ks, f.spec_pow = ff.spec_pow;
  f.grad_index_scale = ff.grad_index_scale;
  for (int a = 0; a < 3; ++a) {
    f.axis_scale[size_t(a)] = ff.axis_scale[a];
    f.world_scale[size_t(a)] = ff.world_scale[a];
    f.view_vec[size_t(a)] = ff.view_vec[a];
    f.eye_pos[size_t(a)] = ff.eye_pos[a];
  }
  f.ka = ff.ka, f.kd = ff.kd;
  f.num_lights = ff.num_lights;
  for (int l = 0; l < 4; ++l) {
    f.light_intensity[size_t(l)] = ff.light_intensity[l];
    for (int a = 0; a < 3; ++a) f.light_pos[size_t(l * 3 + a)] = ff.light_pos[l][a];
  }
  f.perspective = ff.perspective;
  f.depth_cue = ff.depth_cue;
  f.ert = ff.ert;
  f.xray_scale = ff.xray_scale;
  // One ray per pixel, defined by the host; the misses are not sent (their pixels stay 0).
  for (int y = 0; y < p.view.height; ++y)
    for (int x = 0; x < p.view.width; ++x) {
      const RaySegment seg = setup_ray(vol, fs.camera.ray(x, y), fs.step_world);
      const FixedRay fr = make_fixed_ray(ff, fs, seg);
      if (fr.count == 0) continue;
      RayEntry e;
      e.pixel = y * p.view.width + x;
      e.count = fr.count;
      for (int a = 0; a < 3; ++a) e.p0[size_t(a)] = fr.p0[a], e.dp[size_t(a)] = fr.dp[a];
      e.cue0 = fr.cue0, e.dcue = fr.dcue;
      s.rays.push_back(e);
      s.samples += fr.count;
      s.max_count = std::max(s.max_count, fr.count);
    }
  f.num_rays = int32_t(s.rays.size());
  return s;
}

Image pixels_to_image(const std::vector<int64_t>& px, int width, int height, const RenderParams& p) {
  Image img(width, height);
  const double one_a = double(int64_t(1) << p.fixed.accum_bits);
  const double scale = p.projection == Projection::kMip ? 1.0 / double((1 << p.fixed.voxel_bits) - 1) : 1.0 / one_a;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = (size_t(y) * size_t(width) + size_t(x)) * 4;
      float* o = img.px(x, y);
      for (int q = 0; q < 3; ++q) o[q] = float(double(px[i + size_t(q)]) * scale);
      o[3] = float(double(px[i + 3]) / one_a);
    }
  return img;
}

}  // namespace vrw::bench::vogue
