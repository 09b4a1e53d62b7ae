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

// ---- DMA lists (getl / putl) ------------------------------------------------------------

namespace {
uint8_t pattern(uint64_t off) { return uint8_t(off * 7 + 3); }  // the Rig's main-memory bytes
}  // namespace

TEST(CellMfcList, GetlGathersScatteredPiecesIntoOneAreaWithOneCommandAndOneTag) {
  bool ok = true;
  uint64_t waited = 0;
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 32), area = s.ls().allocate("area", 80);
    const uint64_t at[4] = {1024, 4096, 80, 2000};
    const uint32_t size[4] = {32, 16, 16, 16};
    MfcListElement el[4];
    for (int k = 0; k < 4; ++k) el[k] = MfcListElement::make(size[k], ea + at[k]);
    s.store_list(list, el, 4, s.spu().cycle());
    s.mfc_getl(area, ea, list, 32, 9);
    const uint64_t before = s.spu().cycle();
    s.tag_wait(1u << 9);
    waited = s.spu().cycle() - before;
    uint32_t lsa = area;
    for (int k = 0; k < 4; ++k)
      for (uint32_t b = 0; b < size[k]; ++b) ok &= s.ls().raw()[lsa++] == pattern(at[k] + b);
  });
  r.run();
  const SpeStats st = r.m->spe(0).stats();
  EXPECT_TRUE(ok);
  EXPECT_EQ(st.dma_lists, 1u);
  EXPECT_EQ(st.dma_list_elements, 4u);
  EXPECT_EQ(st.dma_gets, 4u);  // four transfers on the bus
  EXPECT_EQ(st.dma_bytes, 80u);
  EXPECT_EQ(st.max_queue_depth, 1);  // but one entry of the MFC queue
  EXPECT_GT(waited, 300u);           // the tag wait covers the memory latency of the elements
}

TEST(CellMfcList, PutlScattersOneAreaToSeveralPlaces) {
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 48);
    for (uint32_t b = 0; b < 48; ++b) s.ls().raw()[area + b] = uint8_t(200 + b);
    const MfcListElement el[2] = {MfcListElement::make(16, ea + 512), MfcListElement::make(32, ea + 8192)};
    s.store_list(list, el, 2, s.spu().cycle());
    s.mfc_putl(area, ea, list, 16, 3);
    s.tag_wait(1u << 3);
  });
  r.run();
  const uint8_t* mem = r.m->bus().memory() + r.buf;
  for (uint32_t b = 0; b < 16; ++b) EXPECT_EQ(mem[512 + b], uint8_t(200 + b)) << b;
  for (uint32_t b = 0; b < 32; ++b) EXPECT_EQ(mem[8192 + b], uint8_t(216 + b)) << b;
  EXPECT_EQ(mem[528], pattern(528));  // nothing beyond the element
  EXPECT_EQ(r.m->spe(0).stats().dma_puts, 2u);
}

TEST(CellMfcList, EachElementObeysTheSizeRule) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 64);
    const MfcListElement el[2] = {MfcListElement::make(16, ea), MfcListElement::make(20, ea + 32)};
    s.store_list(list, el, 2, s.spu().cycle());
    s.mfc_getl(area, ea, list, 16, 0);
  });
  EXPECT_NE(e.find("cell.SPE0 mfc_getl list element 1: size 20 bytes is not 1, 2, 4, 8 or a multiple of 16"),
            std::string::npos)
      << e;
}

TEST(CellMfcList, EachElementObeysTheAlignmentRule) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 64);
    const MfcListElement el[1] = {MfcListElement::make(32, ea + 8)};  // LS 16-aligned, EA not
    s.store_list(list, el, 1, s.spu().cycle());
    s.mfc_getl(area, ea, list, 8, 0);
  });
  EXPECT_NE(e.find("mfc_getl list element 0: local store"), std::string::npos) << e;
  EXPECT_NE(e.find("are not 16-byte aligned"), std::string::npos) << e;
}

TEST(CellMfcList, ListSizeIsWholeElements) {
  const std::string odd = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 64);
    s.mfc_getl(area, ea, list, 12, 0);
  });
  EXPECT_NE(odd.find("mfc_getl: list size 12 bytes is not 1 to 2048 elements of 8 bytes"), std::string::npos) << odd;
}

TEST(CellMfcList, ListOfMoreThan2048ElementsIsAnError) {
  const std::string big = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 2049 * 8), area = s.ls().allocate("area", 64);
    s.mfc_getl(area, ea, list, 2049 * 8, 0);
  });
  EXPECT_NE(big.find("list size 16392 bytes"), std::string::npos) << big;
}

TEST(CellMfcList, ListNotEightByteAlignedIsAnError) {
  const std::string mis = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 32), area = s.ls().allocate("area", 64);
    s.mfc_putl(area, ea, list + 4, 8, 0);
  });
  EXPECT_NE(mis.find("mfc_putl: list at local store"), std::string::npos) << mis;
  EXPECT_NE(mis.find("is not 8-byte aligned"), std::string::npos) << mis;
}

TEST(CellMfcList, ReservedBitsOfAnElementAreAnError) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 64);
    MfcListElement el = MfcListElement::make(16, ea);
    el.size_notify |= 0x00010000u;
    s.store_list(list, &el, 1, s.spu().cycle());
    s.mfc_getl(area, ea, list, 8, 0);
  });
  EXPECT_NE(e.find("list element 0: reserved bits set"), std::string::npos) << e;
}

TEST(CellMfcList, AnElementUnderSixteenBytesTakesItsOwnQuadword) {
  bool ok = true;
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 48);
    // 4 bytes at offset 4 of a quadword (LS and EA agree in their low 4 bits), then 16 bytes.
    const MfcListElement el[2] = {MfcListElement::make(4, ea + 260), MfcListElement::make(16, ea + 640)};
    s.store_list(list, el, 2, s.spu().cycle());
    s.mfc_getl(area + 4, ea, list, 16, 1);
    s.tag_wait(1u << 1);
    for (uint32_t b = 0; b < 4; ++b) ok &= s.ls().raw()[area + 4 + b] == pattern(260 + b);
    for (uint32_t b = 0; b < 16; ++b) ok &= s.ls().raw()[area + 16 + b] == pattern(640 + b);  // next quadword
  });
  r.run();
  EXPECT_TRUE(ok);
}

TEST(CellMfcList, SixteenListsOfFourElementsDoNotFillTheQueue) {
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 32), area = s.ls().allocate("area", 16 * 64);
    MfcListElement el[4];
    for (int k = 0; k < 4; ++k) el[k] = MfcListElement::make(16, ea + uint64_t(k) * 4096);
    s.store_list(list, el, 4, s.spu().cycle());
    for (int i = 0; i < 16; ++i) s.mfc_getl(area + uint32_t(i) * 64, ea, list, 32, i % 8);
    s.tag_wait(0xff);
  });
  r.run();
  const SpeStats st = r.m->spe(0).stats();
  EXPECT_EQ(st.dma_list_elements, 64u);
  EXPECT_EQ(st.queue_full_stalls, 0u);  // 64 transfers, 16 queue entries
  EXPECT_EQ(st.max_queue_depth, 16);
}

TEST(CellMfcList, StallAndNotifyStopsTheListUntilAcknowledged) {
  uint32_t mask = 0;
  bool rewritten_element_used = true;
  Rig r([&](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 32), area = s.ls().allocate("area", 48);
    MfcListElement el[3] = {MfcListElement::make(16, ea + 256, true), MfcListElement::make(16, ea + 512),
                            MfcListElement::make(16, ea + 768)};
    s.store_list(list, el, 3, s.spu().cycle());
    s.mfc_getl(area, ea, list, 24, 6);
    mask = s.read_list_stall_status();
    // The MFC has not read elements 1 and 2 yet: the SPU points element 2 elsewhere.
    el[2] = MfcListElement::make(16, ea + 4096);
    s.store_list(list + 16, &el[2], 1, s.spu().cycle());
    s.list_stall_ack(6);
    s.tag_wait(1u << 6);
    for (uint32_t b = 0; b < 16; ++b) rewritten_element_used &= s.ls().raw()[area + 32 + b] == pattern(4096 + b);
  });
  r.run();
  EXPECT_EQ(mask, 1u << 6);
  EXPECT_TRUE(rewritten_element_used);
  EXPECT_EQ(r.m->spe(0).stats().list_stalls, 1u);
}

TEST(CellMfcList, TagWaitOnAStalledListIsAnError) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 32);
    const MfcListElement el[2] = {MfcListElement::make(16, ea, true), MfcListElement::make(16, ea + 16)};
    s.store_list(list, el, 2, s.spu().cycle());
    s.mfc_getl(area, ea, list, 16, 4);
    s.tag_wait(1u << 4);
  });
  EXPECT_NE(e.find("cell.SPE0: tag wait on tag 4 whose DMA list is stalled after element 0"), std::string::npos) << e;
}

TEST(CellMfcList, LoadFromAListAreaBeforeTheTagWaitIsAHazard) {
  const std::string e = error_of([](Spe& s, uint64_t ea) {
    const uint32_t list = s.ls().allocate("list", 16), area = s.ls().allocate("area", 32);
    const MfcListElement el[2] = {MfcListElement::make(16, ea), MfcListElement::make(16, ea + 1024)};
    s.store_list(list, el, 2, s.spu().cycle());
    s.mfc_getl(area, ea, list, 16, 11);
    uint64_t t;
    s.load(area + 16, 16, s.spu().cycle(), &t);
  });
  EXPECT_NE(e.find("DMA tag 11 (get) is still writing"), std::string::npos) << e;
}
