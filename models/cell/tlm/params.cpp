#include "models/cell/tlm/params.h"

#include "rtl_models/common/params.h"

namespace vrw::cellbe {

using rtl::check_range;

const char* stop_name(int stop) {
  static const char* n[kRingStops] = {"PPE",   "SPE1", "SPE3", "SPE5", "SPE7", "IOIF1",
                                      "IOIF0", "SPE6", "SPE4", "SPE2", "SPE0", "MIC"};
  return stop >= 0 && stop < kRingStops ? n[stop] : "?";
}

void EibParams::validate(const std::string& who) const {
  check_range(who, "rings", rings, 2, 8);
  check_range(who, "rings per direction", rings_per_direction, 1, rings);
  if (rings != 2 * rings_per_direction)
    throw param_error(who + ": rings " + std::to_string(rings) + " must be twice the rings per direction");
  check_range(who, "ring width (bytes per bus cycle)", bytes_per_bus_cycle, 4, 128);
  check_range(who, "core cycles per bus cycle", core_cycles_per_bus_cycle, 1, 8);
  check_range(who, "transfers per ring", max_transfers_per_ring, 1, 6);
  check_range(who, "max hops", max_hops, kRingStops / 2, kRingStops - 1);
  rtl::check_power_of_two(who, "packet bytes", packet_bytes, bytes_per_bus_cycle, 4096);
  check_range(who, "ramp bytes per bus cycle", ramp_bytes_per_bus_cycle, 4, 128);
  check_range(who, "arbitration bus cycles", arbitration_bus_cycles, 0, 100);
  check_range(who, "hop bus cycles", hop_bus_cycles, 0, 10);
}

void MicParams::validate(const std::string& who) const {
  check_range(who, "bandwidth GB/s", gbytes_per_s, 0.1, 1000.0);
  rtl::check_power_of_two(who, "access bytes", access_bytes, 16, 4096);
  check_range(who, "latency (core cycles)", latency_core_cycles, 0, 100000);
  check_range(who, "command phase (core cycles)", command_core_cycles, 0, 100000);
  check_range<uint64_t>(who, "memory bytes", memory_bytes, 1u << 20, 1ull << 34);
}

void MfcParams::validate(const std::string& who) const {
  check_range(who, "queue entries", queue_entries, 1, 64);
  rtl::check_power_of_two(who, "max DMA bytes", max_dma_bytes, 16, 1 << 20);
  rtl::check_power_of_two(who, "minimum alignment", min_align, 1, 128);
  rtl::check_power_of_two(who, "best alignment", best_align, min_align, 4096);
  check_range(who, "tag groups", tag_groups, 1, 32);
  check_range(who, "issue cycles", issue_core_cycles, 0, 10000);
  check_range(who, "inbound mailbox entries", inbound_mailbox, 1, 64);
  check_range(who, "outbound mailbox entries", outbound_mailbox, 1, 64);
  check_range(who, "DMA-list elements", max_list_elements, 1, 2048);
  check_range(who, "DMA-list element cycles", list_element_core_cycles, 0, 10000);
}

const char* to_string(FloatMode m) { return m == FloatMode::kIeee ? "ieee" : "spe"; }

FloatMode parse_float_mode(const std::string& s) {
  if (s == "ieee") return FloatMode::kIeee;
  if (s == "spe") return FloatMode::kSpe;
  throw param_error("cell: --float-mode '" + s + "' is not ieee or spe");
}

void CoreParams::validate(const std::string& who) const {
  for (auto [name, v] : {std::pair<const char*, int>{"fp latency", fp},
                         {"fx latency", fx},
                         {"word latency", fx_word},
                         {"conversion latency", conv},
                         {"shuffle latency", shuf},
                         {"load latency", load},
                         {"double latency", dp}})
    check_range(who, name, v, 1, 100);
  check_range(who, "double issue stall", dp_stall, 0, 100);
  check_range(who, "branch miss", branch_miss, 0, 200);
  rtl::check_power_of_two(who, "line bytes", line_bytes, 16, 1024);
  rtl::check_power_of_two(who, "L1 bytes", l1_bytes, line_bytes, 1 << 24);
  rtl::check_power_of_two(who, "L2 bytes", l2_bytes, l1_bytes, 1 << 28);
  rtl::check_power_of_two(who, "L1 ways", l1_ways, 1, 64);
  rtl::check_power_of_two(who, "L2 ways", l2_ways, 1, 64);
  check_range(who, "L2 hit", l2_hit, 1, 1000);
  check_range(who, "instructions per operation", ops_per_instruction, 1.0, 100.0);
}

CoreParams spu_core() { return CoreParams{}; }

CoreParams ppe_core() {
  // [HB] ch.2 / app. A (PPE): in-order, dual issue, FPU and VMX float latency 10 cycles,
  // loads 5 cycles from L1, branch mispredict 23 cycles, dynamic branch prediction.
  CoreParams c;
  c.dual_issue = true;
  c.fp = 10;
  c.fx = 2;
  c.fx_word = 2;
  c.conv = 10;
  c.shuf = 4;
  c.load = 5;
  c.dp = 10;
  c.dp_stall = 0;
  c.branch_miss = 23;
  c.branch_predictor = true;
  c.mul64_native = true;
  c.ops_per_instruction = 11.0;  // CALIBRATED: Table II, Blunt Fin, 1 SPE = 1.56 at 128^2 (README)
  return c;
}

void SoftwareParams::validate(const std::string& who) const {
  check_range(who, "local store bytes", ls_bytes, 16 * 1024, 1 << 20);
  check_range(who, "code bytes", code_bytes, 0, 1 << 20);
  check_range(who, "stack bytes", stack_bytes, 0, 1 << 20);
  check_range(who, "PPE mailbox status cycles", ppe_mbox_status_cycles, 0, 1000000);
  check_range(who, "PPE mailbox write cycles", ppe_mbox_write_cycles, 0, 1000000);
}

void CellParams::validate() const {
  check_range("cell", "core clock MHz", core_mhz, 100.0, 10000.0);
  check_range("cell", "physical SPEs", physical_spes, 1, 8);
  check_range("cell", "SPEs", spes, 1, physical_spes);
  eib.validate("cell.EIB");
  mic.validate("cell.MIC");
  mfc.validate("cell.MFC");
  spu.validate("cell.SPU");
  ppe.validate("cell.PPE");
  sw.validate("cell.software");
}

}  // namespace vrw::cellbe
