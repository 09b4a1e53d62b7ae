// Block tests of the pin-level VOGUE unit, each block driven at its ports by a clocked
// stimulus: the ASQ's points against the golden's sample positions (stage 1-2), VoluMem's
// parity banks conflict-free for every access of every cell (and the naive mapping's
// conflicts), REX's gradients exact on linear fields in all three modes with its rate per mode,
// and invalid parameters. One elaboration per TEST (ctest runs each in its own process).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "models/vogue/rtl_models/asq.h"
#include "models/vogue/rtl_models/rex.h"
#include "models/vogue/rtl_models/timing.h"
#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/rtl_models/volumem.h"
#include "models/vogue/testbench/host_setup.h"
#include "reference/generators.h"
#include "reference/image_order_fixed.h"
#include "tests/common/sc_test_kit.h"

using namespace sc_core;
using namespace vrw;
using namespace vrw::rtl::vogue;
using vrw::test::Clocked;
using vrw::test::ScTest;

// The kit's fixture (claims the process's one elaboration) under this model's name.
class VogueBlocks : public ScTest {};

namespace {

RenderParams small_view(GradientMode m) {
  RenderParams p;
  p.view.azimuth = 30, p.view.elevation = 20;
  p.view.width = p.view.height = 8;
  p.tf = TransferFunction::preset("ml");
  p.gradient = m;
  p.bit_accurate = true;
  return p;
}

}  // namespace

TEST_F(VogueBlocks, AsqPointsAreTheGoldenSamplePositions) {
  const Volume vol = make_marschner_lobb(16);
  const RenderParams p = small_view(GradientMode::kCentral4);
  const auto setup = bench::vogue::make_vogue_setup(vol, p);
  ASSERT_FALSE(setup.rays.empty());
  AsqParams ap;
  ap.windows = 2;
  ASQ asq("asq", ap);
  asq.configure(4, setup.rays);
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), start("start"), valid("valid"), ready("ready"), win_free("win_free"), term("term"),
      done("done");
  sc_signal<AccessReq> req("req");
  sc_signal<int> term_ray("term_ray");
  sc_signal<uint64_t> points("points");
  asq.clk(clk), asq.rst(rst), asq.start(start), asq.req_valid(valid), asq.req_ready(ready), asq.req(req);
  asq.win_free(win_free), asq.term_valid(term), asq.term_ray(term_ray), asq.done(done), asq.points_issued(points);
  std::vector<AccessReq> got;
  uint64_t cyc = 0;
  Clocked drv("drv", [&] {
    ++cyc;
    start.write(cyc == 2);
    // A consumer that is ready two clocks out of three and frees a window per point it takes.
    bool freed = false;
    if (valid.read() && ready.read()) {
      got.push_back(req.read());
      freed = req.read().access == 3;
    }
    win_free.write(freed);
    ready.write(cyc % 3 != 0);
    if (cyc > 10 && done.read()) sc_stop();
  });
  drv.clk(clk);
  sc_start(sc_time(10.0 * double(setup.samples * 8 + 1000), SC_NS));
  ASSERT_EQ(got.size(), size_t(setup.samples) * 4);
  // The golden's stage 1-2 for the same rays: P_k = P0 + k*DP, base = P >> F, w = frac >> (F - W).
  const FrameSetup fs(vol, p);
  const FixedFrame ff(vol, p, fs);
  const int F = p.fixed.pos_frac_bits, W = p.fixed.weight_bits;
  size_t i = 0;
  int ray = 0;
  for (int y = 0; y < p.view.height; ++y)
    for (int x = 0; x < p.view.width; ++x) {
      const FixedRay fr = make_fixed_ray(ff, fs, setup_ray(vol, fs.camera.ray(x, y), fs.step_world));
      if (fr.count == 0) continue;
      for (int k = 0; k < fr.count; ++k)
        for (int a = 0; a < 4; ++a, ++i) {
          const AccessReq& r = got[i];
          ASSERT_EQ(r.tag.ray, ray);
          ASSERT_EQ(r.tag.pixel, y * p.view.width + x);
          ASSERT_EQ(r.tag.k, k);
          ASSERT_EQ(r.access, a);
          ASSERT_EQ(r.tag.last, k == fr.count - 1);
          for (int ax = 0; ax < 3; ++ax) {
            const int64_t P = fr.p0[ax] + int64_t(k) * fr.dp[ax];
            ASSERT_EQ(r.tag.P[ax], P) << "ray " << ray << " point " << k << " axis " << ax;
            ASSERT_EQ(r.tag.w[ax], int32_t((P & ((int64_t(1) << F) - 1)) >> (F - W)));
          }
          for (int n = 0; n < 8; ++n) {
            int d[3];
            access_offset(a, n, d);
            ASSERT_EQ(r.x[n], int(r.tag.P[0] >> F) + d[0]);
            ASSERT_EQ(r.y[n], int(r.tag.P[1] >> F) + d[1]);
            ASSERT_EQ(r.z[n], int(r.tag.P[2] >> F) + d[2]);
          }
        }
      ++ray;
    }
  EXPECT_EQ(asq.stats().points, uint64_t(setup.samples));
  EXPECT_GT(asq.stats().memory_stall_cycles, 0u);  // the consumer's idle clocks were seen
}

TEST(VogueVoluMem, EveryAccessOfEveryCellHitsEightBanks) {
  // The mapping alone, for every base of a 9 x 8 x 7 volume and every access of the 7-access mode.
  VoluMemParams p;
  p.dims = {9, 8, 7};
  for (int z = -1; z < 7; ++z)
    for (int y = -1; y < 8; ++y)
      for (int x = -1; x < 9; ++x)
        for (int a = 0; a < 7; ++a) {
          int used = 0;
          for (int n = 0; n < 8; ++n) {
            int d[3];
            access_offset(a, n, d);
            int b;
            size_t w;
            volumem_map(p, x + 1 + d[0], y + 1 + d[1], z + 1 + d[2], b, w);  // +1: no negative coordinates
            used |= 1 << b;
          }
          ASSERT_EQ(used, 0xff) << "access " << a << " of cell " << x << "," << y << "," << z;
        }
}

namespace {

// Drives `reqs` into a VoluMem as fast as it accepts them; returns the octets and the clocks.
struct MemRun {
  std::vector<Octet> out;
  uint64_t cycles = 0;
};
MemRun run_volumem(VoluMem& mem, const std::vector<AccessReq>& reqs) {
  MemRun run;
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), valid("valid"), ready("ready"), ov("ov");
  sc_signal<AccessReq> req("req");
  sc_signal<Octet> oct("oct");
  mem.clk(clk), mem.rst(rst), mem.req_valid(valid), mem.req_ready(ready), mem.req(req), mem.out_valid(ov), mem.out(oct);
  size_t next = 0;
  Clocked drv("drv", [&] {
    ++run.cycles;
    if (valid.read() && ready.read()) ++next;
    if (ov.read()) run.out.push_back(oct.read());
    valid.write(next < reqs.size());
    if (next < reqs.size()) req.write(reqs[next]);
    if (run.out.size() == reqs.size()) sc_stop();
  });
  drv.clk(clk);
  sc_start(sc_time(10.0 * double(reqs.size() * 40 + 100), SC_NS));
  return run;
}

uint16_t pattern(int x, int y, int z) { return uint16_t((x * 131 + y * 7919 + z * 104729 + 17) & 0xffff); }

std::vector<AccessReq> all_accesses(const std::array<int, 3>& d) {
  std::vector<AccessReq> reqs;
  for (int z = -1; z < d[2]; ++z)
    for (int y = -1; y < d[1]; ++y)
      for (int x = -1; x < d[0]; ++x)
        for (int a = 0; a < 7; ++a) {
          AccessReq r;
          r.access = a;
          r.tag.k = int(reqs.size());
          for (int n = 0; n < 8; ++n) {
            int o[3];
            access_offset(a, n, o);
            r.x[n] = x + o[0], r.y[n] = y + o[1], r.z[n] = z + o[2];
          }
          reqs.push_back(r);
        }
  return reqs;
}

void load(VoluMem& m) {
  const auto& d = m.params().dims;
  for (int z = 0; z < d[2]; ++z)
    for (int y = 0; y < d[1]; ++y)
      for (int x = 0; x < d[0]; ++x) m.host_write(x, y, z, pattern(x, y, z));
}

}  // namespace

TEST_F(VogueBlocks, VoluMemParityBanksServeOneAccessPerClockWithoutConflicts) {
  VoluMemParams p;
  p.dims = {8, 8, 8};
  VoluMem mem("mem", p);
  load(mem);
  const auto reqs = all_accesses(p.dims);
  const MemRun run = run_volumem(mem, reqs);
  ASSERT_EQ(run.out.size(), reqs.size());
  for (size_t i = 0; i < reqs.size(); ++i) {
    ASSERT_EQ(run.out[i].tag.k, int(i)) << "in order";
    for (int n = 0; n < 8; ++n) {
      const int x = reqs[i].x[n], y = reqs[i].y[n], z = reqs[i].z[n];
      const bool in = x >= 0 && y >= 0 && z >= 0 && x < 8 && y < 8 && z < 8;
      ASSERT_EQ(run.out[i].v[n], in ? pattern(x, y, z) : 0) << "access " << i << " lane " << n;
    }
  }
  EXPECT_EQ(mem.stats().total_conflicts(), 0u);
  EXPECT_EQ(mem.stats().conflict_cycles, 0u);
  EXPECT_LE(run.cycles, reqs.size() + 4) << "one access per clock";
}

TEST_F(VogueBlocks, VoluMemNaiveMappingConflictsAndBankCycleSlowsAccesses) {
  VoluMemParams p;
  p.dims = {8, 8, 8};
  p.mapping = BankMapping::kNaive;
  p.bank_cycle = 2;
  VoluMem mem("mem", p);
  load(mem);
  const auto reqs = all_accesses(p.dims);
  const MemRun run = run_volumem(mem, reqs);
  ASSERT_EQ(run.out.size(), reqs.size());
  for (size_t i = 0; i < reqs.size(); i += 97)
    for (int n = 0; n < 8; ++n) {
      const int x = reqs[i].x[n], y = reqs[i].y[n], z = reqs[i].z[n];
      const bool in = x >= 0 && y >= 0 && z >= 0 && x < 8 && y < 8 && z < 8;
      ASSERT_EQ(run.out[i].v[n], in ? pattern(x, y, z) : 0);
    }
  EXPECT_GT(mem.stats().total_conflicts(), reqs.size());  // nx = 8: four corners of a cell share a bank
  EXPECT_GT(run.cycles, 2 * reqs.size()) << "naive and a two-clock bank cycle: more than two clocks per access";
  EXPECT_EQ(mem.stats().busy_cycles, 2 * (mem.stats().accesses + mem.stats().conflict_cycles / 2));
}

namespace {

// A linear field V = 1000 + 37x + 11y + 5z: every mode's gradient is exactly (74, 22, 10) in
// the golden's 2x-derivative units (fast: face differences; central4: V(+1)-V(-1); stencil7:
// 6*(V(+1)-V(-1)) then /6 by 10923/65536).
void rex_linear(GradientMode mode) {
  RexParams rp;  // voxel_bits 16, grad_bits 18: no width shift
  REX rex("rex", rp);
  RexFrame f;
  f.gradient = mode;
  rex.configure(f);
  const int acc = gradient_accesses(mode);
  sc_clock clk("clk", 10, SC_NS);
  sc_signal<bool> rst("rst"), iv("iv"), wf("wf"), ov("ov");
  sc_signal<Octet> in("in");
  sc_signal<RexSample> out("out");
  rex.clk(clk), rex.rst(rst), rex.in_valid(iv), rex.in(in), rex.win_free(wf), rex.out_valid(ov), rex.out(out);
  std::mt19937 rng(7);
  std::vector<Octet> octs;
  const int points = 40;
  for (int k = 0; k < points; ++k) {
    const int bx = 2 + int(rng() % 5), by = 2 + int(rng() % 5), bz = 2 + int(rng() % 5);
    SampleTag t;
    t.k = k;
    for (int a = 0; a < 3; ++a) t.w[a] = int32_t(rng() % 256);
    for (int a = 0; a < acc; ++a) {
      Octet o;
      o.access = a, o.tag = t;
      for (int n = 0; n < 8; ++n) {
        int d[3];
        access_offset(a, n, d);
        o.v[n] = uint16_t(1000 + 37 * (bx + d[0]) + 11 * (by + d[1]) + 5 * (bz + d[2]));
      }
      octs.push_back(o);
    }
  }
  // Feed one octet per clock while windows are free (a credit counter, as the ASQ keeps).
  size_t next = 0;
  int credits = rp.windows, a = 0;
  std::vector<RexSample> got;
  std::vector<uint64_t> when;
  uint64_t cyc = 0;
  Clocked drv("drv", [&] {
    ++cyc;
    if (wf.read()) ++credits;
    if (ov.read()) got.push_back(out.read()), when.push_back(cyc);
    bool v = false;
    if (next < octs.size() && (a > 0 || credits > 0)) {
      if (a == 0) --credits;
      in.write(octs[next++]);
      v = true;
      a = (a + 1) % acc;
    }
    iv.write(v);
    if (got.size() == size_t(points)) sc_stop();
  });
  drv.clk(clk);
  sc_start(sc_time(10.0 * (points * 20 + 100), SC_NS));
  ASSERT_EQ(got.size(), size_t(points));
  const int64_t mag = int64_t(bit_serial_sqrt(74 * 74 + 22 * 22 + 10 * 10));
  for (int k = 0; k < points; ++k) {
    EXPECT_EQ(got[size_t(k)].tag.k, k);
    EXPECT_EQ(got[size_t(k)].g[0], 74) << to_string(mode);
    EXPECT_EQ(got[size_t(k)].g[1], 22) << to_string(mode);
    EXPECT_EQ(got[size_t(k)].g[2], 10) << to_string(mode);
    EXPECT_EQ(got[size_t(k)].mag, mag);
  }
  // Rate: a point per `accesses` clocks (memory side), 8 in the stencil unit for stencil7.
  const uint64_t spacing = when.back() - when[when.size() - 2];
  EXPECT_EQ(spacing, uint64_t(std::max(acc, rex.occupancy()))) << to_string(mode);
  EXPECT_EQ(rex.occupancy(), mode == GradientMode::kStencil7 ? 8 : 1);
}

}  // namespace

TEST_F(VogueBlocks, RexFastGradientExactOnLinearField) { rex_linear(GradientMode::kFast); }
TEST_F(VogueBlocks, RexCentral4GradientExactOnLinearField) { rex_linear(GradientMode::kCentral4); }
TEST_F(VogueBlocks, RexStencil7GradientExactOnLinearFieldAndEightClocksPerPoint) {
  rex_linear(GradientMode::kStencil7);
}

// rex_reconstruct takes |G| from floor_sqrt; the hardware's algorithm is the bit-serial root.
TEST(VogueRex, SquareRootsAgree) {
  for (uint64_t x = 0; x < (1u << 18); ++x) ASSERT_EQ(floor_sqrt(x), bit_serial_sqrt(x)) << x;
  std::mt19937_64 rng(9);
  for (int i = 0; i < 20000; ++i) {
    const uint64_t k = rng() >> (32 + i % 32);  // roots of every size up to 2^32 - 1
    for (uint64_t x : {k * k - 1, k * k, k * k + 1, k * k + 2 * k, rng() >> (i % 64)})
      ASSERT_EQ(floor_sqrt(x), bit_serial_sqrt(x)) << x;
  }
  EXPECT_EQ(floor_sqrt(~uint64_t(0)), 0xffffffffu);
  EXPECT_EQ(bit_serial_sqrt(~uint64_t(0)), 0xffffffffu);
}

TEST(VogueParams, InvalidParametersAreOneLineNamingBlockAndValue) {
  auto one_line = [](const std::function<void()>& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), kExitUsage);
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  };
  one_line(
      [] {
        VoluMemParams p;
        p.bank_cycle = 0;
        p.validate("vogue.VoluMem");
      },
      "vogue.VoluMem: bank cycle 0");
  one_line(
      [] {
        VoluMemParams p;
        p.dims = {512, 512, 512};
        p.capacity_bytes = uint64_t(128) << 20;
        p.validate("vogue.VoluMem");
      },
      "more than the capacity 134217728 bytes");
  one_line(
      [] {
        RexParams p;
        p.windows = 0;
        p.validate("vogue.REX");
      },
      "vogue.REX: window FIFO depth 0");
  one_line(
      [] {
        VogueParams p;
        p.colossus_units = 5;
        p.validate("vogue");
      },
      "vogue: COLOSSUS units 5");
  one_line([] { bank_mapping_from_string("skewed"); }, "mapping 'skewed'");
  // The paper's 256 MB hold 512^3 16-bit voxels exactly.
  VoluMemParams p;
  p.dims = {512, 512, 512};
  EXPECT_NO_THROW(p.validate("vogue.VoluMem"));
}
