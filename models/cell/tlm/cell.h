// The Cell BE machine: the PPE, N SPEs (6 on the PS3), and the memory side (EIB + MIC +
// XDR main memory) they reach by TLM-2.0 transactions. The software (PPE and SPE programs)
// is given by the bench; the machine only moves bytes and counts cycles.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/cell/tlm/bus.h"
#include "models/cell/tlm/params.h"
#include "models/cell/tlm/ppe.h"
#include "models/cell/tlm/spe.h"
#include "testbench/common/sc_support.h"

namespace vrw::cellbe {

class CellMachine : public sc_core::sc_module {
 public:
  CellMachine(sc_core::sc_module_name name, const CellParams& p);
  const CellParams& params() const { return p_; }
  CellBus& bus() { return *bus_; }
  Ppe& ppe() { return *ppe_; }
  Spe& spe(int i) { return *spes_.at(size_t(i)); }
  int spes() const { return int(spes_.size()); }
  // Per-SPE state, MFC queue depth (from the SPEs), ring occupancy (sampled every `sample` cycles).
  void trace(sc::VcdTrace& vcd, uint64_t sample_cycles = 256);

 private:
  void sample_rings();
  CellParams p_;
  std::unique_ptr<CellBus> bus_;
  std::unique_ptr<Ppe> ppe_;
  std::vector<std::unique_ptr<Spe>> spes_;
  std::vector<std::unique_ptr<sc_core::sc_signal<int>>> ring_sig_;
  uint64_t sample_ = 0;
};

}  // namespace vrw::cellbe
