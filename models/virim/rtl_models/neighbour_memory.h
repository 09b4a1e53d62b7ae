// VIRIM's eight-neighbour volume memory at pin level: the DramBanks core (dram_banks.h: banks,
// address wiring, Fast Page Mode costs, 1-entry caches, 0 outside the cube) behind a
// valid/ready handshake. A location accepted at edge e with cost c is in the output register
// at edge e + c; the next one is accepted at edge e + c (one location per max(c, 1) clocks).
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/dram_banks.h"
#include "models/virim/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

class NeighbourMemory : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_out<bool> in_ready{"in_ready"};
  sc_core::sc_in<Location> in_data{"in_data"};
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_in<bool> out_ready{"out_ready"};
  sc_core::sc_out<Cell> out_data{"out_data"};

  NeighbourMemory(sc_core::sc_module_name name, const NeighbourMemoryParams& p, int trace_bank = 0);
  // Host side (the core's): the volume dims and voxel access.
  DramBanks& core() { return core_; }
  const DramBanks& core() const { return core_; }
  void set_dims(int nx, int ny, int nz) { core_.set_dims(nx, ny, nz); }
  void write_voxel(int x, int y, int z, uint16_t v) { core_.write_voxel(x, y, z, v); }
  uint16_t read_voxel(int x, int y, int z) const { return core_.read_voxel(x, y, z); }
  static int bank_of(int x, int y, int z) { return DramBanks::bank_of(x, y, z); }
  size_t word_of(int x, int y, int z) const { return core_.word_of(x, y, z); }
  unsigned access(const Location& l, Cell& out) { return core_.access(l, out); }
  void new_frame() { core_.new_frame(); }
  NeighbourMemoryStats stats() const;
  // A hint for the simulator, not the model: called with each accepted location's weight
  // address, cost clocks before the weight memory reads it (the machine prefetches the host
  // cache line of the weights; nothing in the model depends on it).
  void on_accept(std::function<void(uint32_t)> hint) { hint_ = std::move(hint); }
  const NeighbourMemoryParams& params() const { return core_.params(); }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  int trace_bank_;
  DramBanks core_;
  bool pending_ = false;
  uint64_t cycle_ = 0, done_cycle_ = 0, cycles_ = 0;
  Cell pending_cell_;
  OutputQueue<Cell, 2> q_;
  bool valid_ = false, ready_ = false;  // what out_valid, in_ready and out_data hold
  Cell data_;
  Pin<bool> rst_, in_valid_, out_ready_;  // the input lines, read without the port call
  Pin<Location> in_data_;
  std::function<void(uint32_t)> hint_;
  // Traced registers of bank `trace_bank`: its open page, and a pulse per page hit / miss.
  int bank_page_ = 0;
  bool bank_hit_ = false, bank_miss_ = false;
};

}  // namespace vrw::rtl::virim
