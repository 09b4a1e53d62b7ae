// Reads back what a bench wrote, for the tests that keep a model's GTKWave save file honest:
// the hierarchical names of a VCD's variables (scope path + name, and the bit range when the
// writer gave one) and the number of time steps; the signals a .gtkw save file names.
#pragma once
#include <set>
#include <string>
#include <vector>

namespace vrw::bench {

struct VcdContents {
  std::set<std::string> variables;  // "SystemC.cube3.FastBus.bus_valid", with "[3:0]" when ranged
  std::set<std::string> bare;       // the same without ranges
  size_t time_steps = 0;            // "#t" lines
};
// Throws an Error naming the file when it cannot be read.
VcdContents read_vcd(const std::string& path);
// The signal lines of a save file ("SystemC.…"), in order.
std::vector<std::string> gtkw_signals(const std::string& path);

}  // namespace vrw::bench
