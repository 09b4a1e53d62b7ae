// The EIB's data arbiter on hand-made transfers: ring choice and the half-ring rule, the
// three-transfers-per-ring limit, segment overlap, the peak bandwidth of an all-SPE streaming
// load (the paper's 204.8 GB/s) and less when transfers overlap; parameters rejected with one line.
#include <gtest/gtest.h>

#include "models/cell/tlm/eib.h"
#include "reference/error.h"

using namespace vrw::cellbe;

TEST(CellEib, ShortWayRoundAndNeverMoreThanHalfWay) {
  Eib eib({}, 3200);
  // PPE (stop 0) to SPE6 (stop 7): 7 hops clockwise, 5 counter-clockwise.
  const EibGrant a = eib.packet(kStopPpe, kSpeStop[6], 128, 0);
  EXPECT_FALSE(a.clockwise);
  EXPECT_EQ(a.hops, 5);
  // SPE1 (stop 1) to SPE3 (stop 2): one hop clockwise.
  const EibGrant b = eib.packet(kSpeStop[1], kSpeStop[3], 128, 0);
  EXPECT_TRUE(b.clockwise);
  EXPECT_EQ(b.hops, 1);
  // Exactly half way (6 hops): either direction is legal; the arbiter picks a free ring.
  const EibGrant c = eib.packet(kStopPpe, kStopIoif0, 128, 0);
  EXPECT_EQ(c.hops, 6);
  // A 128-byte packet is 8 beats of 16 bytes at the bus clock, plus a bus cycle per hop.
  EXPECT_EQ(b.end - b.start, 8u + 1u);
}

TEST(CellEib, ThreeNonOverlappingTransfersPerRing) {
  EibParams p;
  p.arbitration_bus_cycles = 0;
  Eib eib(p, 3200);
  // Four disjoint one-hop clockwise transfers: three fit on ring 0, the fourth goes to ring 1.
  const EibGrant g0 = eib.packet(0, 1, 128, 0), g1 = eib.packet(2, 3, 128, 0), g2 = eib.packet(4, 5, 128, 0);
  const EibGrant g3 = eib.packet(6, 7, 128, 0);
  EXPECT_EQ(g0.ring, 0);
  EXPECT_EQ(g1.ring, 0);
  EXPECT_EQ(g2.ring, 0);
  EXPECT_EQ(g3.ring, 1);
  EXPECT_EQ(g0.start, g3.start);  // all four at once
  EXPECT_EQ(eib.stats().rings[0].max_concurrent, 3);
}

TEST(CellEib, OverlappingTransfersWait) {
  EibParams p;
  p.arbitration_bus_cycles = 0;
  Eib eib(p, 3200);
  // Four 5-hop clockwise transfers (no counter-clockwise path within 6 hops) that share ring
  // segments: one per clockwise ring at a time, so two wait for the first two.
  EibGrant g[4];
  for (int s = 0; s < 4; ++s) g[s] = eib.packet(s, s + 5, 128, 0);
  for (int s = 0; s < 4; ++s) EXPECT_TRUE(g[s].clockwise);
  EXPECT_EQ(g[0].start, 0u);
  EXPECT_EQ(g[1].start, 0u);
  EXPECT_NE(g[0].ring, g[1].ring);
  EXPECT_EQ(g[2].start, g[0].start + 8);  // a packet holds its segments for its 8 beats
  EXPECT_EQ(g[3].start, g[1].start + 8);
  EXPECT_GT(eib.stats().rings[0].wait_bus_cycles + eib.stats().rings[1].wait_bus_cycles, 0u);
}

TEST(CellEib, PeakBandwidthOfAnAllSpeStreamingLoad) {
  // A full Cell: eight SPEs each stream 64 KB to a neighbour at once. Each stop's ramp moves
  // 16 bytes per bus cycle, so eight streams give 8 x 16 B x 1.6 GHz = 204.8 GB/s, the
  // paper's figure; the rings themselves could carry 4 x 3 x 16 B per bus cycle (96 B per
  // core cycle).
  EibParams p;
  Eib eib(p, 3200);
  const int pairs[8][2] = {{1, 2}, {2, 3}, {3, 4}, {4, 1}, {7, 8}, {8, 9}, {9, 10}, {10, 7}};
  const uint64_t bytes = 64 * 1024;
  // Interleave the streams packet by packet, as the eight DMA engines would.
  std::vector<uint64_t> ready(8, 0);
  for (uint64_t off = 0; off < bytes; off += 128)
    for (int k = 0; k < 8; ++k) ready[size_t(k)] = eib.packet(pairs[k][0], pairs[k][1], 128, ready[size_t(k)]).start;
  const EibStats s = eib.stats();
  EXPECT_NEAR(s.gbytes_per_s, 204.8, 204.8 * 0.03);
  const double ring_peak =
      double(p.rings * p.max_transfers_per_ring * p.bytes_per_bus_cycle) / p.core_cycles_per_bus_cycle;
  EXPECT_EQ(ring_peak, 96.0);
  // Less when the transfers overlap: all eight SPEs read from the MIC, whose ramp carries one
  // stream: 25.6 GB/s.
  Eib eib2(p, 3200);
  std::fill(ready.begin(), ready.end(), 0);
  for (uint64_t off = 0; off < bytes; off += 128)
    for (int k = 0; k < 8; ++k) ready[size_t(k)] = eib2.packet(kStopMic, kSpeStop[k], 128, ready[size_t(k)]).start;
  EXPECT_NEAR(eib2.stats().gbytes_per_s, 25.6, 25.6 * 0.03);
}

TEST(CellEib, InvalidParametersAreOneLine) {
  EibParams p;
  p.max_transfers_per_ring = 0;
  try {
    Eib eib(p, 3200);
    FAIL() << "accepted 0 transfers per ring";
  } catch (const vrw::Error& e) {
    EXPECT_EQ(std::string(e.what()), "cell.EIB: transfers per ring 0 must be between 1 and 6");
    EXPECT_EQ(e.code(), vrw::kExitUsage);
  }
  p = EibParams{};
  p.max_hops = 3;
  EXPECT_THROW(Eib(p, 3200), vrw::Error);
}
