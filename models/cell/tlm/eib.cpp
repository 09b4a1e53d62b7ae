#include "models/cell/tlm/eib.h"

#include <algorithm>

#include "reference/error.h"

namespace vrw::cellbe {

Eib::Eib(const EibParams& p, double core_mhz)
    : p_(p),
      core_mhz_(core_mhz),
      busy_(size_t(p.rings)),
      rs_(size_t(p.rings)),
      out_ramp_(kRingStops),
      in_ramp_(kRingStops) {
  p_.validate("cell.EIB");
}

bool Eib::fits(const std::vector<Busy>& ring, uint64_t s, uint64_t e, uint32_t seg) const {
  int concurrent = 0;
  for (const Busy& b : ring) {
    if (b.end <= s || b.start >= e) continue;
    if (b.segments & seg) return false;
    if (++concurrent >= p_.max_transfers_per_ring) return false;
  }
  return true;
}

int Eib::occupancy(int ring, uint64_t t) const {
  int n = 0;
  for (const Busy& b : busy_.at(size_t(ring))) n += b.start <= t && t < b.end;
  return n;
}

EibGrant Eib::packet(int src, int dst, uint32_t bytes, uint64_t ready) {
  if (src == dst || src < 0 || dst < 0 || src >= kRingStops || dst >= kRingStops)
    throw Error(kExitInternal, std::string("cell.EIB: no ring path from ") + stop_name(src) + " to " + stop_name(dst));
  if (bytes == 0 || bytes > uint32_t(p_.packet_bytes))
    throw Error(kExitInternal, "cell.EIB: packet of " + std::to_string(bytes) + " bytes");
  const uint64_t beats = (bytes + uint32_t(p_.bytes_per_bus_cycle) - 1) / uint32_t(p_.bytes_per_bus_cycle);
  const uint64_t ramp_beats =
      (bytes + uint32_t(p_.ramp_bytes_per_bus_cycle) - 1) / uint32_t(p_.ramp_bytes_per_bus_cycle);
  const int cw = (dst - src + kRingStops) % kRingStops, ccw = kRingStops - cw;
  // Ramps: the source writes and the destination reads one packet at a time.
  const uint64_t r0 = ready + uint64_t(p_.arbitration_bus_cycles);
  // The destination reads the packet `hops` bus cycles after it leaves the source.
  auto ramps_free = [&](int hops) {
    const uint64_t in = in_ramp_[size_t(dst)].free_at(), lag = uint64_t(hops * p_.hop_bus_cycles);
    return std::max({r0, out_ramp_[size_t(src)].free_at(), in > lag ? in - lag : 0});
  };
  EibGrant best;
  uint64_t best_start = UINT64_MAX;
  uint32_t best_seg = 0;
  for (int r = 0; r < p_.rings; ++r) {
    const bool clockwise = r < p_.rings_per_direction;
    const int hops = clockwise ? cw : ccw;
    if (hops > p_.max_hops) continue;  // never more than half way round
    uint32_t seg = 0;
    for (int h = 0; h < hops; ++h) {
      const int k = clockwise ? (src + h) % kRingStops : (src - h - 1 + kRingStops) % kRingStops;
      seg |= 1u << k;
    }
    // The packet holds each segment it crosses for its beats (the data moves through the
    // segments as a train; the hop latency delays delivery, not the next packet).
    const uint64_t occ = beats;
    const uint64_t ramp_free = ramps_free(hops);
    auto& ring = busy_[size_t(r)];
    // Earliest start: the ramp time or the end of a reservation on this ring. Every start is
    // at or after the ramp time: a ring that cannot beat the best so far is not searched, and
    // the ramp time itself (it usually fits) is tried before the other candidates are sorted.
    if (ramp_free > best_start || (ramp_free == best_start && hops >= best.hops)) continue;
    uint64_t start = UINT64_MAX;
    if (fits(ring, ramp_free, ramp_free + occ, seg)) {
      start = ramp_free;
    } else {
      std::vector<uint64_t>& cand = cand_;
      cand.clear();
      for (const Busy& b : ring)
        if (b.end > ramp_free) cand.push_back(b.end);
      std::sort(cand.begin(), cand.end());
      for (uint64_t c : cand)
        if (fits(ring, c, c + occ, seg)) {
          start = c;
          break;
        }
    }
    if (start == UINT64_MAX) continue;
    const bool better = start < best_start || (start == best_start && hops < best.hops);
    if (better) {
      best_start = start;
      best.ring = r;
      best.hops = hops;
      best.clockwise = clockwise;
      best_seg = seg;
    }
  }
  if (best.ring < 0) throw Error(kExitInternal, "cell.EIB: no ring can carry the packet");
  ramp_wait_ += ramps_free(best.hops) - r0;
  best.start = best_start;
  best.end = best_start + beats + uint64_t(best.hops * p_.hop_bus_cycles);
  out_ramp_[size_t(src)].acquire(best_start, ramp_beats, bytes);
  in_ramp_[size_t(dst)].acquire(best_start + uint64_t(best.hops * p_.hop_bus_cycles), ramp_beats, bytes);
  auto& ring = busy_[size_t(best.ring)];
  // Forget reservations that ended long before this request (requests come in time order,
  // give or take a few thousand cycles of the initiators' local time).
  ring.erase(std::remove_if(ring.begin(), ring.end(), [&](const Busy& b) { return b.end + 4096 < ready; }), ring.end());
  ring.push_back({best.start, best.start + beats, best_seg});
  RingStats& s = rs_[size_t(best.ring)];
  ++s.grants;
  s.bytes += bytes;
  s.wait_bus_cycles += best.start - r0;
  s.beat_bus_cycles += beats;
  s.segment_bus_cycles += beats * uint64_t(best.hops);
  s.max_concurrent = std::max(s.max_concurrent, occupancy(best.ring, best.start));
  ++packets_;
  bytes_ += bytes;
  first_ = std::min(first_, ready);
  last_ = std::max(last_, best.end);
  return best;
}

EibGrant Eib::transfer(int src, int dst, uint64_t bytes, uint64_t ready) {
  EibGrant g, first;
  bool any = false;
  // The DMA engine issues the packets of one command back to back: each is ready when the
  // previous one has been granted (the data arbiter then interleaves other initiators').
  uint64_t t = ready;
  for (uint64_t off = 0; off < bytes; off += uint64_t(p_.packet_bytes)) {
    const uint32_t n = uint32_t(std::min<uint64_t>(uint64_t(p_.packet_bytes), bytes - off));
    g = packet(src, dst, n, t);
    if (!any) first = g, any = true;
    t = g.start;
  }
  g.start = first.start;
  return g;
}

EibStats Eib::stats() const {
  EibStats s;
  s.rings = rs_;
  s.packets = packets_;
  s.bytes = bytes_;
  s.elapsed_bus_cycles = last_ > first_ ? last_ - first_ : 0;
  s.ramp_wait_bus_cycles = ramp_wait_;
  for (auto& r : s.rings)
    r.utilisation =
        s.elapsed_bus_cycles ? double(r.segment_bus_cycles) / (double(s.elapsed_bus_cycles) * kRingStops) : 0;
  const double bus_hz = core_mhz_ * 1e6 / p_.core_cycles_per_bus_cycle;
  s.gbytes_per_s = s.elapsed_bus_cycles ? double(bytes_) / (double(s.elapsed_bus_cycles) / bus_hz) / 1e9 : 0;
  return s;
}

}  // namespace vrw::cellbe
