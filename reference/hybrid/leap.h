// Exact empty-space leaping for the float hybrid path (parallel views).
//
// A sample of ray (a, b) at slice t sits in columns c, c+1 of rows r, r+1 (the
// TRILIN footprint, c = floor(u), r = floor(w)); with S > 1 also slice t+1. Its
// ABC neighbours (rays and planes one voxel apart, samples one slice apart, du
// and dw in [0, 1]) reach columns c-2 .. c+4, rows r-2 .. r+4 and slices
// t-1 .. t+2. Call the sample dead when the TF opacity is zero over that whole
// region. Then:
//   - it is transparent (its value mixes voxels of the region), so it adds
//     nothing to a composite, first- or last-opaque pixel;
//   - no sample that is shaded reads it as a gradient neighbour: a shaded
//     sample is not transparent, yet it would lie inside the dead sample's
//     region (a neighbour's footprint is in it by construction).
// So a dead sample is neither interpolated nor classified, and the image is the
// same bit for bit. The region test is per 4^3 block of the volume
// (block_range.h): a sample is dead when the block of its (c, r, t) and the 26
// blocks around it are all of zero opacity (a block and its neighbours span
// voxels [4a-4, 4a+8] on each axis, which holds the reach of every position in
// block a). Positions whose reach leaves the volume are never dead (voxels
// outside read 0, which the block ranges do not cover).
// Without gradients (HybridShaderFloat::uses_gradient false) and with one
// sample per slice, nothing reads a neighbour, and the region is the sample's
// own footprint: columns c, c+1 and rows r, r+1 of slice t, all inside the
// block of (c, r, t) (a block's range covers voxels 4a .. 4a+4), so a sample
// is dead when its own block is empty. (With S > 1 the samples between slices
// t and t+1 also read slice t+1, where the ray has moved by up to a column and
// a row: that reach leaves the block, and the gradient region is used.)
// Not used for perspective views (the rays spread more than one voxel apart,
// so the reach above does not hold) nor for Gouraud with S > 1 (the per-slice
// light values are computed at every slice sample, dead or not).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reference/block_range.h"
#include "reference/hybrid/templates.h"

namespace vrw {

class HybridLeap {
 public:
  // blo/bhi: block_min_max of vol; opacity: the float shader's opacity table;
  // gradients: the region holds the ABC neighbours (else the footprint only).
  HybridLeap(const Volume& vol, const HybridGeometry& g, const std::vector<uint16_t>& blo,
             const std::vector<uint16_t>& bhi, const OpacityRanges& opacity, bool gradients = true, int threads = 1);
  // Columns fall into runs: the columns of one volume block (or a run of
  // columns that are never dead). The dead bits of slice t, row r, one per run
  // (bit j of word j/64), or nullptr when no position of the row can be dead.
  const uint64_t* row(int t, int r) const {
    const int bt = slice_[size_t(t)], br = uint32_t(r + kPad) < rows_.size() ? rows_[size_t(r + kPad)] : kNever;
    return bt < 0 || br < 0 ? nullptr : &masks_[(size_t(bt) * nb_w_ + size_t(br)) * words_];
  }
  // The run of column c, c in [-4, n_u + 4).
  int run(int64_t c) const { return run_[size_t(c + kPad)]; }
  // From run j of a row on, the longest stretch of runs that are all dead or
  // all live (dead: which): its last column.
  int64_t stretch_end(const uint64_t* row, int j, bool& dead) const {
    dead = (row[j >> 6] >> (j & 63)) & 1;
    const uint64_t flip = dead ? ~uint64_t(0) : 0;
    int w = j >> 6;
    uint64_t x = (row[w] ^ flip) & (~uint64_t(0) << (j & 63));  // runs >= j that differ
    while (!x && ++w < words_) x = row[w] ^ flip;
    const int next = w < words_ ? std::min(runs_, w * 64 + __builtin_ctzll(x)) : runs_;
    return run_last_[size_t(next - 1)];
  }

 private:
  static constexpr int32_t kNever = -1;
  static constexpr int kPad = 4;       // columns/rows below 0 that the trilin asks for
  std::vector<int32_t> rows_, slice_;  // per row/slice: its volume block along that axis, or kNever
  std::vector<int32_t> run_;           // per column (+kPad): its run
  std::vector<int64_t> run_last_;      // per run: its last column
  int runs_ = 0, words_ = 0;
  size_t nb_w_ = 0;
  std::vector<uint64_t> masks_;  // per (slice block, row block): the dead bit of each run
};

}  // namespace vrw
