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

ShadedSample lut_classify(const LutParams& p, const LutFrame& f, const RexSample& r) {
  const int ng = 1 << p.lut_grad_bits;
  ShadedSample s;
  s.r = r;
  s.vi = int32_t(r.S >> (p.voxel_bits - p.lut_value_bits));
  const int gi = int(std::min<uint64_t>(uint64_t(ng - 1), (uint64_t(r.mag) * uint64_t(f.grad_index_scale)) >> 24));
  const size_t li = size_t(s.vi) * size_t(ng) + size_t(gi);
  s.alpha = f.alpha[li];
  s.opaque = f.opaque[li] != 0;
  for (int q = 0; q < 3; ++q) s.rgb[q] = f.rgb[size_t(s.vi) * 3 + size_t(q)];
  s.ks = f.ks[size_t(s.vi)];
  return s;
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
