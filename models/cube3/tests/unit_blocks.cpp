// Block tests of the pin-level Cube-3 model, each block driven by a clocked
// stimulus at its ports: CFB skewing and de-skewing with zero conflicts for
// every beam of every axis (and the naive mapping's conflicts), Fast Bus
// throughput and credit back-pressure, the 2D skewed ray buffers, TRILIN
// against the golden interpolation, the RPC tree against sequential
// compositing, and invalid parameters. One elaboration per TEST (ctest runs
// each in its own process).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "models/cube3/rtl_models/cfb.h"
#include "models/cube3/rtl_models/fast_bus.h"
#include "models/cube3/rtl_models/ray_buffer.h"
#include "models/cube3/rtl_models/rpc.h"
#include "models/cube3/rtl_models/trilin.h"
#include "reference/hybrid/rpc.h"     // golden hybrid: rpc_sequential_fixed, rpc_tree_fixed
#include "reference/hybrid/trilin.h"  // golden hybrid: trilin_lerp
#include "tests/common/sc_test_kit.h"

using namespace sc_core;
using namespace vrw::rtl;
using namespace vrw::rtl::cube3;
using vrw::test::Clocked;

namespace {

uint16_t voxel_value(int x, int y, int z) { return uint16_t((x * 131 + y * 7919 + z * 104729 + 17) & 0xffff); }

struct CfbRun {
  std::vector<std::array<int, 3>> requests;  // axis, c0, c1
  std::vector<LaneVec<uint16_t>> beams;
  std::vector<int> tags;
  uint64_t cycles = 0;
};

// Drives every beam of every axis through a CFB and collects the de-skewed beams.
CfbRun run_cfb(CFB& cfb, int n, bool bus_stalls) {
  CfbRun run;
  for (int axis = 0; axis < 3; ++axis)
    for (int c0 = 0; c0 < n; ++c0)
      for (int c1 = 0; c1 < n; ++c1) run.requests.push_back({axis, c0, c1});
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), req_valid("req_valid"), req_ready("req_ready"), beam_valid("beam_valid"),
      beam_ready("beam_ready");
  sc_signal<int> axis("axis"), c0("c0"), c1("c1");
  sc_signal<BeamTag> tag("tag"), btag("btag");
  sc_signal<LaneVec<uint16_t>> beam("beam");
  cfb.clk(clk), cfb.rst(rst), cfb.req_valid(req_valid), cfb.req_ready(req_ready), cfb.req_axis(axis);
  cfb.req_c0(c0), cfb.req_c1(c1), cfb.req_tag(tag), cfb.beam_valid(beam_valid), cfb.beam_ready(beam_ready);
  cfb.beam(beam), cfb.beam_tag(btag);
  size_t next = 0;
  bool pending = false;
  uint64_t cyc = 0;
  Clocked drv("drv", [&] {
    if (pending && req_valid.read() && req_ready.read()) ++next, pending = false;
    if (next < run.requests.size()) {
      const auto& r = run.requests[next];
      axis.write(r[0]), c0.write(r[1]), c1.write(r[2]);
      BeamTag t;
      t.prp = int(next);
      tag.write(t);
      pending = true;
    }
    req_valid.write(pending);
  });
  Clocked mon("mon", [&] {
    ++cyc;
    if (beam_valid.read() && beam_ready.read()) {
      run.beams.push_back(beam.read());
      run.tags.push_back(btag.read().prp);
    }
    beam_ready.write(!bus_stalls || (cyc % 3) != 0);
    if (run.beams.size() == run.requests.size()) sc_stop();
  });
  drv.clk(clk), mon.clk(clk);
  sc_start(sc_time(double(run.requests.size()) * (4 * n + 10) * 10, SC_NS));
  run.cycles = cyc;
  return run;
}

void check_beams(const CfbRun& run, int n) {
  ASSERT_EQ(run.beams.size(), run.requests.size());
  for (size_t b = 0; b < run.beams.size(); ++b) {
    ASSERT_EQ(run.tags[b], int(b)) << "beams out of order";
    const auto& r = run.requests[b];
    for (int p = 0; p < n; ++p) {
      int c[3];
      c[r[0]] = p;
      c[r[0] == 0 ? 1 : 0] = r[1];
      c[r[0] == 2 ? 1 : 2] = r[2];
      ASSERT_EQ(run.beams[b][size_t(p)], voxel_value(c[0], c[1], c[2]))
          << "beam " << b << " (axis " << r[0] << ") position " << p << " not de-skewed into beam order";
    }
  }
}

}  // namespace

TEST(Cube3Cfb, SkewedEveryBeamOfEveryAxisConflictFreeAndDeskewed) {
  vrw::sc::claim_elaboration("CFB skewed test");
  const int n = 16;
  CFB cfb("cfb", CfbParams{n, CfbMapping::kSkewed});
  // The mapping itself: k = (x+y+z) mod n, (i,j) = (x,y), a bijection onto n modules of n^2.
  std::vector<int> used(size_t(n) * n * n, 0);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        int k, a;
        cfb.map(x, y, z, k, a);
        ASSERT_EQ(k, (x + y + z) % n);
        ASSERT_EQ(a, y * n + x);
        ++used[size_t(k) * n * n + size_t(a)];
        int xx, yy, zz;
        cfb.unmap(k, a, xx, yy, zz);
        ASSERT_EQ(xx * 10000 + yy * 100 + zz, x * 10000 + y * 100 + z);
        cfb.host_write(x, y, z, voxel_value(x, y, z));
      }
  for (int u : used) ASSERT_EQ(u, 1);
  const CfbRun run = run_cfb(cfb, n, false);
  check_beams(run, n);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(cfb.stats().beams[size_t(a)], uint64_t(n) * n);
    EXPECT_EQ(cfb.stats().conflicts[size_t(a)], 0u) << "axis " << a;
    EXPECT_EQ(cfb.stats().conflict_cycles[size_t(a)], 0u) << "axis " << a;
  }
  // One beam per clock: 3n^2 beams in about 3n^2 cycles.
  EXPECT_LE(run.cycles, uint64_t(3 * n * n + 8));
}

TEST(Cube3Cfb, NaiveMappingConflictsOnTwoAxesAndStillDeskews) {
  vrw::sc::claim_elaboration("CFB naive test");
  const int n = 8;
  CFB cfb("cfb", CfbParams{n, CfbMapping::kNaive});
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) cfb.host_write(x, y, z, voxel_value(x, y, z));
  const CfbRun run = run_cfb(cfb, n, true);  // with bus stalls too
  check_beams(run, n);
  const auto& s = cfb.stats();
  // Slice per module: a beam along x or y lies in one module (n-1 conflicts, n-1 extra cycles).
  EXPECT_EQ(s.conflicts[0], uint64_t(n) * n * (n - 1));
  EXPECT_EQ(s.conflicts[1], uint64_t(n) * n * (n - 1));
  EXPECT_EQ(s.conflicts[2], 0u);
  EXPECT_EQ(s.conflict_cycles[0], uint64_t(n) * n * (n - 1));
  EXPECT_EQ(s.conflict_cycles[2], 0u);
  EXPECT_GE(run.cycles, uint64_t(2 * n * n * n));  // the conflicts serialise the accesses
}

TEST(Cube3FastBus, ThroughputUtilisationAndCredit) {
  vrw::sc::claim_elaboration("Fast Bus test");
  const int n = 16, w = 3;  // a width that does not divide n: the last word of a beam is partial
  FastBusParams bp;
  bp.n = n, bp.width = w, bp.clock_mhz = 100;
  FastBus bus("bus", bp);
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), bv("bv"), br("br"), ov("ov");
  sc_signal<LaneVec<uint16_t>> beam("beam", LaneVec<uint16_t>(static_cast<size_t>(n))), data("data");
  sc_signal<BeamTag> tag("tag"), otag("otag");
  sc_signal<int> limit("limit"), pos("pos"), cnt("cnt");
  bus.clk(clk), bus.rst(rst), bus.beam_valid(bv), bus.beam_ready(br), bus.beam(beam), bus.beam_tag(tag);
  bus.wr_limit(limit), bus.bus_valid(ov), bus.bus_data(data), bus.bus_tag(otag), bus.bus_pos(pos), bus.bus_count(cnt);
  const int beams = 40;
  int sent = 0;
  bool pend = false;
  uint64_t cyc = 0, first_word = 0, last_word = 0;
  std::vector<std::vector<uint16_t>> got(static_cast<size_t>(beams), std::vector<uint16_t>(size_t(n), 0));
  std::vector<int> got_count(static_cast<size_t>(beams), 0);
  Clocked src("src", [&] {
    if (pend && bv.read() && br.read()) ++sent, pend = false;
    if (sent < beams) {
      LaneVec<uint16_t> b(static_cast<size_t>(n));
      for (int p = 0; p < n; ++p) b[size_t(p)] = uint16_t(sent * 100 + p);
      BeamTag t;
      t.prp = sent / 10;  // 10 beams per PRP
      t.row = sent;
      beam.write(b), tag.write(t);
      pend = true;
    }
    bv.write(pend);
  });
  Clocked snk("snk", [&] {
    ++cyc;
    limit.write(cyc < 200 ? 1 : 100);  // PRPs 2 and 3 wait for ray-buffer credit until cycle 200
    if (ov.read()) {
      if (!first_word) first_word = cyc;
      last_word = cyc;
      const int b = otag.read().row;
      for (int l = 0; l < cnt.read(); ++l) got[size_t(b)][size_t(pos.read() + l)] = data.read()[size_t(l)];
      got_count[size_t(b)] += cnt.read();
    }
  });
  src.clk(clk), snk.clk(clk);
  sc_start(4000, SC_NS);
  const int words = (n + w - 1) / w;
  EXPECT_EQ(bus.stats().beams, uint64_t(beams));
  EXPECT_EQ(bus.stats().busy_cycles, uint64_t(beams * words));
  EXPECT_EQ(bus.stats().voxels, uint64_t(beams * n));
  for (int b = 0; b < beams; ++b) {
    EXPECT_EQ(got_count[size_t(b)], n);
    for (int p = 0; p < n; ++p) ASSERT_EQ(got[size_t(b)][size_t(p)], uint16_t(b * 100 + p));
  }
  // PRPs 0 and 1 stream back to back (20 beams x 6 words); then the bus waits for credit.
  EXPECT_GT(bus.stats().credit_stalls, 0u);
  EXPECT_GE(last_word, 200u);
  // Every cycle from the first word to the last either carries a word or waits for credit.
  EXPECT_EQ(last_word - first_word + 1 - bus.stats().credit_stalls, uint64_t(beams * words));
}

TEST(Cube3RayBuffers, SkewedStorageConflictFreeBothWays) {
  vrw::sc::claim_elaboration("ray buffer test");
  const int n = 16, width = 2 * n + 3;
  RayBuffers rb("rb", RayBufferParams{n, width, 3});
  // Storage geometry: a row of n consecutive columns and a column of n rows each hit n distinct modules.
  for (int c0 = 0; c0 + n <= width; ++c0)
    for (int t = 0; t < n; ++t) {
      std::vector<int> seen(size_t(n), 0);
      for (int c = c0; c < c0 + n; ++c) ASSERT_EQ(seen[size_t(rb.module_of(c, t))]++, 0);
    }
  for (int c = 0; c < width; ++c) {
    std::vector<int> seen(size_t(n), 0);
    for (int t = 0; t < n; ++t) ASSERT_EQ(seen[size_t(rb.module_of(c, t))]++, 0);
  }
  RayBufferFrame f;
  f.first_prp = 0, f.last_prp = 3, f.width = width;
  f.tw.assign(size_t(n), 0);
  f.volume_rows = 4, f.volume_cols = n, f.slices = n;
  rb.configure(f);
  std::vector<int> shift(static_cast<size_t>(n));
  for (int t = 0; t < n; ++t) shift[size_t(t)] = 1 + (t * 7) % (n + 2);  // sheared templates
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), start("start"), bv("bv"), rv("rv"), done("done");
  sc_signal<LaneVec<uint16_t>> data("data", LaneVec<uint16_t>(4)), top("top"), bot("bot");
  sc_signal<BeamTag> tag("tag");
  sc_signal<int> pos("pos"), cnt("cnt"), limit("limit"), plane("plane"), col("col");
  rb.clk(clk), rb.rst(rst), rb.start(start), rb.bus_valid(bv), rb.bus_data(data), rb.bus_tag(tag), rb.bus_pos(pos);
  rb.bus_count(cnt), rb.wr_limit(limit), rb.rd_valid(rv), rb.rd_plane(plane), rb.rd_col(col), rb.rd_top(top);
  rb.rd_bottom(bot), rb.rd_done(done);
  // The perspective read ports (unused by this parallel frame).
  sc_signal<LaneVec<uint16_t>> top2("top2"), bot2("bot2");
  sc_signal<LaneVec<int32_t>> pfu("pfu"), pfw("pfw");
  rb.rd_top2(top2), rb.rd_bottom2(bot2), rb.rd_fu(pfu), rb.rd_fw(pfw);
  // The bus side: 4 PRPs x n beams, 4 voxels per word, respecting the credit.
  int prp = 0, row = 0, p0 = 0;
  uint64_t cyc = 0;
  auto value = [](int j, int t, int u) { return uint16_t(j * 4096 + t * 64 + u + 1); };
  std::vector<std::vector<uint16_t>> rays_top, rays_bot;
  std::vector<int> planes;
  Clocked drv("drv", [&] {
    ++cyc;
    start.write(cyc == 2);
    bool v = false;
    if (cyc > 3 && prp <= 3 && prp <= limit.read()) {
      LaneVec<uint16_t> d(4);
      for (int l = 0; l < 4; ++l) d[size_t(l)] = value(prp, row, p0 + l);
      BeamTag t;
      t.prp = prp, t.row = row, t.shift = shift[size_t(row)];
      data.write(d), tag.write(t), pos.write(p0), cnt.write(4);
      v = true;
      if ((p0 += 4) == n) p0 = 0, ++row;
      if (row == n) row = 0, ++prp;
    }
    bv.write(v);
    if (rv.read()) {
      rays_top.push_back(top.read().v);
      rays_bot.push_back(bot.read().v);
      planes.push_back(plane.read());
    }
    if (done.read()) sc_stop();
  });
  drv.clk(clk);
  sc_start(100, SC_US);
  ASSERT_EQ(rays_top.size(), size_t(3 * width));
  for (size_t r = 0; r < rays_top.size(); ++r) {
    const int j = planes[r], c = int(r % size_t(width));
    for (int t = 0; t < n; ++t) {
      const int u = c - shift[size_t(t)];
      const uint16_t want_top = u >= 0 && u < n ? value(j, t, u) : 0;
      const uint16_t want_bot = u >= 0 && u < n ? value(j + 1, t, u) : 0;
      ASSERT_EQ(rays_top[r][size_t(t)], want_top) << "plane " << j << " column " << c << " row " << t;
      ASSERT_EQ(rays_bot[r][size_t(t)], want_bot);
    }
  }
  EXPECT_EQ(rb.stats().write_conflicts, 0u);
  EXPECT_EQ(rb.stats().read_conflicts, 0u);
  EXPECT_EQ(rb.stats().rays_read, uint64_t(3 * width));
}

TEST(Cube3Trilin, MatchesGoldenInterpolation) {
  vrw::sc::claim_elaboration("TRILIN test");
  const int n = 16, V = 12, W = 6, cols = 20;
  TRILIN tri("tri", TrilinParams{n, V, W});
  TrilinFrame f;
  std::mt19937 rng(7);
  for (int t = 0; t < n; ++t) f.fu.push_back(int(rng() % (1u << W))), f.fw.push_back(int(rng() % (1u << W)));
  tri.configure(f);
  std::vector<std::vector<uint16_t>> top(cols, std::vector<uint16_t>(static_cast<size_t>(n))), bot = top;
  for (auto* m : {&top, &bot})
    for (auto& c : *m)
      for (auto& v : c) v = uint16_t(rng());
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), iv("iv"), ov("ov");
  sc_signal<int> ip("ip"), ic("ic"), op("op"), orr("or");
  sc_signal<LaneVec<uint16_t>> it("it", LaneVec<uint16_t>(static_cast<size_t>(n))),
      ib("ib", LaneVec<uint16_t>(static_cast<size_t>(n))), os("os");
  tri.clk(clk), tri.rst(rst), tri.in_valid(iv), tri.in_plane(ip), tri.in_col(ic), tri.in_top(it), tri.in_bottom(ib);
  sc_signal<LaneVec<uint16_t>> it2("it2"), ib2("ib2");  // perspective inputs, unused here
  sc_signal<LaneVec<int32_t>> ifu("ifu"), ifw("ifw");
  tri.in_top2(it2), tri.in_bottom2(ib2), tri.in_fu(ifu), tri.in_fw(ifw);
  tri.out_valid(ov), tri.out_plane(op), tri.out_ray(orr), tri.out_sample(os);
  int c = 0;
  std::vector<std::pair<int, std::vector<uint16_t>>> out;
  Clocked drv("drv", [&] {
    if (ov.read()) out.push_back({orr.read(), os.read().v});
    iv.write(c < cols);
    if (c < cols) {
      LaneVec<uint16_t> a(static_cast<size_t>(n)), b(static_cast<size_t>(n));
      a.v = top[size_t(c)], b.v = bot[size_t(c)];
      it.write(a), ib.write(b), ic.write(c), ip.write(5);
      ++c;
    }
  });
  drv.clk(clk);
  sc_start(1, SC_US);
  ASSERT_EQ(out.size(), size_t(cols - 1));  // ray c-1 from columns c-1 and c
  for (const auto& [ray, s] : out)
    for (int t = 0; t < n; ++t) {
      const int vs = 16 - V;
      const int64_t v00 = top[size_t(ray)][size_t(t)] >> vs, v10 = top[size_t(ray) + 1][size_t(t)] >> vs;
      const int64_t v01 = bot[size_t(ray)][size_t(t)] >> vs, v11 = bot[size_t(ray) + 1][size_t(t)] >> vs;
      const int64_t fu = f.fu[size_t(t)], fw = f.fw[size_t(t)];
      const int64_t want =
          vrw::trilin_lerp(vrw::trilin_lerp(v00, v10, fu, W), vrw::trilin_lerp(v01, v11, fu, W), fw, W);
      ASSERT_EQ(int64_t(s[size_t(t)]), want) << "ray " << ray << " lane " << t;
    }
}

namespace {
// Feeds random rays of leaves through an RPC and compares every pixel with the
// golden's sequential front-to-back evaluation; returns the pixels per clock.
void rpc_vs_sequential(RpcScheme scheme, vrw::Projection proj) {
  const int n = 32, AB = 16, Q = 12, rays = 300;
  RPC rpc("rpc", RpcParams{n, AB, Q});
  RpcFrame f;
  f.scheme = scheme;
  f.ert = std::llround(0.95 * (1 << AB));
  f.xray_scale = uint64_t(1) << 28;
  rpc.configure(f);
  const vrw::RpcFixed gold(proj, AB, Q, 0.95, f.xray_scale);
  std::mt19937 rng(11 + int(scheme));
  std::vector<std::vector<Leaf>> in(static_cast<size_t>(rays), std::vector<Leaf>(static_cast<size_t>(n)));
  for (auto& ray : in)
    for (auto& l : ray) {
      l.valid = rng() % 8 != 0;
      l.tau = rng() % 3 == 0 ? 0 : int32_t(rng() % 6000);
      for (auto& c : l.c) c = int32_t(rng() % ((1 << AB) + 1));
      l.value = uint16_t(rng());
      l.opaque = rng() % 5 == 0;
    }
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), iv("iv"), ov("ov");
  sc_signal<int> ip("ip"), ir("ir"), op("op"), orr("or");
  sc_signal<LaneVec<Leaf>> il("il", LaneVec<Leaf>(static_cast<size_t>(n)));
  sc_signal<LaneVec<int32_t>> px("px");
  rpc.clk(clk), rpc.rst(rst), rpc.in_valid(iv), rpc.in_plane(ip), rpc.in_ray(ir), rpc.in_leaf(il);
  sc_signal<int64_t> ilen("ilen");  // perspective LEN, unused here
  rpc.in_len(ilen);
  rpc.px_valid(ov), rpc.px_plane(op), rpc.px_ray(orr), rpc.px_rgba(px);
  int next = 0;
  uint64_t cyc = 0, first_in = 0, first_out = 0, last_out = 0;
  std::vector<std::vector<int32_t>> got(static_cast<size_t>(rays));
  Clocked drv("drv", [&] {
    ++cyc;
    if (ov.read()) {
      if (!first_out) first_out = cyc;
      last_out = cyc;
      got[size_t(orr.read())] = px.read().v;
    }
    iv.write(next < rays);
    if (next < rays) {
      if (!first_in) first_in = cyc;
      LaneVec<Leaf> l(static_cast<size_t>(n));
      l.v = in[size_t(next)];
      il.write(l), ir.write(next), ip.write(0);
      ++next;
    }
  });
  drv.clk(clk);
  sc_start(10, SC_US);
  EXPECT_EQ(rpc.stats().pixels, uint64_t(rays));
  EXPECT_EQ(rpc.vcus(), n - 1);
  // A pipeline register per level: latency() clocks from sampling the leaves to driving the
  // pixel, plus the stimulus' own output register and the monitor's sampling edge.
  EXPECT_EQ(first_out - first_in, uint64_t(rpc.latency()) + 2);
  EXPECT_EQ(last_out - first_out + 1, uint64_t(rays));  // one pixel per clock
  vrw::RpcScratch scratch;
  for (int r = 0; r < rays; ++r) {
    std::vector<vrw::RpcLeaf> gl(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      const Leaf& l = in[size_t(r)][size_t(k)];
      gl[size_t(k)].valid = l.valid, gl[size_t(k)].tau = l.tau, gl[size_t(k)].value = l.value;
      gl[size_t(k)].opaque = l.opaque;
      for (int q = 0; q < 3; ++q) gl[size_t(k)].c[q] = l.c[q];
    }
    const vrw::RpcPixel seq = vrw::rpc_sequential_fixed(gold, gl.data(), n);
    ASSERT_EQ(got[size_t(r)].size(), 4u);
    for (int q = 0; q < 4; ++q)
      ASSERT_EQ(int64_t(got[size_t(r)][size_t(q)]), seq.rgba[q]) << "ray " << r << " channel " << q;
  }
}
}  // namespace

TEST(Cube3Rpc, CompositeTreeEqualsSequentialOnePixelPerClock) {
  vrw::sc::claim_elaboration("RPC composite test");
  rpc_vs_sequential(RpcScheme::kComposite, vrw::Projection::kComposite);
}
TEST(Cube3Rpc, MipTreeEqualsSequential) {
  vrw::sc::claim_elaboration("RPC MIP test");
  rpc_vs_sequential(RpcScheme::kMip, vrw::Projection::kMip);
}
TEST(Cube3Rpc, FirstOpaqueTreeEqualsSequential) {
  vrw::sc::claim_elaboration("RPC first-opaque test");
  rpc_vs_sequential(RpcScheme::kFirstOpaque, vrw::Projection::kFirstOpaque);
}
TEST(Cube3Rpc, LastOpaqueTreeEqualsSequential) {
  vrw::sc::claim_elaboration("RPC last-opaque test");
  rpc_vs_sequential(RpcScheme::kLastOpaque, vrw::Projection::kLastOpaque);
}
TEST(Cube3Rpc, WeightedSumTreeEqualsSequential) {
  vrw::sc::claim_elaboration("RPC weighted-sum test");
  rpc_vs_sequential(RpcScheme::kWeightedSum, vrw::Projection::kWeightedSum);
}

TEST(Cube3Params, InvalidParametersAreRejectedAtConstruction) {
  vrw::sc::claim_elaboration("Cube-3 parameter test");
  EXPECT_THROW(CFB("cfb_n12", CfbParams{12, CfbMapping::kSkewed}), vrw::Error);  // not a power of two
  EXPECT_THROW(CFB("cfb_n1024", CfbParams{1024, CfbMapping::kSkewed}), vrw::Error);
  FastBusParams bp;
  bp.n = 16, bp.width = 0;
  EXPECT_THROW(FastBus("bus_w0", bp), vrw::Error);  // width 0
  bp.width = 17;
  EXPECT_THROW(FastBus("bus_w17", bp), vrw::Error);  // wider than a beam
  bp.width = 4, bp.clock_mhz = 0;
  EXPECT_THROW(FastBus("bus_clk0", bp), vrw::Error);
  EXPECT_THROW(RayBuffers("rb_1slot", RayBufferParams{16, 35, 1}), vrw::Error);
  EXPECT_THROW(RPC("rpc_n12", RpcParams{12, 16, 12}), vrw::Error);
  EXPECT_THROW(cfb_mapping_from_string("diagonal"), vrw::Error);
  try {
    FastBusParams b;
    b.n = 16, b.width = 0;
    FastBus bad("bus_msg", b);
    FAIL() << "no error";
  } catch (const vrw::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bus width 0"), std::string::npos) << e.what();
    EXPECT_EQ(e.code(), vrw::kExitUsage);
  }
}
