// The golden image-order ray caster (Levoy; VOGUE): a ray per pixel, evenly
// spaced samples, tri-linear interpolation, VOGUE's three gradient modes, LUT
// classification by value and gradient magnitude, Phong with up to four point
// lights, depth cueing, front-to-back compositing with step-corrected opacity
// and early ray termination, and Cube-3's five projection schemes.
//
// Two paths share the host-side ray setup: a float path (this file) and the
// bit-accurate datapath (image_order_fixed.h) that the VOGUE model must match.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "reference/block_range.h"
#include "reference/image.h"
#include "reference/render_params.h"
#include "reference/volume.h"

namespace vrw {

// Host-side ray setup, in voxel-index space. Samples sit at world distance
// t_k = k * step_world from the ray origin (a global lattice, so neighbouring
// rays sample on common planes); the segment holds the k inside the box of
// voxel centres [0, n-1]^3.
struct RaySegment {
  int count = 0;  // samples inside the volume (0: the ray misses)
  Vec3 p0;        // index-space position of the first sample
  Vec3 dp;        // index-space step between samples
  double t0 = 0;  // world distance of the first sample from the ray origin
  double dt = 0;  // world step
};
RaySegment setup_ray(const Volume& vol, const Ray& ray, double step_world);
// The same from the ray already in index space (o = origin / spacing, d = direction / spacing,
// as setup_ray divides them): a frame of parallel rays divides its one direction once.
RaySegment setup_ray_index(const Volume& vol, const Vec3& o, const Vec3& d, double step_world);

// Frame-level quantities both paths derive from the parameters.
struct FrameSetup {
  Camera camera;
  double ref_length = 1;                   // smallest voxel spacing: opacity is per this length
  double step_world = 0.5;                 // world distance between samples
  std::vector<Vec3> light_world;           // light positions in world space
  double cue_t_front = 0, cue_t_back = 1;  // depth-cue range along t
  double depth_cue = 0;
  FrameSetup(const Volume& vol, const RenderParams& p);
};

// Per-volume data of the float path that does not depend on the view or the
// TF: the block min/max for space leaping and a uint8 copy of uint8 volumes.
// Without a cache it is rebuilt every frame (~15-30 ms at 256^3). A caller
// rendering many frames of one volume keeps one; it must be rebuilt
// (reset()) if the volume's voxels change, which it cannot detect.
struct VolumeAccel {
  std::vector<uint16_t> block_lo, block_hi;
  std::vector<uint8_t> u8;
  // Per voxel of the uint8 copy: half the central differences x, y, z ((v(i+1)-v(i-1))/2, zero
  // outside the volume) as floats, 12 bytes a voxel and one float after the last, so a sample
  // reads a corner's three in one 16-byte load with nothing to convert (the fourth float is
  // the next voxel's, unused; the values come from the uint8 copy); built on first use by a
  // frame that needs it (only when the caller keeps this accelerator:
  // RenderParams::gradient_cache). Not a std::vector: zero-filling the memory before
  // overwriting it cost as much as the build.
  struct FloatBuffer {
    struct Free {
      void operator()(float* q) const;
    };
    std::unique_ptr<float[], Free> p;
    size_t n = 0;
    void allocate(size_t count);
    void clear() { p.reset(), n = 0; }
    bool empty() const { return n == 0; }
    size_t size() const { return n; }
    float* data() const { return p.get(); }
  } grad3;
  // The space-leaping table of the last frame (per 4^3 block, the largest empty level
  // holding it), with the opacity ranges it was made for: a frame whose transfer function
  // has the same transparent values reuses it instead of making it again (a serial 2 ms at
  // 256^3, a twentieth of a frame on two cores).
  struct LeapTable {
    OpacityRanges ranges;
    std::vector<int8_t> level;
  };
  mutable LeapTable leap;  // the frame's own cache: filled while the accelerator is otherwise const
  static constexpr size_t kGradCacheMaxBytes = size_t(1) << 30;
  void build(const Volume& vol, int threads);
  void build_gradient_cache(const Volume& vol, int threads);
  bool matches(const Volume& vol) const;
  void reset() { volume = nullptr; }

 private:
  const Volume* volume = nullptr;
  size_t voxels = 0;
  const uint16_t* data_ptr = nullptr;
};

// Renders with the float path, or the bit-accurate one when p.bit_accurate.
Image render_image_order(const Volume& vol, const RenderParams& p, RenderStats* stats = nullptr,
                         VolumeAccel* cache = nullptr);
Image render_image_order_float(const Volume& vol, const RenderParams& p, RenderStats* stats = nullptr,
                               VolumeAccel* cache = nullptr);

// Float gradient (index space, normalised value per voxel) at index-space
// position p, exposed for tests of the three modes.
Vec3 gradient_float(const Volume& vol, GradientMode mode, Vec3 p);
double sample_float(const Volume& vol, Vec3 p);

}  // namespace vrw
