// Base of a clocked pin-level block: the clock and synchronous reset ports, and one call that
// makes a member function the block's clocked process (an SC_METHOD on clk's rising edge, not
// run at time zero). Every output is then a register written at the edge.
//
//   class FastBus : public ClockedBlock {
//     FastBus(sc_module_name n, const FastBusParams& p) : ClockedBlock(n), p_(p) {
//       p_.validate(name());
//       on_clock(&FastBus::tick);
//     }
#pragma once
#include <string>
#include <systemc>

namespace vrw::rtl {

class ClockedBlock : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"}, rst{"rst"};

 protected:
  explicit ClockedBlock(sc_core::sc_module_name name) : sc_core::sc_module(name) {}
  // What SC_METHOD(fn); sensitive << clk.pos(); dont_initialize(); expands to, for a member of
  // the derived block (the macro needs the block's own type at the call site).
  template <typename Block>
  void on_clock(void (Block::*fn)(), const char* process = "tick") {
    sc_core::sc_process_handle h = sc_core::sc_get_curr_simcontext()->create_method_process(
        process, false, static_cast<sc_core::SC_ENTRY_FUNC>(fn), this, nullptr);
    sensitive << h;
    sensitive_pos << h;
    sensitive_neg << h;
    sensitive << clk.pos();
    dont_initialize();
  }
};

}  // namespace vrw::rtl
