// The host software of a VIRIM frame: everything the host computes and loads into a module
// before a frame - the ray table (start point and step per ray), the density LUT, the weight
// memories, the frame registers and the DSP program's tables. It reuses the golden caster's
// *host* stages (slice grid and ray setup, LUT and weight-table filling, DSP tables), which is
// driver software the model and the golden share; never the golden's datapath.
#pragma once
#include <cstdint>
#include <vector>

#include "models/virim/rtl_models/registers.h"
#include "reference/object_order/object_order_params.h"
#include "reference/volume.h"

namespace vrw::bench::virim {

struct ModuleSetup {
  int v0 = 0, v1 = 0;  // the module's planes [v0, v1) (image rows)
  rtl::virim::VirimFrame frame;
  std::vector<uint32_t> words;                 // encoded frame registers
  std::vector<rtl::virim::RayRegisters> rays;  // (W+2) x (planes+2)
};

// The window of the resampled grid the geometry unit walks. When the data cube's outside is
// transparent to both paths of light (the DSPs skip it, the golden's pixels there are 0), the
// host gives the hardware only the view-aligned bounding box of the rotated volume: image
// columns [u0, u0+width), rows [v0, v0+planes), slices [k0, k0+slices) of the full grid, found
// from each ray's slice range (the golden's conservative ray_slice_range, padded by the
// fixed-point drift, so no skipped location could differ from the outside value). That box
// is why the resampled volume is larger than the original under rotation and smaller than the
// full D^3 grid. Otherwise (a density LUT or TF that makes the outside visible) the window is
// the whole grid.
struct Window {
  int u0 = 0, width = 0, v0 = 0, planes = 0, k0 = 0, slices = 0;
  bool boxed = false;
};

struct HostSetup {
  int image_width = 0, image_height = 0, grid_slices = 0;  // the golden's grid (W, H, K)
  Window window;
  int width = 0, slices = 0, lut_value_bits = 12;  // window columns and slices (the frame's)
  std::vector<uint16_t> dlut;
  std::vector<uint16_t> weights;  // 8 memories back to back
  std::vector<ModuleSetup> modules;
};

// `modules` contiguous bands of planes (the frame split among modules; open choice: bands,
// sizes differing by at most one plane).
// ray_clip: per-ray entry and exit (VirimFrame::ray_clip) inside the box, when the outside is
// transparent (else the whole window is walked). A ray's words are the slices where it may
// touch the data cube (the same conservative range as the box) and one more on each side (the
// DSP's along-ray gradient); its generated locations are the words of its 3x3 neighbourhood
// (the Sobel window), so every word sent is computed exactly as without clipping.
HostSetup make_host_setup(const Volume& vol, const oo::ObjectOrderParams& p, int modules, bool allow_box = true,
                          bool ray_clip = false);

}  // namespace vrw::bench::virim
