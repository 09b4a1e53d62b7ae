#include "reference/hybrid/prp.h"

#include <algorithm>
#include <climits>

namespace vrw {

BeamBuffer::BeamBuffer(const Volume& vol, const HybridGeometry& g, uint8_t* fetch_counter)
    : vol_(vol), g_(g), counter_(fetch_counter), nu_(g.n[0]) {
  const size_t slices = size_t(g.n[2]);
  store_.assign(slices * 2 * size_t(nu_), 0);
  row_.assign(slices * 2, INT_MIN);
  top_.assign(slices, 0);
  zeros_.assign(size_t(nu_), 0);
}

const uint16_t* BeamBuffer::fetch(int t, int r, int slot, bool count) {
  row_[size_t(t) * 2 + slot] = r;
  if (r < 0 || r >= g_.n[1]) return zeros_.data();
  uint16_t* dst = &store_[(size_t(t) * 2 + slot) * size_t(nu_)];
  const int64_t base = g_.origin + int64_t(r) * g_.stride[1] + int64_t(t) * g_.stride[2];
  const uint16_t* src = vol_.data.data();
  const int64_t su = g_.stride[0];
  if (su == 1)  // a row of the volume, forward or (flipped u) backward: contiguous copies
    std::copy(src + base, src + base + nu_, dst);
  else if (su == -1)
    std::reverse_copy(src + base - (nu_ - 1), src + base + 1, dst);
  else
    for (int u = 0; u < nu_; ++u) dst[u] = src[base + int64_t(u) * su];
  if (count) {
    ++beams_fetched;
    voxels_fetched += nu_;
    if (counter_)
      for (int u = 0; u < nu_; ++u) {
        uint8_t& c = counter_[base + int64_t(u) * g_.stride[0]];
        if (c < 255) ++c;
      }
  }
  return dst;
}

void BeamBuffer::rows(int t, int r, bool count, const uint16_t*& top, const uint16_t*& bottom) {
  const size_t s = size_t(t) * 2;
  auto ptr = [&](int slot) -> const uint16_t* {
    const int rr = row_[s + slot];
    return rr < 0 || rr >= g_.n[1] ? zeros_.data() : &store_[(s + slot) * size_t(nu_)];
  };
  int ts = top_[size_t(t)];
  if (row_[s + ts] == r) {
    // both rows already held
  } else if (row_[s + (ts ^ 1)] == r) {
    // moved down one row: the bottom beam becomes the top one, fetch the new bottom
    ts ^= 1;
    top_[size_t(t)] = uint8_t(ts);
    fetch(t, r + 1, ts ^ 1, count);
  } else {
    fetch(t, r, ts, count);
    fetch(t, r + 1, ts ^ 1, count);
  }
  top = ptr(ts);
  bottom = ptr(ts ^ 1);
}

}  // namespace vrw
