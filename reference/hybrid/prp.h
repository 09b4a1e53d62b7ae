// PRP fetch: beams from the cubic frame buffer into the discrete-ray buffers.
//
// A scanline b of continuous rays needs, in every slice t, the two PRP rows
// r = floor(b/B + dw*t) (top PRP) and r + 1 (bottom PRP), each a beam of n_u
// voxels along u. Per slice the buffer keeps the last two beams; since r never
// decreases as b grows, the bottom beam of one scanline is the top beam of the
// next and each beam (so each voxel) is fetched at most once per projection,
// as Cube-3 requires. Beams outside the volume read 0 and are not fetched.
// Fetch accounting (beams, voxels = Fast Bus traffic) is switched on and off
// by the caller: threads render bands of scanlines, each primed with the
// scanlines above it and ending with those below it that its ABC neighbours
// need (the bit-accurate path and shaded float frames); only the first band
// counts its priming scanlines and only the last band its trailing ones, so
// the counts are those of one sequential pass over the scanlines b_min - border
// .. b_max + border whatever the thread count. Without gradients (the float
// path's one-plane ring) a band only holds the beams of the scanline above it,
// uncounted, and the pass is over b_min .. b_max.
#pragma once
#include <cstdint>
#include <vector>

#include "reference/hybrid/templates.h"
#include "reference/volume.h"

namespace vrw {

class BeamBuffer {
 public:
  // fetch_counter: optional per-voxel counter (volume layout), incremented on counted fetches.
  BeamBuffer(const Volume& vol, const HybridGeometry& g, uint8_t* fetch_counter);
  // Beams of rows r and r+1 of slice t (pointers to n_u voxels at the
  // datapath's 16 bits; a row outside the volume is all zero).
  void rows(int t, int r, bool count, const uint16_t*& top, const uint16_t*& bottom);
  long long beams_fetched = 0, voxels_fetched = 0;
  // Lazy (the float path of parallel views, through TrilinSlice): a fetch is
  // accounted for at once but its voxels are copied into the buffer only when
  // fill(t) asks for slice t's beams, so with leaping the beams of dead rows are
  // never read. The pointers rows() returns stay valid; their contents are the
  // beams once fill(t) is called.
  void set_lazy(bool lazy) { lazy_ = lazy; }
  void fill(int t);

 private:
  const uint16_t* fetch(int t, int r, int slot, bool count);
  void copy(size_t slot_index);
  const Volume& vol_;
  const HybridGeometry& g_;
  uint8_t* counter_;
  int nu_;
  std::vector<uint16_t> store_;  // per slice: 2 slots of n_u voxels
  std::vector<int> row_;         // row held by [slice][slot]; slot 0 holds the top row
  std::vector<uint8_t> top_;     // which slot is the top one
  std::vector<uint8_t> filled_;  // per [slice][slot]: the voxels are copied in
  bool lazy_ = false;
  std::vector<uint16_t> zeros_;
};

}  // namespace vrw
