// The Cell BE's figures, one struct, every constant a parameter with its source beside it.
//
// Sources (public IBM documents, cited by title and chapter):
//   [HB]  Cell Broadband Engine Programming Handbook, v1.1 (IBM, 2007).
//   [ARCH] Cell Broadband Engine Architecture, v1.02 (IBM, 2007).
//   [EIB] D. Krolak, "The Element Interconnect Bus", Fall Processor Forum 2005 (IBM developerWorks).
//   [PAPER] the Cell BE VF-Ray paper, sections III, IV and VII (../shared/papers/).
// Where the documents give no figure (PPE costs of this code, software overheads) the value is
// this model's choice, marked CHOICE, with the reason.
#pragma once
#include <cstdint>
#include <string>

namespace vrw::cellbe {

// The twelve EIB ring stops in their physical order round the ring ([HB] ch. 1 "Element
// Interconnect Bus", figure of the EIB; [EIB]): PPE, SPE1, SPE3, SPE5, SPE7, IOIF1, IOIF0,
// SPE6, SPE4, SPE2, SPE0, MIC.
inline constexpr int kRingStops = 12;
inline constexpr int kStopPpe = 0, kStopIoif1 = 5, kStopIoif0 = 6, kStopMic = 11;
// Ring position of SPE i (logical number as the handbook numbers them).
inline constexpr int kSpeStop[8] = {10, 1, 9, 2, 8, 3, 7, 4};
const char* stop_name(int stop);

struct EibParams {
  int rings = 4;                      // [HB] ch.1, [EIB]: four 16-byte data rings
  int rings_per_direction = 2;        // [EIB]: two clockwise, two counter-clockwise
  int bytes_per_bus_cycle = 16;       // [EIB]: each ring 16 bytes wide
  int core_cycles_per_bus_cycle = 2;  // [EIB]: the EIB runs at half the core clock
  int max_transfers_per_ring = 3;     // [EIB]: up to three non-overlapping transfers per ring
  int max_hops = 6;                   // [EIB]: the data arbiter never sends a transfer more than half way round
  int packet_bytes = 128;             // [EIB]: a grant moves at most 128 bytes (eight 16-byte beats)
  int ramp_bytes_per_bus_cycle = 16;  // [EIB]: each stop reads 16 and writes 16 bytes per bus cycle
  int arbitration_bus_cycles = 2;     // CHOICE: data-arbiter grant latency, a few bus cycles ([EIB] gives none)
  int hop_bus_cycles = 1;             // [EIB]: data moves one stop per bus cycle
  void validate(const std::string& who) const;
};

struct MicParams {
  double gbytes_per_s = 25.6;            // [PAPER] III, [HB] ch.1: XDR memory via the MIC, 25.6 GB/s
  int access_bytes = 128;                // [HB] ch.7 (MIC): memory is accessed in 128-byte lines
  int latency_core_cycles = 300;         // CHOICE: ~94 ns XDR + MIC read latency at 3.2 GHz (not in [HB])
  int command_core_cycles = 60;          // CHOICE: EIB command phase (address concentrator, snoop) per DMA
  uint64_t memory_bytes = 256ull << 20;  // [PAPER] VII: the PS3's 256 MB
  void validate(const std::string& who) const;
};

struct MfcParams {
  int queue_entries = 16;      // [HB] ch.19 "DMA transfers": the SPU command queue holds 16 commands
  int max_dma_bytes = 16384;   // [HB] ch.19, [PAPER] III: one DMA moves at most 16 KB
  int min_align = 16;          // [HB] ch.19: transfers of 16 bytes or more: 16-byte aligned, multiple of 16
  int best_align = 128;        // [HB] ch.19: 128-byte aligned transfers perform best
  int tag_groups = 32;         // [HB] ch.19: tag-group IDs 0..31
  int issue_core_cycles = 20;  // CHOICE: channel writes + MFC decode of one mfc_get/put (~10 instructions)
  int inbound_mailbox = 4;     // [HB] ch.19 "Mailboxes": SPU inbound mailbox, 4 entries
  int outbound_mailbox = 1;    // [HB] ch.19: SPU outbound mailbox, 1 entry
  // DMA lists (getl/putl, [HB] ch.19 "DMA-list transfers"): up to 2048 8-byte elements in the
  // local store, one queue entry and one tag for the whole list.
  int max_list_elements = 2048;      // [HB] ch.19: a list holds at most 2048 elements (16 KB)
  int list_element_core_cycles = 8;  // CHOICE: the MFC reads one element from the LS and issues its transfer
  void validate(const std::string& who) const;
};

// How the core rounds single precision. kIeee: IEEE round to nearest, every fa/fm rounded on
// its own (the golden's default float path). kSpe: the SPU's own single precision ([HB] ch.3
// and the SPU ISA, "single-precision floating point"; [PAPER] VIII): results truncated
// (rounded toward zero), denormal results flushed to zero, and the kernel uses the fused
// multiply-adds (fma, fnms) that do not round the product.
enum class FloatMode : uint8_t { kIeee, kSpe };
const char* to_string(FloatMode m);
FloatMode parse_float_mode(const std::string& s);  // "ieee" | "spe"; param_error otherwise

// Issue model of an in-order core that counts what it executes ([HB] ch.3 "SPU", appendix B
// "SPU instruction set and latencies"; the PPE: [HB] ch.2, "PPE instruction latencies").
struct CoreParams {
  bool dual_issue = true;         // SPU: one even-pipe and one odd-pipe instruction per cycle ([HB] 3.1)
  int fp = 6;                     // SPU single-precision fa/fm/fma: 6 cycles, even pipe ([HB] app. B)
  int fx = 2;                     // simple fixed point (a, and, cgt, selb): 2 cycles, even
  int fx_word = 4;                // word rotate/shift, conversions' integer part: 4 cycles
  int conv = 7;                   // csflt/cflts int<->float: 7 cycles, even
  int shuf = 4;                   // shufb, rotqby: 4 cycles, odd
  int load = 6;                   // lqd/stqd from the local store: 6 cycles, odd
  int dp = 13;                    // double precision: 13 cycles, even (+6 issue stall on the SPU)
  int dp_stall = 6;               // [HB] app. B: DP ops stall issue 6 cycles on the SPU
  int branch_miss = 18;           // [PAPER] IV ("around 20"), [HB] 3.1: 18-cycle mispredict, no predictor
  bool branch_predictor = false;  // SPU: static (not taken unless hinted); PPE: has a predictor
  // CHOICE: kIeee by default, so the image equals the golden's default float path; kSpe on the
  // SPU is checked against the golden's SPE-order float mode. The PPE is always kIeee (its FPU
  // and VMX round to nearest).
  FloatMode float_mode = FloatMode::kIeee;
  // Instructions the core issues per operation of the kernel as written on this layer. 1 on the
  // SPU (the kernel is the SPE code). On the PPE the baseline is the original scalar C++ VF-Ray
  // (classes, accessors, calls, no software pipelining: [PAPER] VI says the Cell code was
  // vectorised and de-branched from it), which issues several instructions for each of these
  // operations. CHOICE, CALIBRATED on one point: Blunt Fin, 1 SPE, Table II (see README).
  double ops_per_instruction = 1.0;
  bool mul64_native = false;  // PPE: mulld; the SPU multiplies 16 x 16 bits and emulates 64-bit products
  // PPE only: cache hierarchy ([PAPER] III: 32 KB L1 D, 512 KB L2; [HB] ch.6 "Cache management").
  int l1_bytes = 32768, l2_bytes = 524288, line_bytes = 128, l1_ways = 4, l2_ways = 8;
  int l2_hit = 40;  // CHOICE: ~40 cycles L1 miss / L2 hit (PPE, [HB] gives no table)
  void validate(const std::string& who) const;
};

CoreParams spu_core();
CoreParams ppe_core();

struct SoftwareParams {
  // The local-store budget of the SPE program ([HB] 3.2: code, stack and data share 256 KB).
  int ls_bytes = 256 * 1024;    // [HB] ch.3, [PAPER] III: 256 KB local store
  int code_bytes = 40 * 1024;   // CHOICE: text of the SPE kernel + libspe/newlib runtime, typical SDK 3.1
  int stack_bytes = 16 * 1024;  // CHOICE: SPE stack reserved by the program
  // PPE <-> SPE signalling through libspe2 (no problem-state mapping): every mailbox status
  // read and every mailbox write is a spufs system call. CHOICE (calibrated, see bench.cpp).
  int ppe_mbox_status_cycles = 1500;
  int ppe_mbox_write_cycles = 1500;
  // The SPE program fetches a visible face's entry cell and its three vertices with one DMA
  // list (mfc_getl), and the lighting table with another; false: one mfc_get per piece.
  bool dma_lists = true;
  void validate(const std::string& who) const;
};

struct CellParams {
  double core_mhz = 3200;  // [PAPER] VII: 3.2 GHz PS3
  int spes = 6;            // [PAPER] VII: 6 usable SPEs on the PS3 (8 on a full Cell)
  int physical_spes = 8;   // [HB] ch.1: 8 SPEs on the die
  EibParams eib;
  MicParams mic;
  MfcParams mfc;
  CoreParams spu = spu_core();
  CoreParams ppe = ppe_core();
  SoftwareParams sw;
  void validate() const;  // "cell: ..." one line per violation
};

}  // namespace vrw::cellbe
