#include "reference/block_range.h"

#include "reference/parallel.h"

namespace vrw {

void block_min_max(const Volume& vol, int threads, std::vector<uint16_t>& blo, std::vector<uint16_t>& bhi) {
  const int nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2], B = 1 << kBlockShift;
  const int bx = block_count(nx), by = block_count(ny), bz = block_count(nz);
  // Separable: rows, then planes, then blocks; threads over z.
  std::vector<uint16_t> rlo(size_t(nz) * ny * bx), rhi(rlo.size());
  parallel_tiles(nz, 1, 4, threads, [&](int, int z0, int, int z1, int) {
    for (int k = z0; k < z1; ++k)
      for (int j = 0; j < ny; ++j) {
        const uint16_t* row = &vol.data[vol.index(0, j, k)];
        const size_t o = (size_t(k) * ny + j) * bx;
        for (int a = 0; a < bx; ++a) {
          uint16_t l = 65535, h = 0;
          for (int i = a * B, e = std::min(nx - 1, a * B + B); i <= e; ++i) {
            l = row[i] < l ? row[i] : l;
            h = row[i] > h ? row[i] : h;
          }
          rlo[o + a] = l;
          rhi[o + a] = h;
        }
      }
  });
  std::vector<uint16_t> plo(size_t(nz) * by * bx), phi(plo.size());
  parallel_tiles(nz, 1, 4, threads, [&](int, int z0, int, int z1, int) {
    for (int k = z0; k < z1; ++k)
      for (int b = 0; b < by; ++b)
        for (int a = 0; a < bx; ++a) {
          uint16_t l = 65535, h = 0;
          for (int j = b * B, e = std::min(ny - 1, b * B + B); j <= e; ++j) {
            const size_t r = (size_t(k) * ny + j) * bx + a;
            l = std::min(l, rlo[r]);
            h = std::max(h, rhi[r]);
          }
          plo[(size_t(k) * by + b) * bx + a] = l;
          phi[(size_t(k) * by + b) * bx + a] = h;
        }
  });
  blo.assign(size_t(bx) * by * bz, 0);
  bhi.assign(blo.size(), 0);
  for (int c = 0; c < bz; ++c)
    for (int b = 0; b < by; ++b)
      for (int a = 0; a < bx; ++a) {
        uint16_t l = 65535, h = 0;
        for (int k = c * B, e = std::min(nz - 1, c * B + B); k <= e; ++k) {
          const size_t r = (size_t(k) * by + b) * bx + a;
          l = std::min(l, plo[r]);
          h = std::max(h, phi[r]);
        }
        blo[(size_t(c) * by + b) * bx + a] = l;
        bhi[(size_t(c) * by + b) * bx + a] = h;
      }
}

OpacityRanges::OpacityRanges(const std::vector<float>& table, int n) : n_(n) {
  prefix_.assign(size_t(n) + 3, 0);
  for (int i = 0; i <= n + 1; ++i) prefix_[size_t(i) + 1] = prefix_[size_t(i)] + (table[size_t(i)] > 0);
}

}  // namespace vrw
