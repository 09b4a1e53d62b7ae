// Exact empty-space leaping, shared by the float paths of the image-order and
// hybrid casters: per-block value ranges of the volume (transfer-function
// independent, cacheable across frames) and the test that the TF opacity is
// zero over a value range. A sample whose interpolation footprint (and, for a
// gradient, its neighbours' footprints) lies in blocks of zero opacity
// composites with alpha exactly 0, so skipping it never changes the image.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reference/volume.h"

namespace vrw {

// Blocks of 4^3 cells: block a along an axis spans voxels [4a, 4a+4] (a cell
// i..i+1 belongs to block i >> kBlockShift), so a block's range covers the
// tri-linear footprint of every sample in it.
constexpr int kBlockShift = 2;
inline int block_count(int n) { return ((n - 1) >> kBlockShift) + 1; }
// lo/hi per block, x fastest (block_count of each axis); separable, threaded over z.
void block_min_max(const Volume& vol, int threads, std::vector<uint16_t>& lo, std::vector<uint16_t>& hi);

// Which values of an opacity table (n+2 entries over [0, 1], read with linear
// interpolation as the casters' lookup does) are exactly transparent.
class OpacityRanges {
 public:
  OpacityRanges() = default;
  OpacityRanges(const std::vector<float>& table, int n);
  // True when every value in [lo, hi] (normalised) looks up an opacity of 0. The
  // one-entry margin on each side covers float rounding of an interpolated
  // sample just outside the range of the voxels it mixes.
  bool transparent(float lo, float hi) const {
    const int a = std::max(0, int(lo * float(n_)) - 1), b = std::min(n_ + 1, int(hi * float(n_)) + 2);
    return prefix_[size_t(b) + 1] - prefix_[size_t(a)] == 0;
  }
  // The same answer for every range.
  bool operator==(const OpacityRanges& o) const { return n_ == o.n_ && prefix_ == o.prefix_; }

 private:
  int n_ = 0;
  std::vector<int> prefix_;  // prefix count of entries > 0
};

}  // namespace vrw
