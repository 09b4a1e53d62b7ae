#include "reference/hybrid/prp.h"

#include <algorithm>
#include <climits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace vrw {

namespace {
// dst[i] = src[n-1-i]. std::reverse_copy does not vectorise; SSE2 (baseline
// x86-64) reverses eight 16-bit words in three shuffles.
void reverse_copy16(const uint16_t* src, int n, uint16_t* dst) {
  int i = 0;
#ifdef __SSE2__
  for (; i + 8 <= n; i += 8) {
    __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + n - 8 - i));
    v = _mm_shufflelo_epi16(v, _MM_SHUFFLE(0, 1, 2, 3));
    v = _mm_shufflehi_epi16(v, _MM_SHUFFLE(0, 1, 2, 3));
    v = _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + i), v);
  }
#endif
  for (; i < n; ++i) dst[i] = src[n - 1 - i];
}
}  // namespace

BeamBuffer::BeamBuffer(const Volume& vol, const HybridGeometry& g, uint8_t* fetch_counter)
    : vol_(vol), g_(g), counter_(fetch_counter), nu_(g.n[0]) {
  const size_t slices = size_t(g.n[2]);
  store_.assign(slices * 2 * size_t(nu_), 0);
  row_.assign(slices * 2, INT_MIN);
  top_.assign(slices, 0);
  filled_.assign(slices * 2, 0);
  zeros_.assign(size_t(nu_), 0);
}

const uint16_t* BeamBuffer::fetch(int t, int r, int slot, bool count) {
  const size_t s = size_t(t) * 2 + slot;
  row_[s] = r;
  if (r < 0 || r >= g_.n[1]) return zeros_.data();
  filled_[s] = 0;
  if (!lazy_) copy(s);
  if (count) {
    ++beams_fetched;
    voxels_fetched += nu_;
    if (counter_) {
      const int64_t base = g_.origin + int64_t(r) * g_.stride[1] + int64_t(t) * g_.stride[2];
      for (int u = 0; u < nu_; ++u) {
        uint8_t& c = counter_[base + int64_t(u) * g_.stride[0]];
        if (c < 255) ++c;
      }
    }
  }
  return &store_[s * size_t(nu_)];
}

void BeamBuffer::copy(size_t s) {
  const int r = row_[s], t = int(s / 2);
  uint16_t* dst = &store_[s * size_t(nu_)];
  const int64_t base = g_.origin + int64_t(r) * g_.stride[1] + int64_t(t) * g_.stride[2];
  const uint16_t* src = vol_.data.data();
  const int64_t su = g_.stride[0];
  if (su == 1)  // a row of the volume, forward or (flipped u) backward: contiguous copies
    std::copy(src + base, src + base + nu_, dst);
  else if (su == -1)
    reverse_copy16(src + base - (nu_ - 1), nu_, dst);
  else
    for (int u = 0; u < nu_; ++u) dst[u] = src[base + int64_t(u) * su];
  filled_[s] = 1;
}

void BeamBuffer::fill(int t) {
  for (size_t s = size_t(t) * 2; s < size_t(t) * 2 + 2; ++s)
    if (!filled_[s] && row_[s] >= 0 && row_[s] < g_.n[1]) copy(s);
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
