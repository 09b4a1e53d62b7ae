#include "reference/block_range.h"

#include "reference/parallel.h"

namespace vrw {

void block_min_max(const Volume& vol, int threads, std::vector<uint16_t>& blo, std::vector<uint16_t>& bhi) {
  const int nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2], B = 1 << kBlockShift;
  const int bx = block_count(nx), by = block_count(ny), bz = block_count(nz);
  blo.assign(size_t(bx) * by * bz, 0);
  bhi.assign(blo.size(), 0);
  // Separable, one layer of blocks per task: the slices of the layer folded
  // into one plane, then the plane's rows into one row per block row, then
  // that row's runs into blocks. The first two passes run over whole rows (the
  // compiler vectorises them) and the layer's plane stays in cache.
  parallel_tiles(bz, 1, 1, threads, [&](int, int c0, int, int c1, int) {
    std::vector<uint16_t> zl(static_cast<size_t>(nx) * ny), zh(zl.size()), yl(static_cast<size_t>(nx)), yh(yl.size());
    auto fold = [nx](uint16_t* lo, uint16_t* hi, const uint16_t* q) {
      for (int i = 0; i < nx; ++i) {
        lo[i] = std::min(lo[i], q[i]);
        hi[i] = std::max(hi[i], q[i]);
      }
    };
    for (int c = c0; c < c1; ++c) {
      const int k0 = c * B, k1 = std::min(nz - 1, k0 + B);
      for (int j = 0; j < ny; ++j) {
        uint16_t *lo = &zl[size_t(j) * nx], *hi = &zh[size_t(j) * nx];
        const uint16_t* r = &vol.data[vol.index(0, j, k0)];
        std::copy(r, r + nx, lo);
        std::copy(r, r + nx, hi);
        for (int k = k0 + 1; k <= k1; ++k) fold(lo, hi, &vol.data[vol.index(0, j, k)]);
      }
      for (int b = 0; b < by; ++b) {
        const int j0 = b * B, j1 = std::min(ny - 1, j0 + B);
        std::copy(&zl[size_t(j0) * nx], &zl[size_t(j0) * nx] + nx, yl.begin());
        std::copy(&zh[size_t(j0) * nx], &zh[size_t(j0) * nx] + nx, yh.begin());
        for (int j = j0 + 1; j <= j1; ++j) {
          for (int i = 0; i < nx; ++i) {
            yl[size_t(i)] = std::min(yl[size_t(i)], zl[size_t(j) * nx + i]);
            yh[size_t(i)] = std::max(yh[size_t(i)], zh[size_t(j) * nx + i]);
          }
        }
        for (int a = 0; a < bx; ++a) {
          uint16_t l = 65535, h = 0;
          for (int i = a * B, e = std::min(nx - 1, a * B + B); i <= e; ++i) {
            l = std::min(l, yl[size_t(i)]);
            h = std::max(h, yh[size_t(i)]);
          }
          blo[(size_t(c) * by + b) * bx + a] = l;
          bhi[(size_t(c) * by + b) * bx + a] = h;
        }
      }
    }
  });
}

OpacityRanges::OpacityRanges(const std::vector<float>& table, int n) : n_(n) {
  prefix_.assign(size_t(n) + 3, 0);
  for (int i = 0; i <= n + 1; ++i) prefix_[size_t(i) + 1] = prefix_[size_t(i)] + (table[size_t(i)] > 0);
}

}  // namespace vrw
