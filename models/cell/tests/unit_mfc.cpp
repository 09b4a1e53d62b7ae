// The MFC's rules on hand-written SPE programs: transfer size and alignment (violations are
// errors), the 16-entry command queue (a full queue stalls the SPU), tag groups and tag waits,
// the local-store budget (overflow names what did not fit) and the DMA hazard detector.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>

#include "models/cell/testbench/software.h"
#include "models/cell/tlm/cell.h"
#include "reference/error.h"
#include "testbench/common/simulation.h"

using namespace vrw::cellbe;

namespace {

struct Rig {
  vrw::sc::Simulation sim{"cell MFC test"};
  CellParams p;
  std::unique_ptr<CellMachine> m;
  uint64_t buf = 0;
  explicit Rig(const std::function<void(Spe&, uint64_t)>& prog, bool fatal = true) {
    p.spes = 1;
    m = std::make_unique<CellMachine>("cell", p);
    buf = m->bus().allocate("test buffer", 1 << 20, "test data");
    for (uint32_t i = 0; i < (1u << 20); ++i) m->bus().memory()[buf + i] = uint8_t(i * 7 + 3);
    m->spe(0).set_hazards_fatal(fatal);
    const uint64_t b = buf;
    m->spe(0).set_program([prog, b](Spe& s) { prog(s, b); });
  }
  void run() { sim.run(); }
};

std::string error_of(const std::function<void(Spe&, uint64_t)>& prog) {
  try {
    Rig r(prog);
    r.run();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CellMfc, SizeRules) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 64);
    s.mfc_get(lsa, ea, 20, 0);
  });
  EXPECT_NE(e.find("cell.SPE0 mfc_get: size 20 bytes is not 1, 2, 4, 8 or a multiple of 16 up to 16384"),
            std::string::npos)
      << e;
}

TEST(CellMfc, SizeRulesSixteenKbMaximum) {
  const std::string big = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 32768);
    s.mfc_get(lsa, ea, 32768, 0);
  });
  EXPECT_NE(big.find("size 32768 bytes"), std::string::npos) << big;
}

TEST(CellMfc, AlignmentRules) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 64);
    s.mfc_get(lsa, ea + 8, 32, 0);
  });
  EXPECT_NE(e.find("are not 16-byte aligned"), std::string::npos) << e;
}

TEST(CellMfc, AlignmentRulesSmallTransfers) {
  const std::string e2 = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 64);
    s.mfc_put(lsa + 4, ea + 4, 4, 0);  // 4 bytes naturally aligned, same low bits: legal
    s.tag_wait(1);
    s.mfc_put(lsa + 2, ea + 6, 4, 0);  // 4 bytes on a 2-byte boundary: illegal
  });
  EXPECT_NE(e2.find("cell.SPE0 mfc_put"), std::string::npos) << e2;
  EXPECT_NE(e2.find("4-byte aligned"), std::string::npos) << e2;
}

TEST(CellMfc, TagGroupRange) {
  const std::string tag = error_of([](Spe& s, uint64_t ea) { s.mfc_get(s.ls().allocate("b", 16), ea, 16, 32); });
  EXPECT_NE(tag.find("tag 32 is not a tag group 0..31"), std::string::npos) << tag;
}

TEST(CellMfc, QueueFullStallsAndTagWaitDeliversTheData) {
  uint64_t before_wait = 0, after_wait = 0;
  bool data_ok = true;
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 20 * 128);
    for (int i = 0; i < 20; ++i) s.mfc_get(lsa + uint32_t(i) * 128, ea + uint64_t(i) * 128, 128, i % 4);
    before_wait = s.spu().cycle();
    s.tag_wait(0xf);
    after_wait = s.spu().cycle();
    for (int i = 0; i < 20 * 128; ++i) data_ok &= s.ls().raw()[lsa + uint32_t(i)] == uint8_t(i * 7 + 3);
  });
  r.run();
  const SpeStats st = r.m->spe(0).stats();
  EXPECT_EQ(st.max_queue_depth, 16);
  EXPECT_EQ(st.queue_full_stalls, 4u);  // commands 17..20 each waited for an entry
  EXPECT_GT(st.dma_wait_cycles, 0u);
  EXPECT_GT(after_wait, before_wait);
  EXPECT_TRUE(data_ok);
  EXPECT_EQ(st.dma_gets, 20u);
  EXPECT_EQ(st.dma_bytes, 20u * 128u);
}

TEST(CellMfc, TagGroupsAreIndependent) {
  uint64_t t_small = 0, t_big = 0;
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t a = s.ls().allocate("a", 16), b = s.ls().allocate("b", 16384);
    s.mfc_get(a, ea + 16384, 16, 1);
    s.mfc_get(b, ea, 16384, 2);  // a long transfer on tag 2
    s.tag_wait(1u << 1);         // waits for tag 1 only
    t_small = s.spu().cycle();
    s.tag_wait(1u << 2);
    t_big = s.spu().cycle();
  });
  r.run();
  EXPECT_LT(t_small, t_big);
  // 16 KB over the MIC at 25.6 GB/s is at least 2048 core cycles.
  EXPECT_GE(t_big - t_small, 1500u);
}

TEST(CellMfc, LocalStoreOverflowNamesWhatDidNotFit) {
  const std::string e = error_of([](Spe& s, uint64_t) {
    s.ls().allocate("code", 40 * 1024);
    s.ls().allocate("stack", 16 * 1024);
    s.ls().allocate("lighting table", 4097 * 32);
    s.ls().allocate("a second lighting table", 4097 * 32);
  });
  EXPECT_NE(e.find("cell.SPE0 local store: a second lighting table (131104 bytes) does not fit"), std::string::npos)
      << e;
  EXPECT_NE(e.find("lighting table 131104"), std::string::npos) << e;
}

TEST(CellMfc, TheVfRayProgramFitsTheLocalStoreButNotAHalfSizedOne) {
  CellParams p;
  uint32_t total = 0;
  for (const auto& [name, bytes] : vrw::bench::cell::spe_ls_budget(p)) total += (bytes + 127) & ~127u;
  EXPECT_LT(total, 256u * 1024u);
  EXPECT_GT(total, 128u * 1024u);  // so a 128 KB store overflows (the lighting table alone is 128 KB)
}

TEST(CellMfc, HazardDetectorNamesSpeTagAndAddress) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 128);
    s.mfc_get(lsa, ea, 128, 7);
    uint64_t t;
    s.load(lsa + 32, 16, s.spu().cycle(), &t);  // no tag wait
  });
  EXPECT_NE(e.find("cell.SPE0: hazard: load from local-store 0x00020"), std::string::npos) << e;
  EXPECT_NE(e.find("DMA tag 7 (get) is still writing"), std::string::npos) << e;
}

TEST(CellMfc, NoHazardAfterTheTagWait) {
  const std::string ok = error_of([](Spe& s, uint64_t ea) {
    const uint32_t lsa = s.ls().allocate("buffer", 128);
    s.mfc_get(lsa, ea, 128, 7);
    s.tag_wait(1u << 7);
    uint64_t t;
    s.load(lsa + 32, 16, s.spu().cycle(), &t);
  });
  EXPECT_EQ(ok, "");
}

TEST(CellMfc, WrongEffectiveAddressIsAnError) {
  const std::string e = error_of([](Spe& s, uint64_t) { s.mfc_get(s.ls().allocate("b", 16), 0x100, 16, 0); });
  EXPECT_NE(e.find("outside every main-memory region"), std::string::npos) << e;
}
