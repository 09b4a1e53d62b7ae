// VIRIM's interpolator: the weighted sum of the eight densities (the golden's stage 6),
//   rho = min(2^density_bits - 1, (sum w_n * D_n + 2^(weight_bits-2)) >> (weight_bits-1)),
// and 0 for a location flagged outside the data cube (kCentres).
#pragma once
#include <cstdint>

#include "models/virim/rtl_models/pipe_stage.h"
#include "models/virim/rtl_models/types.h"

namespace vrw::rtl::virim {

class Interpolator : public PipeStage<Weighted, uint16_t> {
 public:
  Interpolator(sc_core::sc_module_name name, int weight_bits = 16, int density_bits = 16);
  static uint16_t interpolate(const Weighted& in, int weight_bits, int density_bits);
  void trace(vrw::sc::VcdTrace& tf) const { trace_ports(tf, name()); }

 private:
  bool process(const Weighted& in, uint16_t& out) override;
  int wb_, db_;
};

}  // namespace vrw::rtl::virim
