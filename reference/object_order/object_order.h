// The golden object-order ray caster (VIRIM; Heidelberg ray-tracing model).
//
// The volume is first resampled into the view-aligned grid (geometry unit,
// resampler.h): rotated, translated and zoomed by backward mapping, eight
// neighbours per location, density LUT before interpolation, weights from the
// weight memory (weight_memory.h), zero outside the data cube; the X/Y
// gradients come from the 2D Sobel of Eq. 1 in each slice (sobel.h). The
// ray-casting unit (heidelberg.h) then runs the Heidelberg model on each
// scanline plane independently: two lights at 0 and 45 degrees absorbed on their
// way in, Phong toward the viewer, front-to-back compositing.
//
// Two paths share the host setup (SliceGrid): a float path and the bit-accurate
// datapath the VIRIM model is checked against bit for bit. The bit-accurate
// stages, in order (each specified in its block's header):
//   1-2 address generator: P_k = P0 + (k+1)*DP per ray, rounded to the weight resolution, split
//   3   memory: eight neighbours, 0 outside the cube          (resampler.h)
//   4   density LUT, voxel_bits -> density_bits               (resampler.h)
//   5   weight memory, 2^(3*weight_frac_bits) x 8 x weight_bits (weight_memory.h)
//   6   interpolator -> 16-bit density                        (resampler.h)
//   S   Sobel X/Y, 16-bit signed                              (sobel.h)
//   7-11 DSP: LUTs, along-ray z gradient, Phong with the two lights, compositing,
//        oblique light buffer                                 (heidelberg.h)
// Pixel out: premultiplied RGBA, accum_bits fraction, as float in [0,1].
//
// Threads take bands of planes_per_task scanline planes. A band resamples its
// planes plus the row above and below (the Sobel's), so every plane's pixels
// are a function of rows v-1..v+1 alone and images are bit-identical for any
// thread count and any band size; render_plane() computes one plane by itself.
#pragma once
#include <nlohmann/json_fwd.hpp>

#include "reference/image.h"
#include "reference/object_order/object_order_params.h"
#include "reference/render_params.h"
#include "reference/volume.h"

namespace vrw::oo {

struct ObjectOrderStats {
  RenderStats render;            // rays: with a composited sample; samples: locations touching the data
  long long locations = 0;       // resample locations produced (with the Sobel/along-ray borders)
  long long shaded = 0;          // samples the DSPs shaded and composited
  long long planes = 0;          // scanline planes
  long long rows_resampled = 0;  // rows of locations, counting each band's two border rows
  int slices = 0;                // K
  nlohmann::json to_json() const;
};

Image render_object_order(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats = nullptr);
Image render_object_order_float(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats = nullptr);
Image render_object_order_fixed(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats = nullptr);

// Scanline plane v computed on its own (rows v-1..v+1 resampled afresh): W
// pixels of RGBA into out. Uses p.bit_accurate to pick the path.
void render_plane(const Volume& vol, const ObjectOrderParams& p, int v, float* out);

}  // namespace vrw::oo
