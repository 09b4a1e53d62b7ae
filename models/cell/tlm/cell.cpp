#define SC_INCLUDE_DYNAMIC_PROCESSES
#include "models/cell/tlm/cell.h"

namespace vrw::cellbe {

CellMachine::CellMachine(sc_core::sc_module_name name, const CellParams& p) : sc_module(name), p_(p) {
  p_.validate();
  bus_ = std::make_unique<CellBus>("bus", p_);
  ppe_ = std::make_unique<Ppe>("ppe", p_, bus_->memory());
  ppe_->socket.bind(bus_->socket);
  std::vector<Spe*> raw;
  for (int i = 0; i < p_.spes; ++i) {
    spes_.push_back(std::make_unique<Spe>(("spe" + std::to_string(i)).c_str(), i, p_));
    spes_.back()->socket.bind(bus_->socket);
    raw.push_back(spes_.back().get());
  }
  ppe_->set_spes(raw);
}

void CellMachine::trace(sc::VcdTrace& vcd, uint64_t sample_cycles) {
  if (!vcd) return;
  for (auto& s : spes_) s->trace(vcd);
  for (int r = 0; r < p_.eib.rings; ++r) {
    ring_sig_.push_back(std::make_unique<sc_core::sc_signal<int>>(("ring" + std::to_string(r)).c_str()));
    vcd.trace(*ring_sig_.back(), "EIB.ring" + std::to_string(r) + "_occupancy");
  }
  sample_ = sample_cycles;
  sc_core::sc_spawn([this] { sample_rings(); });
}

void CellMachine::sample_rings() {
  const int cpb = p_.eib.core_cycles_per_bus_cycle;
  for (;;) {
    sc_core::wait(cycles_to_time(sample_, p_.core_mhz));
    const uint64_t bus = time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz) / uint64_t(cpb);
    for (size_t r = 0; r < ring_sig_.size(); ++r) ring_sig_[r]->write(bus_->eib().occupancy(int(r), bus));
    bool all_done = ppe_->done_cycle() != 0;
    for (auto& s : spes_) all_done &= s->done_cycle() != 0;
    if (all_done) return;
  }
}

}  // namespace vrw::cellbe
