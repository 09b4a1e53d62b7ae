// The blocks of one VIRIM module on one clocked process. Every block is a ClockedBlock with
// its ports and its tick (the work of one rising edge, reading the registered signals its
// neighbours wrote at the previous edge and writing its own); built while a ClockGroup
// collects, it hands the tick to the group instead of making its own SC_METHOD, and the
// machine's one clocked process runs the ticks at each rising edge. Same signals, same edges,
// same values: signal reads at an edge see the values of the previous one whatever the order
// of the ticks, exactly as with one process per block. The gain is speed: one process
// activation per clock instead of one per block (27 per clock in the first version). A block
// built outside a group (the block tests) gets its own process as before.
#pragma once
#include <functional>
#include <systemc>
#include <utility>
#include <vector>

namespace vrw::rtl::virim {

class ClockGroup {
 public:
  // While a Collect lives, blocks built join `group`.
  class Collect {
   public:
    explicit Collect(ClockGroup& group) : prev_(current()) { current() = &group; }
    ~Collect() { current() = prev_; }
    Collect(const Collect&) = delete;
    Collect& operator=(const Collect&) = delete;

   private:
    ClockGroup* prev_;
  };
  // Called by a block's constructor: true when a group took the tick (then the block makes no
  // process of its own).
  static bool adopt(std::function<void()> tick) {
    if (!current()) return false;
    current()->ticks_.push_back(std::move(tick));
    return true;
  }
  // One rising edge of every block in the group.
  void tick() const {
    for (const auto& t : ticks_) t();
  }
  size_t blocks() const { return ticks_.size(); }

 private:
  static ClockGroup*& current() {
    static ClockGroup* g = nullptr;
    return g;
  }
  std::vector<std::function<void()>> ticks_;
};

// Writes a registered output only when its value changes. The signal itself ignores a write of
// its current value, but the call through the port and the writer check cost as much as the
// block's work; `reg` is the block's copy of what the signal holds (the same after every edge,
// the block being the signal's only writer).
template <typename Port, typename T>
inline void drive(Port& port, T& reg, const T& v) {
  if (!(reg == v)) {
    reg = v;
    port.write(v);
  }
}

// What a bound input port sees, read without the call through the port: a signal's read()
// returns a reference to its current value, whose address never changes. pin(port) for a
// block that keeps the pointer; Pin<T> binds at its first read (after elaboration).
template <typename T>
const T* pin(const sc_core::sc_in<T>& port) {
  return &port->read();
}
template <typename T>
class Pin {
 public:
  const T& operator()(const sc_core::sc_in<T>& port) {
    if (!v_) v_ = pin(port);
    return *v_;
  }

 private:
  const T* v_ = nullptr;
};

}  // namespace vrw::rtl::virim
