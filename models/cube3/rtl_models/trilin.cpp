#include "models/cube3/rtl_models/trilin.h"
#include "models/cube3/rtl_models/lane_stage.h"

namespace vrw::rtl::cube3 {

void TrilinParams::validate(const std::string& who) const {
  if (n < 2) throw param_error(who + ": n must be at least 2");
  if (voxel_bits < 1 || voxel_bits > 16) throw param_error(who + ": voxel_bits must be 1..16");
  if (weight_bits < 1 || weight_bits > 16) throw param_error(who + ": weight_bits must be 1..16");
}

TRILIN::TRILIN(sc_core::sc_module_name name, const TrilinParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  prev_top_ = prev_bot_ = out_ = LaneVec<uint16_t>(size_t(p_.n));
  f_.fu.assign(size_t(p_.n), 0);
  f_.fw.assign(size_t(p_.n), 0);
  out_sample.initialize(out_);
  on_clock(&TRILIN::tick);
}

void TRILIN::configure(const TrilinFrame& f) {
  const int one = 1 << p_.weight_bits;
  if (int(f.fu.size()) != p_.n || int(f.fw.size()) != p_.n)
    throw param_error(std::string(name()) + ": templates must have n entries");
  for (int t = 0; t < p_.n; ++t)
    if (f.fu[size_t(t)] < 0 || f.fu[size_t(t)] >= one || f.fw[size_t(t)] < 0 || f.fw[size_t(t)] >= one)
      throw param_error(std::string(name()) + ": template fraction outside [0, 2^weight_bits)");
  f_ = f;
}

void TRILIN::tick() {
  if (rst.read()) {
    have_prev_ = false;
    out_valid.write(false);
    return;
  }
  bool valid = false;
  if (in_valid.read()) {
    const auto& top = in_top.read();
    const auto& bot = in_bottom.read();
    const int plane = in_plane.read(), col = in_col.read();
    if (f_.perspective && col > 0) {
      const auto& top2 = in_top2.read();
      const auto& bot2 = in_bottom2.read();
      const auto& FU = in_fu.read();
      const auto& FW = in_fw.read();
      const int W = p_.weight_bits, vs = 16 - p_.voxel_bits;
      const int64_t half = int64_t(1) << (W - 1);
      auto lerp = [&](int64_t a, int64_t b, int64_t w) { return a + (((b - a) * w + half) >> W); };
      for (int t = 0; t < p_.n; ++t) {
        const size_t l = size_t(t);
        const int64_t v00 = top[l] >> vs, v10 = top2[l] >> vs, v01 = bot[l] >> vs, v11 = bot2[l] >> vs;
        out_[l] = uint16_t(lerp(lerp(v00, v10, FU[l]), lerp(v01, v11, FU[l]), FW[l]));
      }
      const size_t l = size_t(lane_);
      l_v00_ = uint16_t(top[l] >> vs), l_v10_ = uint16_t(top2[l] >> vs);
      l_v01_ = uint16_t(bot[l] >> vs), l_v11_ = uint16_t(bot2[l] >> vs);
      l_fu_ = FU[l], l_fw_ = FW[l], l_out_ = out_[l];
      out_sample.write(out_);
      out_plane.write(plane);
      out_ray.write(col - 1);
      samples_ += uint64_t(p_.n);
      valid = true;
    } else if (!f_.perspective && col > 0 && have_prev_ && prev_plane_ == plane) {
      const int W = p_.weight_bits, vs = 16 - p_.voxel_bits;
      const int64_t half = int64_t(1) << (W - 1);
      auto lerp = [&](int64_t a, int64_t b, int64_t w) { return a + (((b - a) * w + half) >> W); };
      for (int t = 0; t < p_.n; ++t) {
        const int64_t v00 = prev_top_[size_t(t)] >> vs, v10 = top[size_t(t)] >> vs;
        const int64_t v01 = prev_bot_[size_t(t)] >> vs, v11 = bot[size_t(t)] >> vs;
        const int64_t fu = f_.fu[size_t(t)], fw = f_.fw[size_t(t)];
        out_[size_t(t)] = uint16_t(lerp(lerp(v00, v10, fu), lerp(v01, v11, fu), fw));
      }
      const size_t l = size_t(lane_);
      l_v00_ = uint16_t(prev_top_[l] >> vs), l_v10_ = uint16_t(top[l] >> vs);
      l_v01_ = uint16_t(prev_bot_[l] >> vs), l_v11_ = uint16_t(bot[l] >> vs);
      l_fu_ = f_.fu[l], l_fw_ = f_.fw[l], l_out_ = out_[l];
      out_sample.write(out_);
      out_plane.write(plane);
      out_ray.write(col - 1);
      samples_ += uint64_t(p_.n);
      valid = true;
    }
    // The current column is the left neighbour of the next ray.
    prev_top_ = top;
    prev_bot_ = bot;
    check_lanes(prev_top_, size_t(p_.n), name());
    have_prev_ = true;
    prev_plane_ = plane;
  }
  out_valid.write(valid);
}

void TRILIN::trace(vrw::sc::VcdTrace& tf, int lane, bool wide) {
  const std::string l = trace_lane_stage(tf, *this, lane, p_.n, lane_);
  const std::string n = name();
  tf.trace(in_plane, n + ".in_plane");
  tf.trace(in_col, n + ".in_col");
  if (wide) {
    trace_lanes(tf, prev_top_, n + ".left_top");
    trace_lanes(tf, prev_bot_, n + ".left_bottom");
    trace_lanes(tf, out_, n + ".out_sample");
  }
  tf.trace(l_v00_, l + ".v00");
  tf.trace(l_v10_, l + ".v10");
  tf.trace(l_v01_, l + ".v01");
  tf.trace(l_v11_, l + ".v11");
  tf.trace(l_fu_, l + ".fu");
  tf.trace(l_fw_, l + ".fw");
  tf.trace(l_out_, l + ".sample");
}

}  // namespace vrw::rtl::cube3
