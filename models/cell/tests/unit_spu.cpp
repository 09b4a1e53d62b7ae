// The SPU cost layer on hand-written kernels with known instruction counts and schedules:
// dependent chains pay the latency, independent even/odd pairs dual-issue, an unhinted taken
// branch pays the mispredict, and the emulated 64-bit product is its counted sequence.
#include <gtest/gtest.h>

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
