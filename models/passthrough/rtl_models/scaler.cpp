#include "models/passthrough/rtl_models/scaler.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::passthrough {

void ScalerParams::validate(const std::string& who) const { check_range(who, "lanes", lanes, 1, 64); }

namespace {
const ScalerParams& validated(const ScalerParams& p, const char* who) {
  p.validate(who);
  return p;
}
}  // namespace

Scaler::Scaler(sc_core::sc_module_name name, const ScalerParams& p)
    : ClockedBlock(name),
      p_(validated(p, this->name())),
      q_(LaneVec<uint16_t>(size_t(p.lanes))),
      out_reg_(size_t(p.lanes)) {
  out_data.initialize(out_reg_);
  on_clock(&Scaler::tick);
}

void Scaler::tick() {
  if (rst.read()) {
    q_.clear();
    in_ready.write(false);
    out_valid.write(false);
    return;
  }
  if (!q_.empty() && out_valid.read() && out_ready.read()) q_.pop();
  if (in_valid.read() && in_ready.read()) {
    const auto& in = in_data.read();
    check_lanes(in, size_t(p_.lanes), name());
    auto& slot = q_.back_slot();
    for (size_t i = 0; i < in.size(); ++i)
      slot[i] = uint16_t(std::min<uint64_t>(65535, (uint64_t(in[i]) * f_.gain) >> f_.shift));
    q_.push();
    ++stats_.words;
  }
  if (q_.full()) ++stats_.output_full_cycles;
  in_ready.write(!q_.full());
  out_valid.write(!q_.empty());
  if (!q_.empty()) {
    out_reg_ = q_.front();
    out_data.write(out_reg_);
  }
}

void Scaler::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(in_ready, n + ".in_ready");
  tf.trace(out_valid, n + ".out_valid");
  tf.trace(out_ready, n + ".out_ready");
  trace_lanes(tf, out_reg_, n + ".out_data");
}

}  // namespace vrw::rtl::passthrough
