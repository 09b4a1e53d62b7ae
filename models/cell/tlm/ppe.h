// The Power Processor Element: an in-order core with its own costs (core.h with ppe_core()),
// a 32 KB L1 data cache and 512 KB L2 ([PAPER] III) as tag models whose misses go to main
// memory as TLM transactions over the EIB and MIC (bus.h), and the libspe2 view of the SPEs'
// mailboxes (each status read, read and write a spufs system call of a parameter's cost).
// Its program (Algorithm 2, or the PPE-only baseline) runs in the PPE's thread.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <vector>

#include "models/cell/tlm/bus.h"
#include "models/cell/tlm/core.h"
#include "models/cell/tlm/spe.h"

namespace vrw::cellbe {

struct PpeStats {
  uint64_t total_cycles = 0, syscall_cycles = 0, poll_cycles = 0, memory_stall_cycles = 0;
  uint64_t loads = 0, l1_misses = 0, l2_misses = 0, mailbox_polls = 0, rays_sent = 0;
  uint64_t phase_rotate = 0, phase_visible = 0, phase_dispatch = 0, phase_composite = 0;  // cycles
  CoreStats core;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PpeStats, total_cycles, syscall_cycles, poll_cycles, memory_stall_cycles, loads,
                                   l1_misses, l2_misses, mailbox_polls, rays_sent, phase_rotate, phase_visible,
                                   phase_dispatch, phase_composite, core)

// Set-associative tags with LRU replacement.
class CacheTags {
 public:
  CacheTags(int bytes, int ways, int line);
  bool access(uint64_t addr);  // true on a hit; a miss fills the line
 private:
  int ways_, sets_, shift_;
  std::vector<uint64_t> tag_;
  std::vector<uint32_t> age_;
  uint32_t clock_ = 0;
};

class Ppe : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Ppe> socket{"l2"};
  using Program = std::function<void(Ppe&)>;
  SC_HAS_PROCESS(Ppe);
  Ppe(sc_core::sc_module_name name, const CellParams& p, uint8_t* memory);
  void set_program(Program prog) { program_ = std::move(prog); }
  void set_spes(std::vector<Spe*> spes) { spes_ = std::move(spes); }
  Core& core() { return core_; }
  PpeStats& stats_ref() { return st_; }
  PpeStats stats() const;
  uint64_t done_cycle() const { return done_; }

  // A load of `bytes` at effective address ea: L1 / L2 / memory. Returns the bytes (main
  // memory is coherent: the PPE sees what the SPEs' puts wrote) and sets *ready.
  const uint8_t* load(uint64_t ea, uint32_t bytes, uint64_t addr_ready, uint64_t* ready);
  // A store (through the store queue: the PPE does not wait for it; write-allocate in L2).
  uint8_t* store(uint64_t ea, uint32_t bytes, uint64_t data_ready);
  // libspe2 mailboxes: spe_out_mbox_status, spe_out_mbox_read, spe_in_mbox_write.
  int mbox_status(int spe);
  uint32_t mbox_read(int spe);
  void mbox_write(int spe, const uint32_t* words, int n);
  void sync();
  uint64_t& phase(int i) {
    return i == 0 ? st_.phase_rotate : i == 1 ? st_.phase_visible : i == 2 ? st_.phase_dispatch : st_.phase_composite;
  }

 private:
  void run();
  void syscall(int cycles);
  CellParams p_;
  uint8_t* mem_;
  Core core_;
  CacheTags l1_, l2_;
  Program program_;
  std::vector<Spe*> spes_;
  PpeStats st_;
  uint64_t done_ = 0;
  std::vector<uint8_t> line_;
};

}  // namespace vrw::cellbe
