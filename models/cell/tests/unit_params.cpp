// Every Cell BE machine parameter out of range is refused when the machine is constructed: one
// line, exit code 2 (kExitUsage), naming the block (cell, cell.EIB, cell.MIC, cell.MFC, cell.SPU,
// cell.PPE, cell.software) and the value. Each case constructs a CellMachine, so removing a check
// or the constructor's call of validate fails here; the command-line options reach the same
// checks through the real binary (tests/cli.cmake).
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "models/cell/tlm/cell.h"
#include "tests/common/sc_test_kit.h"

using namespace vrw;
using namespace vrw::cellbe;

namespace {

struct Case {
  std::function<void(CellParams&)> set;
  std::string needle;  // "<block>: <parameter> <value>"
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {[](auto& p) { p.core_mhz = 0; }, "cell: core clock MHz 0"},
      {[](auto& p) { p.core_mhz = 20000; }, "cell: core clock MHz 20000"},
      {[](auto& p) { p.physical_spes = 9; }, "cell: physical SPEs 9"},
      {[](auto& p) { p.spes = 0; }, "cell: SPEs 0"},
      {[](auto& p) { p.spes = 9; }, "cell: SPEs 9"},  // more than the physical 8
      // EIB
      {[](auto& p) { p.eib.rings = 1; }, "cell.EIB: rings 1"},
      {[](auto& p) { p.eib.rings_per_direction = 0; }, "cell.EIB: rings per direction 0"},
      {[](auto& p) { p.eib.rings_per_direction = 1; }, "cell.EIB: rings 4 must be twice"},
      {[](auto& p) { p.eib.bytes_per_bus_cycle = 3; }, "cell.EIB: ring width (bytes per bus cycle) 3"},
      {[](auto& p) { p.eib.core_cycles_per_bus_cycle = 0; }, "cell.EIB: core cycles per bus cycle 0"},
      {[](auto& p) { p.eib.max_transfers_per_ring = 7; }, "cell.EIB: transfers per ring 7"},
      {[](auto& p) { p.eib.max_hops = 12; }, "cell.EIB: max hops 12"},
      {[](auto& p) { p.eib.packet_bytes = 100; }, "cell.EIB: packet bytes 100"},
      {[](auto& p) { p.eib.ramp_bytes_per_bus_cycle = 0; }, "cell.EIB: ramp bytes per bus cycle 0"},
      {[](auto& p) { p.eib.arbitration_bus_cycles = -1; }, "cell.EIB: arbitration bus cycles -1"},
      {[](auto& p) { p.eib.hop_bus_cycles = 11; }, "cell.EIB: hop bus cycles 11"},
      // MIC
      {[](auto& p) { p.mic.gbytes_per_s = 0; }, "cell.MIC: bandwidth GB/s 0"},
      {[](auto& p) { p.mic.access_bytes = 96; }, "cell.MIC: access bytes 96"},
      {[](auto& p) { p.mic.latency_core_cycles = -1; }, "cell.MIC: latency (core cycles) -1"},
      {[](auto& p) { p.mic.command_core_cycles = 100001; }, "cell.MIC: command phase (core cycles) 100001"},
      {[](auto& p) { p.mic.memory_bytes = 4096; }, "cell.MIC: memory bytes 4096"},
      // MFC
      {[](auto& p) { p.mfc.queue_entries = 0; }, "cell.MFC: queue entries 0"},
      {[](auto& p) { p.mfc.max_dma_bytes = 10000; }, "cell.MFC: max DMA bytes 10000"},
      {[](auto& p) { p.mfc.min_align = 3; }, "cell.MFC: minimum alignment 3"},
      {[](auto& p) { p.mfc.best_align = 8; }, "cell.MFC: best alignment 8"},  // below the minimum (16)
      {[](auto& p) { p.mfc.tag_groups = 33; }, "cell.MFC: tag groups 33"},
      {[](auto& p) { p.mfc.issue_core_cycles = -1; }, "cell.MFC: issue cycles -1"},
      {[](auto& p) { p.mfc.inbound_mailbox = 0; }, "cell.MFC: inbound mailbox entries 0"},
      {[](auto& p) { p.mfc.outbound_mailbox = 65; }, "cell.MFC: outbound mailbox entries 65"},
      {[](auto& p) { p.mfc.max_list_elements = 2049; }, "cell.MFC: DMA-list elements 2049"},
      {[](auto& p) { p.mfc.list_element_core_cycles = -1; }, "cell.MFC: DMA-list element cycles -1"},
      // SPU and PPE cores
      {[](auto& p) { p.spu.fp = 0; }, "cell.SPU: fp latency 0"},
      {[](auto& p) { p.spu.fx = 101; }, "cell.SPU: fx latency 101"},
      {[](auto& p) { p.spu.fx_word = 0; }, "cell.SPU: word latency 0"},
      {[](auto& p) { p.spu.conv = 0; }, "cell.SPU: conversion latency 0"},
      {[](auto& p) { p.spu.shuf = 0; }, "cell.SPU: shuffle latency 0"},
      {[](auto& p) { p.spu.load = 0; }, "cell.SPU: load latency 0"},
      {[](auto& p) { p.spu.dp = 0; }, "cell.SPU: double latency 0"},
      {[](auto& p) { p.spu.dp_stall = -1; }, "cell.SPU: double issue stall -1"},
      {[](auto& p) { p.spu.branch_miss = 201; }, "cell.SPU: branch miss 201"},
      {[](auto& p) { p.spu.ops_per_instruction = 0.5; }, "cell.SPU: instructions per operation 0.5"},
      {[](auto& p) { p.ppe.line_bytes = 100; }, "cell.PPE: line bytes 100"},
      {[](auto& p) { p.ppe.l1_bytes = 1000; }, "cell.PPE: L1 bytes 1000"},
      {[](auto& p) { p.ppe.l2_bytes = 16384; }, "cell.PPE: L2 bytes 16384"},  // smaller than L1
      {[](auto& p) { p.ppe.l1_ways = 3; }, "cell.PPE: L1 ways 3"},
      {[](auto& p) { p.ppe.l2_ways = 0; }, "cell.PPE: L2 ways 0"},
      {[](auto& p) { p.ppe.l2_hit = 0; }, "cell.PPE: L2 hit 0"},
      {[](auto& p) { p.ppe.ops_per_instruction = 101; }, "cell.PPE: instructions per operation 101"},
      // The SPE program's budget and the PPE's mailbox calls
      {[](auto& p) { p.sw.ls_bytes = 1024; }, "cell.software: local store bytes 1024"},
      {[](auto& p) { p.sw.code_bytes = -1; }, "cell.software: code bytes -1"},
      {[](auto& p) { p.sw.stack_bytes = (1 << 20) + 1; }, "cell.software: stack bytes 1048577"},
      {[](auto& p) { p.sw.ppe_mbox_status_cycles = -1; }, "cell.software: PPE mailbox status cycles -1"},
      {[](auto& p) { p.sw.ppe_mbox_write_cycles = 1000001; }, "cell.software: PPE mailbox write cycles 1000001"},
  };
  return c;
}

}  // namespace

TEST(CellParamRefusal, EveryParameterOutOfRangeIsOneLineAtConstruction) {
  vrw::sc::install_report_handler();
  vrw::sc::claim_elaboration("Cell parameter refusal");
  int n = 0;
  for (const Case& c : cases()) {
    CellParams p;
    c.set(p);
    const std::string name = "cell" + std::to_string(n++);
    vrw::test::expect_refused([&] { CellMachine m(name.c_str(), p); }, c.needle);
  }
  // The defaults (the PS3) are accepted.
  EXPECT_NO_THROW(CellMachine("cell_ps3", CellParams{}));
}
