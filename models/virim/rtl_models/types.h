// The words that travel between VIRIM's blocks (one struct per link), with what
// SystemC needs to carry them on a signal: ==, << and sc_trace.
//   Location  address generator -> eight-neighbour memory: rounded cell address and weight address
//   Cell      memory -> density LUT -> weight memory: the eight neighbours V0..V7 (voxels, then densities)
//   Weighted  weight memory -> interpolator: eight densities and their eight weights
//   BusWord   Sobel -> bus -> DSP FIFOs: density and the two gradients, 16 bits each (6 bytes)
//   PlaneWord Sobel -> bus: a BusWord and the plane it belongs to (the bus's select lines)
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <systemc>

namespace vrw::rtl::virim {

struct Location {
  int32_t i = 0, j = 0, k = 0;  // cell: floor of the rounded position (the neighbour V0)
  uint32_t waddr = 0;           // fx << 2b | fy << b | fz
  bool zero = false;            // data cube kCentres: the location is outside, density 0
  bool operator==(const Location& o) const {
    return i == o.i && j == o.j && k == o.k && waddr == o.waddr && zero == o.zero;
  }
};
struct Cell {
  std::array<uint16_t, 8> v{};  // V_n at (i + n&1, j + (n>>1)&1, k + n>>2)
  uint32_t waddr = 0;
  bool zero = false;
  // memcmp of a constant size compiles inline (std::array's == calls the library's memcmp, a
  // few percent of the pin-level model's time: every signal write compares).
  bool operator==(const Cell& o) const {
    return std::memcmp(v.data(), o.v.data(), sizeof v) == 0 && waddr == o.waddr && zero == o.zero;
  }
};
struct Weighted {
  std::array<uint16_t, 8> d{}, w{};
  bool zero = false;
  bool operator==(const Weighted& o) const {
    return std::memcmp(d.data(), o.d.data(), sizeof d) == 0 && std::memcmp(w.data(), o.w.data(), sizeof w) == 0 &&
           zero == o.zero;
  }
};
struct BusWord {
  uint16_t rho = 0;
  int16_t gx = 0, gy = 0;
  bool operator==(const BusWord& o) const { return rho == o.rho && gx == o.gx && gy == o.gy; }
};

// The Sobel hands the bus each word with its plane: plane p's words go to DSP p mod n. With
// per-ray entry and exit a row's word count varies, so the bus cannot count the words of a row;
// the plane is the select, not data (the bus's data lines stay the 6-byte BusWord).
struct PlaneWord {
  BusWord w;
  int32_t plane = 0;
  bool operator==(const PlaneWord& o) const { return w == o.w && plane == o.plane; }
};

inline std::ostream& operator<<(std::ostream& os, const Location& l) {
  return os << '(' << l.i << ',' << l.j << ',' << l.k << " w" << l.waddr << (l.zero ? " z" : "") << ')';
}
inline std::ostream& operator<<(std::ostream& os, const Cell& c) {
  os << '[';
  for (int n = 0; n < 8; ++n) os << (n ? "," : "") << c.v[size_t(n)];
  return os << " w" << c.waddr << ']';
}
inline std::ostream& operator<<(std::ostream& os, const Weighted& c) {
  return os << "[d0 " << c.d[0] << " w0 " << c.w[0] << ']';
}
inline std::ostream& operator<<(std::ostream& os, const BusWord& b) {
  return os << '(' << b.rho << ',' << b.gx << ',' << b.gy << ')';
}
inline std::ostream& operator<<(std::ostream& os, const PlaneWord& b) { return os << b.w << " p" << b.plane; }

inline void sc_trace(sc_core::sc_trace_file* tf, const Location& l, const std::string& n) {
  sc_core::sc_trace(tf, l.i, n + ".i");
  sc_core::sc_trace(tf, l.j, n + ".j");
  sc_core::sc_trace(tf, l.k, n + ".k");
  sc_core::sc_trace(tf, l.waddr, n + ".waddr");
}
inline void sc_trace(sc_core::sc_trace_file* tf, const Cell& c, const std::string& n) {
  for (int q = 0; q < 8; ++q) sc_core::sc_trace(tf, c.v[size_t(q)], n + ".v" + std::to_string(q));
  sc_core::sc_trace(tf, c.waddr, n + ".waddr");
}
inline void sc_trace(sc_core::sc_trace_file* tf, const Weighted& c, const std::string& n) {
  for (int q = 0; q < 8; ++q) sc_core::sc_trace(tf, c.d[size_t(q)], n + ".d" + std::to_string(q));
  for (int q = 0; q < 8; ++q) sc_core::sc_trace(tf, c.w[size_t(q)], n + ".w" + std::to_string(q));
}
inline void sc_trace(sc_core::sc_trace_file* tf, const BusWord& b, const std::string& n) {
  sc_core::sc_trace(tf, b.rho, n + ".rho");
  sc_core::sc_trace(tf, b.gx, n + ".gx");
  sc_core::sc_trace(tf, b.gy, n + ".gy");
}
// Traced as its BusWord (the waveform shows the data lines).
inline void sc_trace(sc_core::sc_trace_file* tf, const PlaneWord& b, const std::string& n) { sc_trace(tf, b.w, n); }

}  // namespace vrw::rtl::virim
