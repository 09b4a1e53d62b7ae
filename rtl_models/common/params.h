// Parameter checks for a block's parameter struct. Every block validates its struct in its
// constructor; a bad value is a param_error naming the block, the parameter and the value,
// which the CLI prints as one line with exit code 2:
//   "cube3.FastBus: bus width 0 must be between 1 and 16"
#pragma once
#include <cmath>
#include <sstream>
#include <string>

#include "reference/error.h"

namespace vrw::rtl {

// Throws unless lo <= value <= hi. `what` names the parameter ("bus width", "FIFO depth").
template <typename T>
void check_range(const std::string& who, const std::string& what, T value, T lo, T hi) {
  bool ok = value >= lo && value <= hi;
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(value);
  if (!ok) {
    std::ostringstream os;
    os << who << ": " << what << " " << value << " must be between " << lo << " and " << hi;
    throw param_error(os.str());
  }
}

// Throws unless value is a power of two in [lo, hi].
inline void check_power_of_two(const std::string& who, const std::string& what, long long value, long long lo,
                               long long hi) {
  if (value < lo || value > hi || (value & (value - 1)) != 0)
    throw param_error(who + ": " + what + " " + std::to_string(value) + " must be a power of two between " +
                      std::to_string(lo) + " and " + std::to_string(hi));
}

}  // namespace vrw::rtl
