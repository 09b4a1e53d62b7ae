// What the host computes before a Cube-3 frame, as host software would: the
// base plane, the discrete-ray templates and their fractions, the ABC
// constants, the shader LUTs and light vectors, and the RPC scheme, turned
// into the machine's frame registers (rtl_models/registers.h).
//
// The host-side quantities (base-plane choice, templates DU/DW, LUT contents,
// light vectors) are taken from the golden hybrid's host stage
// (reference/hybrid: make_hybrid_geometry, HybridShaderFixed,
// abc_fixed_consts): that is the driver software both share. Nothing of the
// golden's datapath (TRILIN, ABC, shader, RPC evaluation) is used here; the
// image comes out of the model.
//
// Cube-3 proper: one sample per slice (slice_samples = 1), one ray per
// base-plane pixel (ray_oversample = 1), parallel or perspective projection, Phong or Gouraud
// (the same datapath at one sample per slice, rtl_models/shader.h), and a
// volume of at most n^3 voxels (smaller ones are zero-padded at the high end
// of each axis, as the golden hybrid specifies). Anything else is a clear
// param_error.
#pragma once
#include <cstdint>
#include <vector>

#include "models/cube3/rtl_models/cube3.h"
#include "reference/hybrid/hybrid.h"

namespace vrw::bench::cube3 {

struct Cube3Setup {
  rtl::cube3::Cube3Frame frame;
  rtl::cube3::Cube3Widths widths;
  HybridGeometry geometry;
  int n = 0;
};

// The model's widths for the golden's bit-accurate configuration.
rtl::cube3::Cube3Widths widths_from(const HybridFixedConfig& c);
// Checks the parameters are ones the Cube-3 machine implements; throws param_error.
void check_cube3_params(const Volume& vol, const HybridParams& p, int n);
// `fetch`: the fetch region (rtl_models/template_sequencer.h); the image does not depend on it.
Cube3Setup make_cube3_setup(const Volume& vol, const HybridParams& p, int n,
                            rtl::cube3::FetchRegion fetch = rtl::cube3::FetchRegion::kCfb);
// The smallest power of two >= every dim (and >= 4): the CFB a volume needs.
int cfb_size_for(const Volume& vol);

// The host's 2D warp of the base-plane image (integer pixels, 4 per pixel) to
// the final image: the bilinear integer warp of reference/hybrid/warp.h,
// computed here on the host side.
std::vector<int64_t> host_warp(const std::vector<int64_t>& base, int bw, int bh, const double warp[2][3], int width,
                               int height, int frac_bits, int weight_bits);
// Perspective: the projective integer warp of reference/hybrid/warp.h (the geometry's warp_h).
std::vector<int64_t> host_warp_projective(const std::vector<int64_t>& base, int bw, int bh, const double h[3][3],
                                          int width, int height, int frac_bits, int weight_bits);
// Integer pixels -> float image (MIP: V-bit values; otherwise accum_bits).
Image pixels_to_image(const std::vector<int64_t>& px, int w, int h, Projection proj, const HybridFixedConfig& cfg);

}  // namespace vrw::bench::cube3
