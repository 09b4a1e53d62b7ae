// The VOGUE host software: what the host computes before a frame, from the volume and the
// render parameters. It reuses the golden's host side (docs/architecture.md): the frame
// setup and LUT contents (FixedFrame: LUTs, light and view vectors, scales) and the per-pixel
// ray setup (setup_ray + make_fixed_ray: P0, DP, sample count, depth-cue ramp). It never calls
// the golden's datapath: the image comes out of the model.
#pragma once
#include <cstdint>
#include <vector>

#include "models/vogue/rtl_models/registers.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/volume.h"

namespace vrw::bench::vogue {

struct VogueSetup {
  rtl::vogue::VogueFrame frame;
  std::vector<rtl::vogue::RayEntry> rays;  // the rays that hit the volume, in raster order
  long long samples = 0;                   // sum of the rays' counts
  int max_count = 0;
};
VogueSetup make_vogue_setup(const Volume& vol, const RenderParams& p);

// Frame-buffer integers (R, G, B, A per pixel) -> image, as the golden converts its pixels:
// accum_bits fractions (MIP: voxel_bits values in R, G, B).
Image pixels_to_image(const std::vector<int64_t>& px, int width, int height, const RenderParams& p);

}  // namespace vrw::bench::vogue
