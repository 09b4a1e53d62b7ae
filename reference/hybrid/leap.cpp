#include "reference/hybrid/leap.h"

namespace vrw {

HybridLeap::HybridLeap(const Volume& vol, const HybridGeometry& g, const std::vector<uint16_t>& blo,
                       const std::vector<uint16_t>& bhi, const OpacityRanges& opacity, bool gradients) {
  const int nb[3] = {block_count(vol.dims[0]), block_count(vol.dims[1]), block_count(vol.dims[2])};
  std::vector<uint8_t> empty(blo.size());
  for (size_t i = 0; i < blo.size(); ++i) empty[i] = opacity.transparent(blo[i] / 65535.0f, bhi[i] / 65535.0f);
  // Dilate: a block is dead when it and every neighbour inside the grid are
  // empty (neighbours outside the grid are beyond the volume, which no dead
  // position reaches). Separable: AND over the three neighbours along x, then
  // y, then z.
  dead_ = empty;
  const int64_t st[3] = {1, nb[0], int64_t(nb[0]) * nb[1]};
  for (int axis = 0; axis < (gradients ? 3 : 0); ++axis) {
    const std::vector<uint8_t> src = dead_;
    for (int z = 0; z < nb[2]; ++z)
      for (int y = 0; y < nb[1]; ++y)
        for (int x = 0; x < nb[0]; ++x) {
          const int p = axis == 0 ? x : axis == 1 ? y : z;
          const size_t i = (size_t(z) * nb[1] + y) * nb[0] + x;
          dead_[i] = src[i] && (p == 0 || src[i - st[axis]]) && (p + 1 == nb[axis] || src[i + st[axis]]);
        }
  }
  const int32_t bstride[3] = {1, nb[0], nb[0] * nb[1]};
  // Per traversal axis q: position x -> offset of its volume block, when the
  // reach [x + lo, x + hi] stays inside the volume.
  auto axis = [&](int q, int pad, int lo, int hi, std::vector<int32_t>& out) {
    const int n = g.n[size_t(q)], va = g.vol_axis[size_t(q)];
    out.assign(size_t(n + 2 * pad), kNever);
    for (int x = 0; x < n; ++x) {
      if (x + lo < 0 || x + hi > n - 1) continue;
      // Flipped, the footprint x .. x+1 is voxels v-1 .. v: the cell of v-1.
      const int v = g.flip[size_t(q)] ? n - 1 - x - (gradients ? 0 : 1) : x;
      out[size_t(x + pad)] = (v >> kBlockShift) * bstride[va];
    }
  };
  // Reach along each axis: the footprint (0 .. 1), with gradients the ABC
  // neighbours' footprints (-2 .. 4 across, -1 .. 2 along the ray).
  axis(0, kPad, gradients ? -2 : 0, gradients ? 4 : 1, cols_);
  run_end_.assign(cols_.size(), 0);
  for (size_t i = cols_.size(); i-- > 0;)
    run_end_[i] = i + 1 < cols_.size() && cols_[i + 1] == cols_[i] ? run_end_[i + 1] : int64_t(i) - kPad;
  axis(1, kPad, gradients ? -2 : 0, gradients ? 4 : 1, rows_);
  axis(2, 0, gradients ? -1 : 0, gradients ? 2 : 1, slice_);
}

}  // namespace vrw
