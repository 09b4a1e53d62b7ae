#include "models/vogue/tlm/unit_model.h"

#include <tlm_utils/tlm_quantumkeeper.h>

#include <algorithm>
#include <chrono>

#include "models/vogue/rtl_models/timing.h"
#include "models/vogue/tlm/volumem_target.h"
#include "tlm/common/resource.h"

namespace vrw::tlmc::vogue {

using namespace vrw::rtl::vogue;

UnitModel::UnitModel(sc_core::sc_module_name name, const VogueParams& p) : sc_module(name), p_(p) {
  p_.validate(this->name());
  CometParams cp;
  cp.accum_bits = p_.widths.accum_bits, cp.alpha_bits = p_.widths.alpha_bits;
  comet_ = std::make_unique<CometCore>(cp);
  SC_THREAD(run);
}

void UnitModel::configure(const VogueFrame& f, std::vector<RayEntry> rays) {
  if (f.num_lights > p_.colossus_units)
    throw param_error(std::string(name()) + ": " + std::to_string(f.num_lights) +
                      " lights need as many COLOSSUS units");
  f_ = f;
  rays_ = std::move(rays);
  configured_ = true;
}

UnitDatapath unit_datapath(const VogueParams& p, const VogueFrame& f) {
  const FixedPointConfig& w = p.widths;
  const int U = p.colossus_units;
  UnitDatapath dp;
  auto& [rp, rf, lp, lf, cf, cps, mf] = dp;
  rp.voxel_bits = w.voxel_bits, rp.weight_bits = w.weight_bits, rp.grad_bits = w.grad_bits;
  rf.gradient = f.gradient, rf.axis_scale = f.axis_scale;
  lp.voxel_bits = w.voxel_bits, lp.lut_value_bits = w.lut_value_bits, lp.lut_grad_bits = w.lut_grad_bits;
  lf.grad_index_scale = f.grad_index_scale, lf.alpha = f.alpha, lf.opaque = f.opaque, lf.rgb = f.rgb, lf.ks = f.ks;
  cf.shading = f.shading, cf.ka = f.ka, cf.kd = f.kd, cf.num_lights = f.num_lights, cf.light_pos = f.light_pos;
  cf.light_intensity = f.light_intensity, cf.perspective = f.perspective, cf.view_vec = f.view_vec;
  cf.eye_pos = f.eye_pos, cf.world_scale = f.world_scale, cf.depth_cue = f.depth_cue, cf.spec_pow = f.spec_pow;
  cps.resize(static_cast<size_t>(U));
  for (int i = 0; i < U; ++i) {
    cps[size_t(i)].index = i, cps[size_t(i)].last = i == U - 1;
    cps[size_t(i)].normal_bits = w.normal_bits, cps[size_t(i)].accum_bits = w.accum_bits;
    cps[size_t(i)].color_bits = w.color_bits, cps[size_t(i)].ks_bits = w.ks_bits;
  }
  mf.projection = f.projection, mf.ert = f.ert, mf.xray_scale = f.xray_scale;
  return dp;
}

void UnitModel::run() {
  if (!configured_) return;
  const auto wall0 = std::chrono::steady_clock::now();
  const FixedPointConfig& w = p_.widths;
  const int D = p_.rex_windows, A = gradient_accesses(f_.gradient);
  const int occ = rex_occupancy(A, p_.stencil_corners_per_clock);
  const int U = p_.colossus_units;
  const uint64_t pipe = uint64_t(kRexLatency + kLutLatency + U * kColossusLatency + kCometLatency);
  const sc_core::sc_time T(1e6 / p_.clock_mhz, sc_core::SC_PS);
  // The blocks' arithmetic, configured as the pin-level unit configures them at start.
  RexParams rp;
  rp.voxel_bits = w.voxel_bits, rp.weight_bits = w.weight_bits, rp.grad_bits = w.grad_bits;
  RexFrame rf;
  rf.gradient = f_.gradient, rf.axis_scale = f_.axis_scale;
  LutParams lp;
  lp.voxel_bits = w.voxel_bits, lp.lut_value_bits = w.lut_value_bits, lp.lut_grad_bits = w.lut_grad_bits;
  LutFrame lf;
  lf.grad_index_scale = f_.grad_index_scale, lf.alpha = f_.alpha, lf.opaque = f_.opaque, lf.rgb = f_.rgb, lf.ks = f_.ks;
  ColossusFrame cf;
  cf.shading = f_.shading, cf.ka = f_.ka, cf.kd = f_.kd, cf.num_lights = f_.num_lights, cf.light_pos = f_.light_pos;
  cf.light_intensity = f_.light_intensity, cf.perspective = f_.perspective, cf.view_vec = f_.view_vec;
  cf.eye_pos = f_.eye_pos, cf.world_scale = f_.world_scale, cf.depth_cue = f_.depth_cue, cf.spec_pow = f_.spec_pow;
  std::vector<ColossusParams> cps(static_cast<size_t>(U));
  for (int i = 0; i < U; ++i) {
    cps[size_t(i)].index = i, cps[size_t(i)].last = i == U - 1;
    cps[size_t(i)].normal_bits = w.normal_bits, cps[size_t(i)].accum_bits = w.accum_bits;
    cps[size_t(i)].color_bits = w.color_bits, cps[size_t(i)].ks_bits = w.ks_bits;
  }
  CometFrame mf;
  mf.projection = f_.projection, mf.ert = f_.ert, mf.xray_scale = f_.xray_scale;
  comet_->configure(mf);
  fb_.assign(size_t(f_.width) * size_t(f_.height) * 4, 0);

  tlm_utils::tlm_quantumkeeper qk;
  qk.reset();
  tlm::tlm_generic_payload tx;
  auto* stampp = new CycleStamp;  // owned by the payload (freed by its destructor)
  tx.set_extension(stampp);
  CycleStamp& stamp = *stampp;
  VoxelAccess acc;
  int32_t win[64] = {};
  const int F = w.pos_frac_bits, W = w.weight_bits, vshift = 16 - w.voxel_bits;
  const int64_t fmask = (int64_t(1) << F) - 1;
  // Edges counted from the start pulse (edge 0), as in the pin-level unit: the ASQ loads the
  // first ray at edge 1.
  uint64_t prev = 1;      // the ASQ's last accepted access (or ray skip): a ray loads there
  uint64_t mem_end = 0;   // VoluMem's port is free from this edge
  uint64_t rex_next = 0;  // REX's unit takes its next window at this edge or later
  uint64_t last_c = 0, point = 0;
  std::vector<uint64_t> pops(size_t(D), 0);  // REX pop edge of the last D points (credits)
  for (size_t r = 0; r < rays_.size(); ++r) {
    const RayEntry& ray = rays_[r];
    ++stats_.rays;
    int64_t P[3] = {ray.p0[0], ray.p0[1], ray.p0[2]}, cue = ray.cue0;
    uint64_t present = prev + kAsqRaySetupCycles;  // the ASQ presents the ray's first access here
    bool stopped = false;
    uint64_t stop_seen = 0;  // the ASQ sees COMET's report at this edge
    for (int k = 0; k < ray.count; ++k) {
      // Credit: the window of point - D left REX's FIFO at its pop edge; the ASQ sees it one later.
      const uint64_t credit = point >= uint64_t(D) ? pops[size_t(point % uint64_t(D))] + 1 : 0;
      const uint64_t pres = std::max(present, credit);
      stats_.credit_wait_cycles += pres - present;
      const uint64_t ready = pres + 1;
      const uint64_t t0 = std::max(ready, mem_end);
      // Early termination: the ASQ drops the ray at a point boundary if it saw the report
      // before this point's first access was taken.
      if (stopped && stop_seen + 1 <= t0) {
        prev = std::max(stop_seen, present);
        ++stats_.terminated_rays;
        stats_.points_skipped += uint64_t(ray.count - k);
        break;
      }
      SampleTag tag;
      int base[3];
      for (int a = 0; a < 3; ++a) {
        base[a] = int(P[a] >> F);
        tag.w[a] = int32_t((P[a] & fmask) >> (F - W));
        tag.P[a] = P[a];
      }
      tag.ray = int32_t(r), tag.pixel = ray.pixel, tag.k = k, tag.last = k == ray.count - 1, tag.cue = cue;
      uint64_t t = 0, end = 0, rdy = ready;
      for (int a = 0; a < A; ++a) {
        for (int n = 0; n < 8; ++n) {
          int d[3];
          access_offset(a, n, d);
          acc.x[n] = base[0] + d[0], acc.y[n] = base[1] + d[1], acc.z[n] = base[2] + d[2];
        }
        stamp.ready = rdy;
        tx.set_command(tlm::TLM_READ_COMMAND);
        tx.set_address(kAccess);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(&acc));
        tx.set_data_length(unsigned(sizeof acc));
        tx.set_streaming_width(unsigned(sizeof acc));
        tx.set_byte_enable_ptr(nullptr);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        volumem->b_transport(tx, delay);
        if (tx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": VoluMem access failed");
        ++stats_.transactions;
        t = stamp.start, end = stamp.end;
        stats_.memory_wait_cycles += t - rdy;
        mem_end = end;
        rdy = t + 1;
        for (int n = 0; n < 8; ++n) {
          int d[3];
          access_offset(a, n, d);
          win[window_index(d[0], d[1], d[2])] = int32_t(acc.v[n] >> vshift);
        }
      }
      stats_.accesses += uint64_t(A);
      ++stats_.points;
      // REX: the window is complete one edge after the last octet, taken when the unit is free.
      const uint64_t pop = std::max(end + 2, rex_next);
      rex_next = pop + uint64_t(occ);
      stats_.rex_busy_cycles += uint64_t(occ);
      pops[size_t(point % uint64_t(D))] = pop;
      ++point;
      const uint64_t c = pop + uint64_t(occ - 1) + pipe;  // COMET's edge for this sample
      last_c = c;
      // The data path.
      RexSample rs;
      rex_reconstruct(rp, rf, win, tag, rs);
      ShadedSample s = lut_classify(lp, lf, rs);
      for (const auto& cp : cps) colossus_shade(cp, cf, s);
      PixelWrite px;
      bool stop = false;
      if (comet_->accept(s, px, stop)) {
        for (int q = 0; q < 4; ++q) fb_[size_t(px.pixel) * 4 + size_t(q)] = px.rgba[q];
        if (stop) stopped = true, stop_seen = c + 1;
      }
      present = t;  // the last access's edge: the next point is presented there
      prev = t;
      for (int a = 0; a < 3; ++a) P[a] += ray.dp[size_t(a)];
      cue += ray.dcue;
    }
    qk.set(T * double(prev) - sc_core::sc_time_stamp());
    if (qk.need_sync()) qk.sync(), ++stats_.syncs;
  }
  stats_.frame_cycles = std::max(prev, last_c) + 1;
  qk.set(T * double(stats_.frame_cycles) - sc_core::sc_time_stamp());
  qk.sync();
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  done_ = true;
}

}  // namespace vrw::tlmc::vogue
