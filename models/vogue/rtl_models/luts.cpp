#include "models/vogue/rtl_models/luts.h"

#include <algorithm>

#include "models/vogue/rtl_models/timing.h"
#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void LutParams::validate(const std::string& who) const {
  check_range(who, "voxel_bits", voxel_bits, 4, 16);
  check_range(who, "lut_value_bits", lut_value_bits, 1, std::min(12, voxel_bits));
  check_range(who, "lut_grad_bits", lut_grad_bits, 1, 10);
}

LUTs::LUTs(sc_core::sc_module_name name, const LutParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  on_clock(&LUTs::tick);
}

void LUTs::configure(LutFrame f) {
  const size_t nv = size_t(1) << p_.lut_value_bits, ng = size_t(1) << p_.lut_grad_bits;
  if (f.alpha.size() != nv * ng || f.opaque.size() != nv * ng || f.rgb.size() != nv * 3 || f.ks.size() != nv)
    throw param_error(std::string(name()) + ": LUT sizes do not match lut_value_bits " +
                      std::to_string(p_.lut_value_bits) + " and lut_grad_bits " + std::to_string(p_.lut_grad_bits));
  f_ = std::move(f);
}

void LUTs::tick() {
  if (rst.read()) {
    q_.clear();
    out_valid.write(false);
    return;
  }
  ++edge_;
  if (in_valid.read()) {
    const ShadedSample s = lut_classify(p_, f_, in.read());
    ++stats_.lookups;
    stats_.transparent += s.alpha == 0;
    q_.emplace_back(edge_ + uint64_t(kLutLatency - 1), s);
  }
  bool ov = false;
  if (!q_.empty() && q_.front().first == edge_) {
    out_reg_ = q_.front().second;
    q_.pop_front();
    out.write(out_reg_);
    ov = true;
  }
  out_valid.write(ov);
}

void LUTs::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(out_valid, n + ".out_valid");
  if (tf.file()) sc_trace(tf.file(), out_reg_, n + ".out");
}

}  // namespace vrw::rtl::vogue
