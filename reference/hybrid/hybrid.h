// The golden hybrid ray caster (Cube-3, Section 5): the base plane and 3D
// Bresenham templates (templates.h), PRP beams fetched once each (prp.h),
// sheared tri-linear interpolation between the top and bottom PRP (trilin.h),
// ABC buffers and central-difference gradients (abc.h), LUT classification
// and one parallel light (shader.h), the ray projection cone of VCUs
// (rpc.h), and the host's 2D warp of the base-plane image (warp.h).
//
// Two paths with one structure: float (the quality reference), and the
// bit-accurate datapath the Cube-3 SystemC model is checked against bit for
// bit. Its stages, in pipeline order, each specified in its own header:
//   host   geometry, templates DU/DW (pos_frac_bits F), LUTs, registers (hybrid_params.h, shader.h)
//   CFB    beams of PRP rows r, r+1 per slice, each fetched once (prp.h)
//   TRILIN slice bilinear + along-ray lerp, W-bit weights, V-bit samples (trilin.h)
//   ABC    Gu, Gw, Gr, shear-corrected Gm, width shift and clamp, axis scale (abc.h)
//   shader |G|, LUT index, tau, opaque, N, diffuse/specular, colour (shader.h)
//   mask   sample k of ray (a, b) is valid iff its position is in the data box:
//          0 <= a*2^F*S/B + k*DU <= (n_u - 1)*S*2^F, same for w (exact integers)
//   RPC    N-1 VCUs, heap order, composite by exact integer "over" (rpc.h)
//   host   warp (warp.h)
// Perspective views (templates.h) change these stages, and only these:
//   host   eye, KAP, DU0, DW0; per ray (a, b) the slopes DU(a), DW(b) (templates.h)
//   TRILIN U = a*2^F/B + t*DU(a), W = b*2^F/B + t*DW(b) (trilin.h)
//   ABC    RS[k] spread rescale of Gu, Gw, shear removal with DU(a), DW(b) (abc.h)
//   shader per-ray LEN, V, H (shader.h); tau uses the ray's LEN
//   mask   0 <= a*2^F*S/B + k*DU(a) <= (n_u - 1)*S*2^F, same for w with DW(b)
//   RPC    weighted sum: per-ray XS = (XSREF*LEN + 2^15) >> 16,
//          XSREF = round(2^32 * gain*ref/diagonal * 2^AB/(2^V - 1))
//   host   projective warp (warp.h)
// With perspective = false every one of them reduces to the parallel step
// above (the same integers; the parallel datapath is unchanged).
// Scanlines of the base plane are processed top to bottom (b ascending); the
// ABC buffers hold scanlines b-1, b, b+1; rays a_min-1 and a_max+1 (and the
// scanlines outside the base plane) are computed only as gradient neighbours.
// The float path skips dead samples (leap.h: exact, the image is the same) and
// walks a scanline's rays in lockstep, sample row by sample row, over
// slice-major planes; the bit-accurate path keeps one ray at a time.
//
// Non-cubic volumes: rendered directly (every block takes per-axis dims). A
// Cube-3 CFB holds n^3; such a volume is stored zero-padded at the high end of
// each axis, with the geometry (and the data-box mask) from the data's own
// dims, so the padding changes nothing: outside voxels read 0 and outside
// samples are masked.
#pragma once
#include <vector>

#include "reference/hybrid/classified.h"
#include "reference/hybrid/hybrid_params.h"
#include "reference/hybrid/templates.h"
#include "reference/hybrid/warp.h"
#include "reference/image.h"
#include "reference/image_order.h"
#include "reference/volume.h"

namespace vrw {

struct HybridResult {
  Image image;                             // final image (view plane)
  Image base;                              // base-plane image (width x height of the geometry)
  BaseImageFixed base_fixed, image_fixed;  // bit-accurate path: integer pixels (AB bits; MIP RGB: V bits)
  HybridGeometry geometry;
  HybridStats stats;
  std::vector<uint8_t> voxel_fetches;  // with count_voxel_fetches: fetches per voxel (volume layout)
};

// cache: the volume's block ranges for empty-space leaping (float path), kept
// across frames of one volume as for the image-order caster; rebuilt when it
// does not match vol.
// classified: with p.preclassified, the classified volume (classified.h), kept
// across frames the same way; rebuilt when it does not match vol and the TF.
// Without it, where no sample reads a gradient (unshaded, parallel, one sample
// per slice and ray per voxel), the value runs that leap the float path
// exactly (render_hybrid_runs), kept the same way (FloatPath draws the frame
// when they would need more than classified->max_bytes).
HybridResult render_hybrid(const Volume& vol, const HybridParams& p, VolumeAccel* cache = nullptr,
                           HybridClassified* classified = nullptr);

// Integer pixels -> float image (as the final conversion of the bit-accurate path).
Image hybrid_fixed_to_image(const BaseImageFixed& px, Projection proj, const HybridFixedConfig& cfg);

}  // namespace vrw

namespace vrw {
// Parameters for the golden image-order caster that describe the same image:
// float path, sample step = the hybrid's sample length, the hybrid's parallel
// light as a point light 10^4 diagonals away (parallel to within 1e-4 rad).
// Used by the convergence checks.
RenderParams hybrid_equivalent_image_order(const Volume& vol, const HybridParams& p);
}  // namespace vrw
