// Pre-classified rendering for the float hybrid path (HybridParams::preclassified).
//
// The hybrid classifies each sample after interpolating the values (post-
// classification, as Cube-3 does). This option classifies each voxel once, for
// a volume and a TF, and interpolates the classified voxels instead, as
// Lacroute's shear-warp does with its pre-classified volume; it trades image
// quality at sharp TF edges (the classified voxels are interpolated, not the
// values) for speed, since transparent voxels are never read again:
//   - HybridClassified holds, per major axis, the voxels of non-zero opacity
//     run-length encoded along the traversal's u axis, one list of runs per
//     (slice, row), each voxel's value and, for shading, its unit normal
//     (index-space central differences scaled by the spacing, octahedral code
//     of kNormalBits per axis). A voxel's TF opacity, colour and specular
//     weight are functions of its value: one table of them per TF, over the
//     65536 values (2 bytes a voxel to read, not a colour's 16).
//   - A frame walks slices front to back; each thread owns a band of base-plane
//     rows, whose rays read voxel rows r = b + floor(dw*t) and r + 1 of slice t
//     (the hybrid's footprint at one sample per slice). Only the pixels whose
//     footprint holds a non-transparent voxel, inside the data box and not yet
//     opaque (skip links, as shear-warp's opaque-pixel runs), are sampled.
//     Unshaded, a sample reads its four voxels from the volume through the
//     classification table (a transparent voxel's entry is 0); shaded, each
//     voxel row is decoded once per band and slice into opacity-weighted
//     colour, lit from a per-frame table of the normal codes.
//   - A sample is the bilinear mix of its four voxels' (alpha*c, alpha), the
//     opacity-weighted interpolation that keeps a transparent voxel's colour
//     out, each voxel's alpha corrected for the frame's sample length e
//     (1 - (1 - a)^e) before the mix, as shear-warp corrects its classified
//     voxels; composited front to back with early termination, as the
//     post-classified path.
// The same run-length encoding, of the voxels at a value threshold
// (prepare_values), is the exact leaping of the post-classified float path
// where no sample reads a gradient (render_hybrid_runs below): it is used
// whenever the caller keeps a HybridClassified, as `vrw hybrid` does.
// Supported where it is defined: the float path, parallel views, composite
// projection, one sample per slice, one ray per voxel, value-only opacity
// (no gradient-opacity TF), ABC 6 (the voxel gradient is the central
// difference); HybridParams::validate refuses the rest.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "reference/hybrid/shader.h"
#include "reference/image.h"
#include "reference/render_params.h"
#include "reference/volume.h"

namespace vrw {

class HybridClassified {
 public:
  static constexpr int kNormalBits = 8;                             // per octahedral axis
  static constexpr uint32_t kZeroNormal = 1u << (2 * kNormalBits);  // code of a zero gradient
  // Four floats in one SSE register (GCC/Clang vector extension).
  typedef float F4 __attribute__((vector_size(16)));
  struct Run {
    uint16_t begin, end;  // volume columns begin .. end-1 along the axis's u
  };
  // One slice of an axis (volume order): row j's runs are runs[row_runs[j] ..
  // row_runs[j + 1]), run i's voxels start at value[run_voxel[i]] (and
  // normal[...], octahedral codes or kZeroNormal, when shaded). Value runs
  // (prepare_values) hold the runs only: their values are read from the volume.
  struct Slice {
    std::vector<uint32_t> row_runs, run_voxel;
    std::vector<Run> runs;
    std::vector<uint16_t> value;
    std::vector<uint32_t> normal;
  };
  // One major axis: slices along it, rows along w, runs along u (u < w, the
  // other two volume axes in increasing order, as the traversal frame).
  struct Axis {
    bool built = false;
    bool too_big = false;            // refused for max_bytes (until the next prepare)
    int u = 0, w = 1;                // volume axes
    int64_t su = 1, sw = 0, sm = 0;  // their strides in the volume's data, and the slice's
    std::vector<Slice> slices;
  };
  // True when this classification was made for vol with sh's tables, shaded or not.
  bool matches(const Volume& vol, const HybridShaderFloat& sh, bool shaded) const;
  // Classifies for vol and sh (dropping what was there) unless it matches.
  void prepare(const Volume& vol, const HybridShaderFloat& sh, bool shaded);
  // Or, for the post-classified path's exact leaping (render_hybrid_runs):
  // runs of the voxels whose value is at least `threshold` (their values are read from the volume).
  void prepare_values(const Volume& vol, uint16_t threshold);
  bool shaded() const { return shaded_; }
  // Per value (0 .. 65535), as the float shader's tables give it: unshaded the
  // alpha-weighted colour (a*min(1, rgb), a), shaded (rgb, a); the specular weight.
  const F4* colour() const { return colour_.data(); }
  const float* specular() const { return specular_.data(); }
  // Per value, the sample-length correction of its voxel's alpha a, for the
  // frames' sample length e: (1 - (1 - a)^e)/a, read linearly from
  // kCorrection + 1 points (the limit e at a = 0); unshaded, colour() times
  // it. Made for e, kept while the frames' e is the same.
  static constexpr int kCorrection = 4096;
  void correct(double e);
  const float* factor() const { return factor_.data(); }
  const F4* corrected() const { return corrected_.data(); }
  // The axis m, run-length encoded on first use. At most max_bytes are kept:
  // the other axes are dropped to make room (and re-encoded when a view needs
  // them), and an axis larger than that alone is a param_error (try_axis: null).
  const Axis& axis(int m, int threads);
  const Axis* try_axis(int m, int threads);
  const Volume& volume() const { return *volume_; }
  bool built(int m) const { return axes_[size_t(m)].built; }
  size_t max_bytes = size_t(2) << 30;
  double build_seconds = 0;  // classification and encoding, summed over calls
  size_t bytes() const;
  long long voxels(int m) const;  // voxels encoded on axis m (non-transparent, or at the threshold)

  static uint32_t encode_normal(double x, double y, double z);  // unit vector -> octahedral code
  static std::array<double, 3> decode_normal(uint32_t code);    // code -> unit vector (cell centre)

 private:
  const Volume* volume_ = nullptr;
  size_t voxel_count_ = 0;
  const uint16_t* data_ = nullptr;
  bool shaded_ = false;
  bool values_ = false;  // value runs (prepare_values), not classified voxels
  uint16_t threshold_ = 0;
  std::vector<float> opacity_, r_, g_, b_, ks_;
  std::vector<F4> colour_;
  std::vector<float> specular_;
  std::vector<float> factor_;
  std::vector<F4> corrected_;
  double corrected_e_ = 0;
  std::array<Axis, 3> axes_;
};

// One frame of the pre-classified path: the base-plane image (g's width x
// height; base is sized so, its contents need not be set: every pixel is
// written) from cls.axis(g.major()); st gets rays (pixels given a sample),
// samples, skipped (data-box samples never read) and early_terminated.
void render_hybrid_classified(HybridClassified& cls, const HybridGeometry& g, const HybridShaderFloat& sh,
                              const RenderParams& rp, int threads, Image& base, RenderStats& st);

// Exact empty-space leaping of the post-classified float path where no sample
// reads a gradient (composite, parallel, unshaded, value-only opacity, one
// sample per slice, one ray per voxel): the same samples, classification and
// compositing as FloatPath bit for bit (the tests compare the images and the
// stats), but only where a sample's footprint holds a voxel at or above
// cls's threshold, one LSB below sh.zero_below (interpolated values of voxels
// below it stay below zero_below, which looks up an opacity of exactly 0).
// Those samples read their four voxels from the volume itself.
// st: rays (in the data box) and early_terminated (rays cut) as FloatPath's;
// samples read, and skipped (the data-box samples not read). False, with
// nothing drawn, when the runs need more than cls.max_bytes; otherwise every
// pixel of base is written, as render_hybrid_classified does.
bool render_hybrid_runs(HybridClassified& cls, const HybridGeometry& g, const HybridShaderFloat& sh,
                        const RenderParams& rp, int threads, Image& base, RenderStats& st);
// The threshold render_hybrid_runs needs for sh (0: none, every voxel may count).
uint16_t hybrid_runs_threshold(const HybridShaderFloat& sh);

}  // namespace vrw
