// Block tests of the pin-level VIRIM blocks, each driven at its ports: the address sequence
// against the golden resampler's positions, conflict-free neighbours, Fast Page Mode timing
// on a hand-made access stream, weights that sum to one (a constant field reproduced), the
// Sobel against the golden's, FIFO full/empty and back-pressure, invalid parameters.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/dsp_fifos.h"
#include "models/virim/rtl_models/interpolator.h"
#include "models/virim/rtl_models/neighbour_memory.h"
#include "models/virim/rtl_models/sobel.h"
#include "models/virim/rtl_models/virim.h"
#include "models/virim/rtl_models/weight_memory.h"
#include "models/virim/testbench/bench.h"
#include "reference/generators.h"
#include "reference/object_order/resampler.h"      // golden: SliceGrid, FixedGeometryUnit::address
#include "reference/object_order/sobel.h"          // golden: sobel_window_fixed
#include "reference/object_order/weight_memory.h"  // golden host stage: the weight tables
#include "rtl_models/common/handshake.h"
#include "tests/common/sc_test_kit.h"

using namespace sc_core;
using namespace vrw;
using namespace vrw::rtl::virim;
using vrw::rtl::Handshake;
using vrw::test::ScTest;
using vrw::test::StreamDriver;
using vrw::test::StreamMonitor;

namespace {
class VirimBlocks : public ScTest {};
sc_time period() { return sc_time(25, SC_NS); }
}  // namespace

TEST_F(VirimBlocks, AddressSequenceMatchesGoldenResamplerPositions) {
  const Volume vol = make_marschner_lobb(16);
  oo::ObjectOrderParams p;
  p.view.width = 9, p.view.height = 7, p.view.azimuth = 30, p.view.elevation = 20;
  p.step = 1.5;
  p.bit_accurate = true;
  const oo::SliceGrid g(vol, p);
  const oo::FixedGeometryUnit gu(vol, p, g);
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst"), start("start");
  Handshake<Location> out("out");
  AddressGenerator ag("ag");
  ag.clk(clk), ag.rst(rst), ag.start(start);
  out.bind_producer(ag.out_valid, ag.out_ready, ag.out_data);
  StreamMonitor<Location> mon("mon", [](uint64_t c) { return c % 5 == 3; });  // back-pressure
  mon.clk(clk), mon.valid(out.valid), mon.ready(out.ready), mon.data(out.data);
  AddressConfig c;
  c.width = g.width, c.rows = g.height + 2, c.slices = g.slices;
  for (int a = 0; a < 3; ++a) c.dims[a] = vol.dims[size_t(a)];
  ag.configure(c);
  for (int v = -1; v <= g.height; ++v)
    for (int u = -1; u <= g.width; ++u) {
      const oo::RayAddress r = gu.address(u, v);
      auto& rr = ag.ray_memory()[size_t(v + 1) * size_t(g.width + 2) + size_t(u + 1)];
      for (int a = 0; a < 3; ++a) rr.p0[a] = r.p0[a], rr.dp[a] = r.dp[a];
    }
  start.write(true);
  sc_start(2 * period());
  start.write(false);
  const size_t n = size_t(g.width + 2) * size_t(g.height + 2) * size_t(g.slices + 2);
  sc_start(period() * double(n * 2 + 50));
  ASSERT_EQ(mon.received.size(), n);
  // Expected: the golden's P_k = P0 + (k+1)*DP, rounded to the weight resolution and split
  // (resampler.h stages 1-2), in slice / row / column order.
  const int F = p.fixed.pos_frac_bits, b = p.fixed.weight_frac_bits;
  size_t i = 0, mismatches = 0;
  for (int k = -1; k <= g.slices; ++k)
    for (int v = -1; v <= g.height; ++v)
      for (int u = -1; u <= g.width; ++u, ++i) {
        const oo::RayAddress r = gu.address(u, v);
        int64_t cell[3];
        uint32_t w = 0;
        for (int a = 0; a < 3; ++a) {
          const int64_t R = r.p0[a] + int64_t(k + 1) * r.dp[a] + (int64_t(1) << (F - b - 1));
          cell[a] = R >> F;
          w = (w << b) | uint32_t((R & ((int64_t(1) << F) - 1)) >> (F - b));
        }
        const Location& l = mon.received[i];
        mismatches += l.i != cell[0] || l.j != cell[1] || l.k != cell[2] || l.waddr != w;
      }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(ag.stats().output_stall_cycles, 0u);  // the back-pressure held it up
}

TEST_F(VirimBlocks, EightNeighboursAreConflictFreeAndReadTheVolume) {
  // Every cell's eight neighbours sit in eight different banks.
  for (int k = -1; k < 9; ++k)
    for (int j = -1; j < 9; ++j)
      for (int i = -1; i < 9; ++i) {
        std::set<int> banks;
        for (int n = 0; n < 8; ++n)
          banks.insert(NeighbourMemory::bank_of(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2)));
        ASSERT_EQ(banks.size(), 8u) << i << "," << j << "," << k;
      }
  // The memory returns the voxels, 0 outside the cube, at one location per clock when all
  // reads are page hits or cache hits.
  const Volume vol = make_marschner_lobb(8);
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  NeighbourMemoryParams mp;
  mp.words_per_bank = 512;  // one 8x8x8-word brick
  NeighbourMemory mem("mem", mp);
  mem.set_dims(8, 8, 8);
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) mem.write_voxel(x, y, z, vol.at(x, y, z));
  std::vector<Location> stream;
  std::mt19937 rng(3);
  for (int t = 0; t < 200; ++t) {
    Location l;
    l.i = int(rng() % 10) - 1, l.j = int(rng() % 10) - 1, l.k = int(rng() % 10) - 1;
    stream.push_back(l);
  }
  Handshake<Location> in("in");
  Handshake<Cell> out("out");
  StreamDriver<Location> drv("drv", stream);
  StreamMonitor<Cell> mon("mon");
  mem.clk(clk), mem.rst(rst), drv.clk(clk), mon.clk(clk);
  in.bind_producer(drv.valid, drv.ready, drv.data);
  in.bind_consumer(mem.in_valid, mem.in_ready, mem.in_data);
  out.bind_producer(mem.out_valid, mem.out_ready, mem.out_data);
  out.bind_consumer(mon.valid, mon.ready, mon.data);
  sc_start(period() * 2000);
  ASSERT_EQ(mon.received.size(), stream.size());
  for (size_t t = 0; t < stream.size(); ++t)
    for (int n = 0; n < 8; ++n) {
      const Location& l = stream[t];
      ASSERT_EQ(mon.received[t].v[size_t(n)], vol.at_or_zero(l.i + (n & 1), l.j + ((n >> 1) & 1), l.k + (n >> 2)));
    }
}

TEST_F(VirimBlocks, FastPageModeTimingOnAHandMadeStream) {
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  NeighbourMemoryParams mp;
  mp.page_words = 4, mp.page_hit_cycles = 1, mp.page_miss_cycles = 5, mp.words_per_bank = 64;
  mp.layout = DramLayout::kLinear;  // the hand-made stream below is laid out for linear pages
  NeighbourMemory mem("mem", mp);
  mem.set_dims(8, 8, 8);  // X = Y = 4 words per bank row: word = (x>>1) + 4*((y>>1) + 4*(z>>1))
  auto L = [](int i, int j, int k) {
    Location l;
    l.i = i, l.j = j, l.k = k;
    return l;
  };
  // cell           bank words          expected cost
  // (0,0,0)        all word 0          8 misses: 5   (pages closed)
  // (0,0,0)        same words          8 cache hits: 1
  // (2,0,0)        all word 1          8 page hits: 1
  // (4,0,0)        all word 2          8 page hits: 1
  // (0,2,0)        all word 4          8 misses (page 1): 5
  // (1,0,0)        words 0 / 1         even-x banks word 1 (page 0: miss), odd-x word 0 (miss): 5
  // (-1,-1,-1)     only V7 = voxel (0,0,0) inside: bank 0, word 0 (cached word 1), page 0 open: hit, 1
  // (20,20,20)     all outside: 1
  const std::vector<Location> s = {L(0, 0, 0), L(0, 0, 0), L(2, 0, 0),    L(4, 0, 0),
                                   L(0, 2, 0), L(1, 0, 0), L(-1, -1, -1), L(20, 20, 20)};
  const std::vector<unsigned> cost = {5, 1, 1, 1, 5, 5, 1, 1};
  Handshake<Location> in("in");
  Handshake<Cell> out("out");
  StreamDriver<Location> drv("drv", s);
  StreamMonitor<Cell> mon("mon");
  mem.clk(clk), mem.rst(rst), drv.clk(clk), mon.clk(clk);
  in.bind_producer(drv.valid, drv.ready, drv.data);
  in.bind_consumer(mem.in_valid, mem.in_ready, mem.in_data);
  out.bind_producer(mem.out_valid, mem.out_ready, mem.out_data);
  out.bind_consumer(mon.valid, mon.ready, mon.data);
  sc_start(period() * 200);
  ASSERT_EQ(mon.received.size(), s.size());
  // Output spacing follows the costs: the gap before item t+1 is its access time.
  for (size_t t = 1; t < s.size(); ++t) EXPECT_EQ(mon.cycles[t] - mon.cycles[t - 1], cost[t]) << "item " << t;
  const auto st = mem.stats();
  EXPECT_EQ(st.page_misses, 8u + 8u + 8u);
  EXPECT_EQ(st.page_hits, 8u + 8u + 1u);
  EXPECT_EQ(st.cache_hits, 8u);
  EXPECT_EQ(st.outside_voxels, 7u + 8u);
}

TEST_F(VirimBlocks, WeightsSumToOneSoAConstantFieldIsReproduced) {
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  WeightMemory wm("wm", 6);
  Interpolator ip("ip", 16, 16);
  // The host loads each filter (tri-linear, then the sinc the stream below runs on).
  for (auto filter : {oo::ResampleFilter::kTrilinear, oo::ResampleFilter::kSinc}) {
    const oo::WeightMemory tables(filter, 6, 16);
    for (int n = 0; n < 8; ++n) {
      const auto m = tables.memory(n);
      for (uint32_t a = 0; a < tables.entries(); ++a) wm.memories().write(size_t(n), a, m[a]);
    }
    for (uint32_t a = 0; a < tables.entries(); ++a) {
      uint32_t sum = 0;
      for (int n = 0; n < 8; ++n) sum += wm.memories().read(size_t(n), a);
      ASSERT_EQ(sum, 1u << 15) << "entry " << a;
    }
  }
  std::vector<Cell> stream;
  std::mt19937 rng(5);
  for (int t = 0; t < 300; ++t) {
    Cell c;
    const uint16_t d = uint16_t(rng());
    c.v.fill(d);
    c.waddr = rng() % (1u << 18);
    stream.push_back(c);
  }
  Handshake<Cell> in("in");
  Handshake<Weighted> mid("mid");
  Handshake<uint16_t> out("out");
  StreamDriver<Cell> drv("drv", stream, [](uint64_t c) { return c % 7 == 0; });
  StreamMonitor<uint16_t> mon("mon", [](uint64_t c) { return c % 4 == 1; });
  wm.clk(clk), wm.rst(rst), ip.clk(clk), ip.rst(rst), drv.clk(clk), mon.clk(clk);
  in.bind_producer(drv.valid, drv.ready, drv.data);
  in.bind_consumer(wm.in_valid, wm.in_ready, wm.in_data);
  mid.bind_producer(wm.out_valid, wm.out_ready, wm.out_data);
  mid.bind_consumer(ip.in_valid, ip.in_ready, ip.in_data);
  out.bind_producer(ip.out_valid, ip.out_ready, ip.out_data);
  out.bind_consumer(mon.valid, mon.ready, mon.data);
  sc_start(period() * 1000);
  ASSERT_EQ(mon.received.size(), stream.size());
  for (size_t t = 0; t < stream.size(); ++t) ASSERT_EQ(mon.received[t], stream[t].v[0]) << t;
}

// A Sobel between a stream driver that offers a word every drive_every-th
// clock and a monitor that accepts one every accept_every-th.
struct SobelBench {
  Handshake<uint16_t> in{"in"};
  Handshake<PlaneWord> out{"out"};
  StreamDriver<uint16_t> drv;
  StreamMonitor<PlaneWord> mon;
  SobelBench(Sobel& sobel, sc_clock& clk, sc_signal<bool>& rst, std::vector<uint16_t> data, uint64_t drive_every,
             uint64_t accept_every)
      : drv("drv", std::move(data), [drive_every](uint64_t c) { return c % drive_every == 0; }),
        mon("mon", [accept_every](uint64_t c) { return c % accept_every == 0; }) {
    sobel.clk(clk), sobel.rst(rst), drv.clk(clk), mon.clk(clk);
    in.bind_producer(drv.valid, drv.ready, drv.data);
    in.bind_consumer(sobel.in_valid, sobel.in_ready, sobel.in_data);
    out.bind_producer(sobel.out_valid, sobel.out_ready, sobel.out_data);
    out.bind_consumer(mon.valid, mon.ready, mon.data);
  }
};

TEST_F(VirimBlocks, SobelMatchesTheGoldenOnItsLineBuffers) {
  const int W = 7, R = 6, slices = 2;
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  Sobel sobel("sobel", 16, 16);
  sobel.configure(W, R);
  std::vector<uint16_t> d;
  std::mt19937 rng(11);
  for (int i = 0; i < (W + 2) * R * slices; ++i) d.push_back(uint16_t(rng()));
  SobelBench bench(sobel, clk, rst, d, 3, 5);
  auto& mon = bench.mon;
  sc_start(period() * 2000);
  ASSERT_EQ(mon.received.size(), size_t(W * (R - 2) * slices));
  size_t i = 0;
  for (int k = 0; k < slices; ++k)
    for (int r = 1; r < R - 1; ++r)
      for (int u = 0; u < W; ++u, ++i) {
        int32_t win[3][3];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) win[a][b] = d[size_t(k * R + r - 1 + a) * (W + 2) + size_t(u + b)];
        int16_t gx, gy;
        oo::sobel_window_fixed(win, 16, 16, gx, gy);
        ASSERT_EQ(mon.received[i].w.rho, win[1][1]);
        ASSERT_EQ(mon.received[i].w.gx, gx) << k << "," << r << "," << u;
        ASSERT_EQ(mon.received[i].w.gy, gy);
        ASSERT_EQ(mon.received[i].plane, r - 1);
      }
}

TEST_F(VirimBlocks, SobelFillsSkippedPositionsAndSendsOnlyTheWordRange) {
  // Per-ray entry and exit on a hand-made ray table with random ranges, not the host's: words
  // whose window has skipped positions (they read the outside density), and words completed at
  // a skipped position (which the block owes and sends at the next edges). Inputs come only for
  // generated positions.
  const int W = 6, R = 5, K = 3;
  const uint16_t outside = 777;
  std::mt19937 rng(5);
  std::vector<RayRegisters> rays(size_t((W + 2) * R));
  for (auto& r : rays) {
    r.gen_lo = int(rng() % 4) - 1, r.gen_hi = r.gen_lo + int(rng() % 4) - 1;
    r.word_lo = int(rng() % 4) - 1, r.word_hi = r.word_lo + int(rng() % 4);
  }
  auto at = [&](int r, int u) -> const RayRegisters& { return rays[size_t(r * (W + 2) + u)]; };
  std::vector<uint16_t> in;
  std::vector<std::vector<uint16_t>> dens(size_t((K + 2) * R), std::vector<uint16_t>(size_t(W + 2)));
  for (int k = -1; k <= K; ++k)
    for (int r = 0; r < R; ++r)
      for (int u = 0; u < W + 2; ++u) {
        const bool gen = k >= at(r, u).gen_lo && k <= at(r, u).gen_hi;
        const uint16_t v = gen ? uint16_t(rng()) : outside;
        if (gen) in.push_back(v);
        dens[size_t((k + 1) * R + r)][size_t(u)] = v;
      }
  std::vector<PlaneWord> want;
  int owed = 0;  // words whose window completes at a skipped position
  for (int k = -1; k <= K; ++k)
    for (int r = 1; r + 1 < R; ++r)
      for (int u = 1; u <= W; ++u) {
        if (k < at(r, u).word_lo || k > at(r, u).word_hi) continue;
        owed += !(k >= at(r + 1, u + 1).gen_lo && k <= at(r + 1, u + 1).gen_hi);
        int32_t win[3][3];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) win[a][b] = dens[size_t((k + 1) * R + r - 1 + a)][size_t(u - 1 + b)];
        PlaneWord w;
        w.w.rho = uint16_t(win[1][1]);
        oo::sobel_window_fixed(win, 16, 16, w.w.gx, w.w.gy);
        w.plane = r - 1;
        want.push_back(w);
      }
  ASSERT_GT(owed, 5);  // the table exercises the owed words
  ASSERT_LT(in.size(), size_t((K + 2) * R * (W + 2)));
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  Sobel sobel("sobel", 16, 16);
  sobel.configure(W, R);
  sobel.clip(rays, K, outside);
  SobelBench bench(sobel, clk, rst, in, 4, 3);
  auto& mon = bench.mon;
  sc_start(period() * 2000);
  EXPECT_EQ(sobel.stage_stats().items_in, in.size());
  ASSERT_EQ(mon.received.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) ASSERT_EQ(mon.received[i], want[i]) << i;
}

TEST_F(VirimBlocks, DspFifoFullEmptyAndBackPressure) {
  sc_clock clk("clk", period());
  sc_signal<bool> rst("rst");
  DspFifosParams fp;
  fp.fifos = 1, fp.depth = 4;
  DspFifos fifos("fifos", fp);
  std::vector<BusWord> items;
  for (int i = 0; i < 40; ++i) items.push_back({uint16_t(i), int16_t(-i), int16_t(2 * i)});
  Handshake<BusWord> in("in"), out("out");
  StreamDriver<BusWord> drv("drv", items, [](uint64_t c) { return c > 60 && c < 90; });  // a gap: empty
  // A slow consumer (a DSP taking one word per 5 clocks) fills the FIFO.
  StreamMonitor<BusWord> mon("mon", [](uint64_t c) { return c % 5 != 0; });
  fifos.clk(clk), fifos.rst(rst), drv.clk(clk), mon.clk(clk);
  in.bind_producer(drv.valid, drv.ready, drv.data);
  in.bind_consumer(fifos.in_valid[0], fifos.in_ready[0], fifos.in_data);
  out.bind_producer(fifos.out_valid[0], fifos.out_ready[0], fifos.out_data[0]);
  out.bind_consumer(mon.valid, mon.ready, mon.data);
  sc_start(period() * 400);
  ASSERT_EQ(mon.received.size(), items.size());
  for (size_t i = 0; i < items.size(); ++i) ASSERT_EQ(mon.received[i], items[i]);
  EXPECT_EQ(fifos.stats(0).max_occupancy, 4u);
  EXPECT_GT(fifos.stats(0).full_cycles, 20u);
  EXPECT_GT(fifos.stats(0).empty_cycles, 5u);
}

TEST_F(VirimBlocks, InvalidParametersAreRejectedWithOneLine) {
  auto msg = [](auto fn) {
    try {
      fn();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), kExitUsage);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  VirimParams p;
  p.dsp.dsps = 0;
  EXPECT_NE(msg([&] { p.validate("virim"); }).find("DSPs 0"), std::string::npos);
  p = VirimParams{};
  p.fifo_depth = 0;
  EXPECT_NE(msg([&] { p.validate("virim"); }).find("FIFO depth 0"), std::string::npos);
  NeighbourMemoryParams mp;  // 4 Mbit parts: 256^3 fits, 512x512x256 does not
  Volume big;
  big.dims = {512, 512, 256};
  const std::string m = msg([&] { bench::virim::check_volume_fits(mp, big); });
  EXPECT_NE(m.find("does not fit the DRAM"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  mp.words_per_bank = size_t(1) << 23;  // 16 Mbit parts
  EXPECT_EQ(msg([&] { bench::virim::check_volume_fits(mp, big); }), "no error");
}
