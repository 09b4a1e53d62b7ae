// VIRIM's weight memory: interpolation weights precalculated by the host and
// addressed by three fractional parts of the resample location, one per axis
// (6 bits each in VIRIM: 2^18 = 256K entries; the eight weights of an entry sit
// in eight 256K x 16 memories, one per neighbour V0..V7). The filter is whatever
// the host loads; two are provided (ResampleFilter).
//
// Entry contents (bit-accurate, this is what a model's memory must hold):
//   address a = fx << 2b | fy << b | fz, b = weight_frac_bits; axis fraction f = fx / 2^b
//   1D taps  trilinear: (1-f, f);  sinc (Lanczos-1, normalised): w0 = (1-f)^2 / ((1-f)^2 + f^2), w1 = 1-w0
//   w_n = round(2^(weight_bits-1) * wx[n&1] * wy[(n>>1)&1] * wz[n>>2])
//   then the rounding residue 2^(weight_bits-1) - sum(w_n) is added to the first largest w_n,
//   so every entry sums to exactly one: a constant density is reproduced exactly.
// Open choice: the Lanczos-1 window. With only two taps per axis an unwindowed,
// normalised sinc is exactly linear ((1/f) : (1/(1-f))), so some window is needed
// to make a different filter; Lanczos-1 is the shortest standard one. It is
// sharper than tri-linear (less blurring, more aliasing).
#pragma once
#include <cstdint>
#include <vector>

#include "reference/object_order/object_order_params.h"

namespace vrw::oo {

// Exact (float-path) 1D taps at fraction f in [0,1) and the product weights V0..V7.
void filter_taps(ResampleFilter filter, double f, double w[2]);
void filter_weights(ResampleFilter filter, double fx, double fy, double fz, double w[8]);

class WeightMemory {
 public:
  WeightMemory(ResampleFilter filter, int frac_bits, int weight_bits);
  int frac_bits() const { return b_; }
  int weight_bits() const { return wb_; }
  uint32_t entries() const { return uint32_t(1) << (3 * b_); }
  // The entry at address a, computed from its definition.
  void compute(uint32_t a, uint16_t w[8]) const;
  // Read as the datapath does: from the loaded table when it is held
  // (frac_bits <= kStoredMaxBits), else computed on the fly (identical content;
  // tables of 7+ bits per axis would need 32 MB and more).
  void read(uint32_t a, uint16_t w[8]) const {
    if (!table_.empty()) {
      const uint16_t* e = &table_[size_t(a) * 8];
      for (int n = 0; n < 8; ++n) w[n] = e[n];
    } else {
      compute(a, w);
    }
  }
  static constexpr int kStoredMaxBits = 6;
  // The eight memories as the host loads them: memory n holds weight V_n of every address.
  std::vector<uint16_t> memory(int n) const;

 private:
  ResampleFilter filter_;
  int b_, wb_;
  std::vector<double> taps_;  // [fraction][tap]
  std::vector<uint16_t> table_;
};

}  // namespace vrw::oo
