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
#include <cstdint>
#include <vector>

#include "reference/block_range.h"
#include "reference/hybrid/templates.h"

namespace vrw {

class HybridLeap {
 public:
  // blo/bhi: block_min_max of vol; opacity: the float shader's opacity table.
  // gradients: the region holds the ABC neighbours (else the footprint only).
  HybridLeap(const Volume& vol, const HybridGeometry& g, const std::vector<uint16_t>& blo,
             const std::vector<uint16_t>& bhi, const OpacityRanges& opacity, bool gradients = true);
  // Base index of slice t, row r; kNever when no position of the row can be dead.
  static constexpr int32_t kNever = -1;
  int32_t row(int t, int r) const {
    const int32_t bt = slice_[size_t(t)], br = uint32_t(r + kPad) < rows_.size() ? rows_[size_t(r + kPad)] : kNever;
    return bt < 0 || br < 0 ? kNever : bt + br;
  }
  // Column c (may lie outside [0, n_u)) of a row whose base is not kNever.
  bool dead(int32_t row, int64_t c) const {
    const int32_t bc = uint64_t(c + kPad) < uint64_t(cols_.size()) ? cols_[size_t(c + kPad)] : kNever;
    return bc >= 0 && dead_[size_t(row + bc)] != 0;
  }
  // The last column of the run of columns that share c's block (so are dead
  // when c is), c itself included.
  int64_t run_end(int64_t c) const { return run_end_[size_t(c + kPad)]; }

 private:
  static constexpr int kPad = 4;              // columns/rows below 0 that the trilin asks for
  std::vector<int32_t> cols_, rows_, slice_;  // per traversal position: block offset in dead_, or kNever
  std::vector<int64_t> run_end_;              // per column (cols_ index): last column with the same offset
  std::vector<uint8_t> dead_;                 // per volume block: it and its 26 neighbours are empty
};

}  // namespace vrw
