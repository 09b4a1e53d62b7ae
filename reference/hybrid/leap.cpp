#include "reference/hybrid/leap.h"

#include "reference/parallel.h"

namespace vrw {

HybridLeap::HybridLeap(const Volume& vol, const HybridGeometry& g, const std::vector<uint16_t>& blo,
                       const std::vector<uint16_t>& bhi, const OpacityRanges& opacity, bool gradients, int threads) {
  const int nb[3] = {block_count(vol.dims[0]), block_count(vol.dims[1]), block_count(vol.dims[2])};
  const size_t layer = size_t(nb[0]) * nb[1];
  // Each pass below is a loop over layers of blocks (z), in parallel: this
  // runs once per frame, before the bands.
  auto layers = [&](int n, auto&& fn) {
    parallel_tiles(1, n, 4, threads, [&](int, int, int z0, int, int z1) {
      for (int z = z0; z < z1; ++z) fn(z);
    });
  };
  std::vector<uint8_t> empty(blo.size());
  layers(nb[2], [&](int z) {
    for (size_t i = z * layer; i < (z + 1) * layer; ++i)
      empty[i] = opacity.transparent(blo[i] / 65535.0f, bhi[i] / 65535.0f);
  });
  // Dilate: a block is dead when it and every neighbour inside the grid are
  // empty (neighbours outside the grid are beyond the volume, which no dead
  // position reaches). Separable: AND over the three neighbours along x, then
  // y, then z.
  std::vector<uint8_t> dead = empty;  // per volume block: it (and with gradients its 26 neighbours) is empty
  const int64_t st[3] = {1, nb[0], int64_t(nb[0]) * nb[1]};
  for (int axis = 0; axis < (gradients ? 3 : 0); ++axis) {
    const std::vector<uint8_t> src = dead;
    layers(nb[2], [&](int z) {
      for (int y = 0; y < nb[1]; ++y)
        for (int x = 0; x < nb[0]; ++x) {
          const int p = axis == 0 ? x : axis == 1 ? y : z;
          const size_t i = (size_t(z) * nb[1] + y) * nb[0] + x;
          dead[i] = src[i] && (p == 0 || src[i - st[axis]]) && (p + 1 == nb[axis] || src[i + st[axis]]);
        }
    });
  }
  // Per traversal axis q: position x -> its volume block along that axis, when
  // the reach [x + lo, x + hi] stays inside the volume. Reach: the footprint
  // (0 .. 1), with gradients the ABC neighbours' footprints (-2 .. 4 across,
  // -1 .. 2 along the ray).
  auto axis = [&](int q, int pad, int lo, int hi, std::vector<int32_t>& out) {
    const int n = g.n[size_t(q)];
    out.assign(size_t(n + 2 * pad), kNever);
    for (int x = 0; x < n; ++x) {
      if (x + lo < 0 || x + hi > n - 1) continue;
      // Flipped, the footprint x .. x+1 is voxels v-1 .. v: the cell of v-1.
      const int v = g.flip[size_t(q)] ? n - 1 - x - (gradients ? 0 : 1) : x;
      out[size_t(x + pad)] = v >> kBlockShift;
    }
  };
  std::vector<int32_t> cols;
  axis(0, kPad, gradients ? -2 : 0, gradients ? 4 : 1, cols);
  axis(1, kPad, gradients ? -2 : 0, gradients ? 4 : 1, rows_);
  axis(2, 0, gradients ? -1 : 0, gradients ? 2 : 1, slice_);
  // Runs of columns with one block (kNever runs are never dead).
  std::vector<int32_t> run_block;
  run_.assign(cols.size(), 0);
  for (size_t i = 0; i < cols.size(); ++i) {
    if (i == 0 || cols[i] != cols[i - 1]) {
      run_block.push_back(cols[i]);
      run_last_.push_back(0);
    }
    run_[i] = int32_t(run_block.size()) - 1;
    run_last_.back() = int64_t(i) - kPad;
  }
  runs_ = int(run_block.size());
  words_ = (runs_ + 63) / 64;
  const int va[3] = {g.vol_axis[0], g.vol_axis[1], g.vol_axis[2]};
  const size_t bstride[3] = {1, size_t(nb[0]), size_t(nb[0]) * nb[1]};
  nb_w_ = size_t(nb[va[1]]);
  masks_.assign(size_t(nb[va[2]]) * nb_w_ * size_t(words_), 0);
  layers(nb[va[2]], [&](int bm) {
    for (int bw = 0; bw < nb[va[1]]; ++bw) {
      uint64_t* m = &masks_[(size_t(bm) * nb_w_ + size_t(bw)) * words_];
      for (int j = 0; j < runs_; ++j) {
        const int bu = run_block[size_t(j)];
        if (bu >= 0 && dead[size_t(bu) * bstride[va[0]] + size_t(bw) * bstride[va[1]] + size_t(bm) * bstride[va[2]]])
          m[j >> 6] |= uint64_t(1) << (j & 63);
      }
    }
  });
}

}  // namespace vrw
