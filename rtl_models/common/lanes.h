// Wide values on a model's ports: a beam of n voxels, a bus word of w voxels, a
// ray of n samples, eight voxels of a cell. One sc_signal carries a whole
// vector, so the n parallel lanes of a unit are one process over a vector
// (design.md), not n processes. Every element is traceable to VCD.
//
// Tracing note: sc_trace takes references to the elements of the signal's
// current value, so every writer keeps the vector size fixed after
// construction (the blocks construct their signals sized and check writes).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <systemc>
#include <type_traits>
#include <vector>

#include "reference/error.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl {

template <typename T>
struct LaneVec {
  std::vector<T> v;
  LaneVec() = default;
  explicit LaneVec(size_t n, T init = T()) : v(n, init) {}
  size_t size() const { return v.size(); }
  T& operator[](size_t i) { return v[i]; }
  const T& operator[](size_t i) const { return v[i]; }
  bool operator==(const LaneVec& o) const { return v == o.v; }
};

template <typename T>
std::ostream& operator<<(std::ostream& os, const LaneVec<T>& x) {
  os << '[';
  for (size_t i = 0; i < x.v.size(); ++i) {
    os << (i ? "," : "");
    if constexpr (std::is_arithmetic_v<T>)
      os << +x.v[i];  // uint8_t as a number
    else
      os << x.v[i];
  }
  return os << ']';
}

template <typename T>
void sc_trace(sc_core::sc_trace_file* tf, const LaneVec<T>& x, const std::string& name) {
  using sc_core::sc_trace;  // unqualified, so element types of this namespace are found too
  for (size_t i = 0; i < x.v.size(); ++i) sc_trace(tf, x.v[i], name + "_" + std::to_string(i));
}

// Traces the lanes of a block's own output register (a member vector whose size
// never changes). Wide ports are traced this way rather than through the port:
// a port is traced at the end of elaboration, before its sized initial value
// reaches the signal, which would leave a vector of no lanes.
template <typename T>
void trace_lanes(vrw::sc::VcdTrace& tf, const LaneVec<T>& x, const std::string& name) {
  if (tf.file()) sc_trace(tf.file(), x, name);
}

inline bool is_power_of_two(long long v) { return v > 0 && (v & (v - 1)) == 0; }
inline int log2_exact(long long v) {
  int l = 0;
  while ((1ll << l) < v) ++l;
  return l;
}

// Checks a write keeps a traced vector's size (see the tracing note above).
template <typename T>
void check_lanes(const LaneVec<T>& x, size_t n, const char* who) {
  if (x.size() != n)
    throw Error(kExitInternal, std::string(who) + ": lane vector of size " + std::to_string(x.size()) + ", expected " +
                                   std::to_string(n));
}

}  // namespace vrw::rtl
