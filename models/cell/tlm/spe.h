// A Synergistic Processor Element: the SPU (an in-order dual-issue core whose time is what its
// code executes, core.h), its 256 KB local store (local_store.h) and its MFC: the DMA command
// queue (16 entries), mfc_get / mfc_put with the size and alignment rules, tag groups and tag
// waits, and the mailboxes to the PPE ([HB] ch.3, ch.19). The SPE program is a function run in
// the SPE's thread; it reaches main memory only through mfc_get / mfc_put, which go as TLM-2.0
// transactions to the bus target (EIB + MIC, bus.h).
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "models/cell/tlm/bus.h"
#include "models/cell/tlm/core.h"
#include "models/cell/tlm/local_store.h"
#include "models/cell/tlm/params.h"
#include "testbench/common/sc_support.h"

namespace vrw::cellbe {

struct SpeStats {
  uint64_t busy_cycles = 0, dma_wait_cycles = 0, idle_cycles = 0, total_cycles = 0;
  uint64_t dma_gets = 0, dma_puts = 0, dma_bytes = 0, dma_not_128_aligned = 0;
  uint64_t dma_lists = 0, dma_list_elements = 0, list_stalls = 0;
  uint64_t queue_full_stalls = 0, tag_waits = 0;
  int max_queue_depth = 0;
  uint32_t ls_high_water = 0;
  uint64_t rays = 0, cells = 0, hazards = 0, mailbox_reads = 0, mailbox_writes = 0;
  CoreStats core;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CoreStats, instructions, even, odd, dual_issued, dependency_stall_cycles, branches,
                                   branch_misses, branch_miss_cycles)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SpeStats, busy_cycles, dma_wait_cycles, idle_cycles, total_cycles, dma_gets,
                                   dma_puts, dma_bytes, dma_not_128_aligned, dma_lists, dma_list_elements, list_stalls,
                                   queue_full_stalls, tag_waits, max_queue_depth, ls_high_water, rays, cells, hazards,
                                   mailbox_reads, mailbox_writes, core)

// One element of a DMA list as it lies in the local store ([HB] ch.19 "DMA-list transfers"):
// 8 bytes; word 0 holds the stall-and-notify flag (bit 31) and the transfer size (bits 0-15,
// up to 16 KB; bits 16-30 reserved, must be 0), word 1 the low 32 bits of the effective
// address (the high 32 come from the command). The model keeps the words in host order.
struct MfcListElement {
  uint32_t size_notify = 0, eal = 0;
  static MfcListElement make(uint32_t size, uint64_t ea, bool notify = false) {
    return {(notify ? 0x80000000u : 0u) | size, uint32_t(ea)};
  }
};
static_assert(sizeof(MfcListElement) == 8);

// SPE state for the waveform.
enum SpeState : int { kIdle = 0, kComputing = 1, kTagWait = 2, kMailboxWait = 3, kDone = 4 };

class Spe : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Spe> socket{"mfc"};
  sc_core::sc_fifo<uint32_t> in_mbox, out_mbox;  // PPE -> SPE (4 entries), SPE -> PPE (1 entry)
  using Program = std::function<void(Spe&)>;

  SC_HAS_PROCESS(Spe);
  Spe(sc_core::sc_module_name name, int index, const CellParams& p);
  int index() const { return index_; }
  int stop() const { return kSpeStop[index_]; }
  const CellParams& params() const { return p_; }
  void set_program(Program prog) { program_ = std::move(prog); }
  // Hazards: an error (default) or counted (fault-injection runs read the stale bytes).
  void set_hazards_fatal(bool fatal) { hazards_fatal_ = fatal; }
  const std::vector<Hazard>& hazards() const { return hazards_; }

  // --- what the SPE program calls ---
  Core& spu() { return spu_; }
  LocalStore& ls() { return ls_; }
  // mfc_get: main memory [ea, ea+size) -> local store lsa, tag group `tag`.
  void mfc_get(uint32_t lsa, uint64_t ea, uint32_t size, int tag) { command(true, lsa, ea, size, tag); }
  void mfc_put(uint32_t lsa, uint64_t ea, uint32_t size, int tag) { command(false, lsa, ea, size, tag); }
  // mfc_getl / mfc_putl: a DMA list of list_bytes / 8 elements at list_lsa in the local store;
  // the elements' local-store areas follow each other from lsa; ea gives the high 32 bits of
  // every element's effective address. One queue entry, one tag for the whole list.
  void mfc_getl(uint32_t lsa, uint64_t ea, uint32_t list_lsa, uint32_t list_bytes, int tag) {
    list_command(true, lsa, ea, list_lsa, list_bytes, tag);
  }
  void mfc_putl(uint32_t lsa, uint64_t ea, uint32_t list_lsa, uint32_t list_bytes, int tag) {
    list_command(false, lsa, ea, list_lsa, list_bytes, tag);
  }
  // The SPU writes a list into the local store: per element an insert (even) and a shuffle
  // (odd), one quadword store per two elements.
  void store_list(uint32_t list_lsa, const MfcListElement* e, int n, uint64_t ready);
  // Stall-and-notify: rdch MFC_RdListStallStat blocks until a list has stalled after an
  // element with the flag and returns the tags of the stalled lists; wrch MFC_WrListStallAck
  // lets the list of `tag` go on (its remaining elements are read from the local store then).
  uint32_t read_list_stall_status();
  void list_stall_ack(int tag);
  // mfc_write_tag_mask + mfc_read_tag_status_all: block until every command of the tags is done.
  void tag_wait(uint32_t mask);
  // A load from the local store (lqd: odd pipe, 6 cycles), checked against pending DMA; returns
  // the bytes and sets *ready to the cycle the value is in a register.
  const uint8_t* load(uint32_t lsa, uint32_t bytes, uint64_t addr_ready, uint64_t* ready);
  uint8_t* store(uint32_t lsa, uint32_t bytes, uint64_t data_ready);
  uint32_t read_mailbox();         // spu_read_in_mbox: blocks while empty
  void write_mailbox(uint32_t v);  // spu_write_out_mbox: blocks while full
  SpeStats stats() const;
  void count_ray(uint64_t cells) { ++st_.rays, st_.cells += cells; }
  void trace(sc::VcdTrace& vcd);
  uint64_t done_cycle() const { return done_cycle_; }

 private:
  void run();
  void sync();  // SystemC time catches up with the SPU's cycle
  void command(bool get, uint32_t lsa, uint64_t ea, uint32_t size, int tag);
  void list_command(bool get, uint32_t lsa, uint64_t ea, uint32_t list_lsa, uint32_t list_bytes, int tag);
  // Errors name the command, and the list element when element >= 0 (built only on error).
  static std::string where(const std::string& who, int element);
  void check_transfer(const std::string& who, int element, uint32_t lsa, uint64_t ea, uint32_t size) const;
  void check_tag(const std::string& who, int tag) const;
  void wait_queue_entry(const std::string& who);
  void channel_writes();
  // One transfer on the bus, ready at core cycle `ready`; returns its completion cycle.
  uint64_t transfer(const std::string& who, int element, bool get, uint32_t lsa, uint64_t ea, uint32_t size, int tag,
                    uint64_t ready);
  struct List;
  void run_list(List& l, uint64_t ready);
  void hazard(const Hazard& h);
  void set_state(int s);
  int index_;
  CellParams p_;
  Core spu_;
  LocalStore ls_;
  Program program_;
  bool hazards_fatal_ = true;
  std::vector<Hazard> hazards_;
  struct Cmd {
    uint64_t complete;
    int tag;
    uint64_t id;
  };
  std::vector<Cmd> queue_;
  uint64_t next_id_ = 0;
  std::string name_[4];  // "cell.SPEi mfc_get", put, getl, putl: for error messages
  // A DMA list in progress: stalled lists wait here for their acknowledgement.
  struct List {
    bool get;
    int tag;
    uint64_t id, eah;
    uint32_t lsa, list_lsa;
    int n, next;
    uint64_t end, stall_at;
    bool stalled;
  };
  std::vector<List> stalled_;
  SpeStats st_;
  uint64_t start_cycle_ = 0, done_cycle_ = 0;
  sc_core::sc_signal<int> state_sig_{"state"}, queue_sig_{"mfc_queue"};
  int state_ = kIdle;
};

}  // namespace vrw::cellbe
