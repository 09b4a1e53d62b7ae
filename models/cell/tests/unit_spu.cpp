// The SPU cost layer on hand-written kernels with known instruction counts and schedules:
// dependent chains pay the latency, independent even/odd pairs dual-issue, an unhinted taken
// branch pays the mispredict, and the emulated 64-bit product is its counted sequence.
#include <gtest/gtest.h>

#include <cfenv>
#include <cstring>
#include <random>

#include "models/cell/tlm/core.h"
#include "reference/error.h"

using namespace vrw::cellbe;

TEST(CellSpu, DependentChainPaysTheLatency) {
  Core c(spu_core());
  Ops o(c);
  F4 x = splat<float, 4>(1.0f);
  const F4 one = splat<float, 4>(1.0f);
  for (int i = 0; i < 10; ++i) x = o.fa(x, one);
  EXPECT_EQ(x.v[0], 11.0f);
  EXPECT_EQ(c.stats().instructions, 10u);
  // Issue at cycle 1, 7, 13, ... (each waits 6 cycles for the previous result): ready at 61.
  EXPECT_EQ(x.t, 1u + 10u * 6u);
}

TEST(CellSpu, IndependentEvenAndOddDualIssue) {
  Core c(spu_core());
  Ops o(c);
  const F4 a = splat<float, 4>(2.0f);
  I4 s = splat<int64_t, 4>(0);
  // A hand-written kernel: 8 independent multiplies (even pipe) interleaved with 8
  // independent shuffles (odd pipe): 16 instructions in 8 cycles.
  F4 r[8];
  for (int i = 0; i < 8; ++i) {
    r[i] = o.fm(a, a);
    s = o.shuffle(splat<int64_t, 4>(i));
  }
  EXPECT_EQ(c.stats().instructions, 16u);
  EXPECT_EQ(c.stats().even, 8u);
  EXPECT_EQ(c.stats().odd, 8u);
  EXPECT_EQ(c.stats().dual_issued, 8u);
  EXPECT_EQ(c.cycle(), 8u);  // cycles 1..8
  EXPECT_EQ(r[7].v[0], 4.0f);
  // Without dual issue the same kernel takes 16 cycles.
  CoreParams single = spu_core();
  single.dual_issue = false;
  Core c1(single);
  Ops o1(c1);
  for (int i = 0; i < 8; ++i) {
    o1.fm(a, a);
    o1.shuffle(splat<int64_t, 4>(i));
  }
  EXPECT_EQ(c1.cycle(), 16u);
}

TEST(CellSpu, UnhintedTakenBranchCostsTheMispredict) {
  Core c(spu_core());
  c.branch(false, false, 1, 0);  // not taken, predicted not taken: free
  const uint64_t t0 = c.cycle();
  c.branch(true, false, 2, 0);  // taken, not hinted: 18 cycles
  EXPECT_EQ(c.cycle() - t0, 1u + 18u);
  c.branch(true, true, 3, 0);  // taken and hinted: free
  EXPECT_EQ(c.stats().branches, 3u);
  EXPECT_EQ(c.stats().branch_misses, 1u);
  EXPECT_EQ(c.stats().branch_miss_cycles, 18u);
  // The PPE predicts dynamically: a branch that is always taken stops missing.
  Core p(ppe_core());
  for (int i = 0; i < 10; ++i) p.branch(true, false, 9, 0);
  EXPECT_LE(p.stats().branch_misses, 2u);
}

TEST(CellSpu, SixtyFourBitProductIsAnEmulatedSequence) {
  Core c(spu_core());
  Ops o(c);
  const I4 a = splat<int64_t, 4>(1 << 29), b = splat<int64_t, 4>(-(1 << 30));
  const I4 r = o.imul64(a, b);
  EXPECT_EQ(r.v[0], -(int64_t(1) << 59));
  EXPECT_EQ(c.stats().instructions, 9u);  // 4 partial products + 5 to add them with carries
  CoreParams pp = ppe_core();
  pp.ops_per_instruction = 1;
  Core p(pp);
  Ops op(p);
  op.imul64(a, b);
  EXPECT_EQ(p.stats().instructions, 1u);  // mulld on the PPE
  // The calibrated PPE baseline issues ops_per_instruction instructions per operation.
  Core p11(ppe_core());
  Ops o11(p11);
  for (int i = 0; i < 10; ++i) o11.imul64(a, b);
  EXPECT_EQ(p11.stats().instructions, uint64_t(10 * ppe_core().ops_per_instruction));
}

TEST(CellSpu, ValuesAreRoundedLikeTheGoldenFloatPath) {
  // fm then fa rounds twice (as the golden's a * b + c in float), never fused.
  Core c(spu_core());
  Ops o(c);
  const float a = 1.0f + 1.0f / 4096, b = 1.0f - 1.0f / 4096, cc = -1.0f;
  const F1 r = o.fa(o.fm(F1{{a}, 0}, F1{{b}, 0}), F1{{cc}, 0});
  volatile float prod = a * b;
  EXPECT_EQ(r.v[0], prod + cc);
}

TEST(CellSpu, InvalidCoreParametersAreOneLine) {
  CoreParams p = spu_core();
  p.fp = 0;
  try {
    p.validate("cell.SPU");
    FAIL();
  } catch (const vrw::Error& e) {
    EXPECT_EQ(std::string(e.what()), "cell.SPU: fp latency 0 must be between 1 and 100");
  }
}

// ---- the SPU's single-precision arithmetic (FloatMode::kSpe) ------------------------------

namespace {
// The host's own round-toward-zero (SSE honours the rounding mode; volatile keeps the
// operations between the mode switches): an independent reference for spu_float.
float hw_rtz(int op, float a, float b, float c) {
  volatile float va = a, vb = b, vc = c;
  std::fesetround(FE_TOWARDZERO);
  float r;
  switch (op) {
    case 0:
      r = va + vb;
      break;
    case 1:
      r = va - vb;
      break;
    case 2:
      r = va * vb;
      break;
    case 3:
      r = std::fmaf(va, vb, vc);
      break;
    case 4:
      r = std::fmaf(-va, vb, vc);
      break;
    default:
      r = va / vb;
      break;
  }
  volatile float vr = r;
  std::fesetround(FE_TONEAREST);
  return vr;
}
uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
}  // namespace

TEST(CellSpuFloat, TruncatesTowardZero) {
  EXPECT_EQ(bits(spu_float::div(1.0f, 3.0f)), 0x3eaaaaaau);  // round to nearest gives ...ab
  EXPECT_EQ(bits(1.0f / 3.0f), 0x3eaaaaabu);
  EXPECT_EQ(bits(spu_float::div(-1.0f, 3.0f)), 0xbeaaaaaau);  // toward zero, not down
  // 1 - 2^-30: the exact result is just below 1, so it truncates to the float below 1.
  EXPECT_EQ(spu_float::sub(1.0f, std::ldexp(1.0f, -30)), std::nextafter(1.0f, 0.0f));
  EXPECT_EQ(spu_float::add(-1.0f, std::ldexp(1.0f, -30)), -std::nextafter(1.0f, 0.0f));
  // fma does not round the product: (1 + 2^-12)^2 - 1 keeps the 2^-24 term.
  const float a = 1.0f + std::ldexp(1.0f, -12);
  EXPECT_EQ(spu_float::madd(a, a, -1.0f), std::ldexp(1.0f, -11) + std::ldexp(1.0f, -24));
  EXPECT_EQ(spu_float::add(spu_float::mul(a, a), -1.0f), std::ldexp(1.0f, -11));   // two roundings lose it
  EXPECT_EQ(spu_float::mul(std::ldexp(1.0f, -100), std::ldexp(1.0f, -30)), 0.0f);  // denormal: flushed
}

TEST(CellSpuFloat, AgreesWithTheHostsRoundTowardZero) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> ex(-40, 40), sign(0, 1);
  auto draw = [&] { return (sign(rng) ? -1.0f : 1.0f) * std::ldexp(mant(rng), ex(rng)); };
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const float a = draw(), b = draw(), c = i % 3 ? draw() : -a * b * (1 + std::ldexp(1.0f, -20));  // cancellation
    const float got[6] = {spu_float::add(a, b),     spu_float::sub(a, b),      spu_float::mul(a, b),
                          spu_float::madd(a, b, c), spu_float::nmsub(a, b, c), spu_float::div(a, b)};
    for (int op = 0; op < 6; ++op) {
      const float want = hw_rtz(op, a, b, c);
      if (std::fabs(want) < FLT_MIN) continue;  // the host keeps denormals, the SPU flushes them
      ASSERT_EQ(bits(got[op]), bits(want)) << "op " << op << " a " << a << " b " << b << " c " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(CellSpuFloat, FusedOpsAreOneInstructionInSpeModeAndTwoInIeee) {
  CoreParams ps = spu_core();
  ps.float_mode = FloatMode::kSpe;
  Core cs(ps), ci(spu_core());
  Ops os(cs), oi(ci);
  const F4 a = splat<float, 4>(3.0f), b = splat<float, 4>(1.0f / 3.0f), c = splat<float, 4>(-1.0f);
  const F4 rs = os.madd(a, b, c), ri = oi.madd(a, b, c);
  EXPECT_EQ(cs.stats().instructions, 1u);
  EXPECT_EQ(ci.stats().instructions, 2u);
  EXPECT_EQ(rs.t, 1u + 6u);       // one fp latency
  EXPECT_EQ(ri.t, 1u + 6u + 6u);  // fm, then the dependent fa
  // 3 * 0.33333334f - 1: the fused result keeps the product's low bits, the IEEE one rounds them away.
  EXPECT_EQ(rs.v[0], spu_float::madd(3.0f, 1.0f / 3.0f, -1.0f));
  EXPECT_EQ(ri.v[0], 3.0f * (1.0f / 3.0f) - 1.0f);
  EXPECT_NE(rs.v[0], ri.v[0]);
}
