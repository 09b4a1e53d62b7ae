#include "models/vogue/tlm/unit_pipeline.h"

#include <algorithm>

#include "models/vogue/rtl_models/timing.h"

namespace vrw::tlmc::vogue {

using namespace vrw::rtl::vogue;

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

namespace {
CometParams comet_params(const VogueParams& p) {
  CometParams cp;
  cp.accum_bits = p.widths.accum_bits, cp.alpha_bits = p.widths.alpha_bits;
  return cp;
}
}  // namespace

UnitPipeline::UnitPipeline(const VogueParams& p, VoluMemTarget& mem, std::array<int, 3> origin)
    : p_(p), mem_(mem), origin_(origin), comet_(comet_params(p)) {
  for (int a = 0; a < 7; ++a)
    for (int n = 0; n < 8; ++n) {
      access_offset(a, n, off_[a][n]);
      slot_[a][n] = window_index(off_[a][n][0], off_[a][n][1], off_[a][n][2]);
    }
}

void UnitPipeline::configure(const VogueFrame& f, std::vector<int32_t>& fb) {
  dp_ = unit_datapath(p_, f);
  comet_.configure(dp_.mf);
  fb_ = fb.data();
  A_ = gradient_accesses(f.gradient);
  occ_ = rex_occupancy(A_, p_.stencil_corners_per_clock);
  D_ = p_.rex_windows;
  off_lo_ = 0, off_hi_ = 1;
  for (int a = 0; a < A_; ++a)
    for (int n = 0; n < 8; ++n) {
      for (int q = 0; q < 8; ++q)
        lane_[q][a * 8 + n] = {mem_.offset(q, off_[a][n][0], off_[a][n][1], off_[a][n][2]), slot_[a][n]};
      for (int d = 0; d < 3; ++d)
        off_lo_ = std::min(off_lo_, off_[a][n][d]), off_hi_ = std::max(off_hi_, off_[a][n][d]);
    }
  pipe_ = uint64_t(kRexLatency + kLutLatency + p_.colossus_units * kColossusLatency + kCometLatency);
  value_only_ = f.projection == Projection::kMip || f.projection == Projection::kWeightedSum;
  composite_ = f.projection == Projection::kComposite;
  prev_ = 1, mem_end_ = 0, rex_next_ = 0, last_c_ = 0, seg_c_ = 0, point_ = 0;
  pops_.assign(size_t(D_), 0);
  st_ = PipelineStats{};
}

UnitPipeline::End UnitPipeline::run(const RayEntry& ray, Segment& s, uint64_t ready, const Box* box, int base_out[3]) {
  const FixedPointConfig& w = p_.widths;
  const int F = w.pos_frac_bits, W = w.weight_bits, vshift = 16 - w.voxel_bits;
  const int64_t fmask = (int64_t(1) << F) - 1;
  const uint64_t D = uint64_t(D_), occ = uint64_t(occ_);
  int64_t P[3] = {s.P[0], s.P[1], s.P[2]}, cue = s.cue;
  uint64_t present = ready + kAsqRaySetupCycles;  // the ASQ presents the segment's first access here
  bool stopped = false;
  uint64_t stop_seen = 0;  // the ASQ sees COMET's report at this edge
  size_t slot = size_t(point_ % D);
  VoxelAccess acc;
  int32_t win[64] = {};
  rtl::vogue::ShadedSample sh;  // reused: every field COMET reads is written per point
  End end = End::kRayDone;
  int k = s.k;
  uint64_t mem_wait = 0;  // a local: the compiler keeps it in a register across the stores
  for (; k < ray.count; ++k) {
    // Credit: the window of point - D left REX's FIFO at its pop edge; the ASQ sees it one later.
    const uint64_t credit = point_ >= D ? pops_[slot] + 1 : 0;
    const uint64_t pres = std::max(present, credit);
    st_.credit_wait_cycles += pres - present;
    const uint64_t rdy0 = pres + 1;
    // Early termination: the ASQ drops the ray at a point boundary if it saw the report before
    // this point's first access was taken.
    if (stopped && stop_seen + 1 <= std::max(rdy0, mem_end_)) {
      end = End::kStopped;
      break;
    }
    int base[3];
    for (int a = 0; a < 3; ++a) base[a] = int(P[a] >> F);
    if (box && k > s.k) {
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        const int b = std::clamp(base[a], 0, box->dims[size_t(a)] - 1);
        inside = inside && b >= box->lo[size_t(a)] && b < box->hi[size_t(a)];
      }
      if (!inside) {
        end = stopped ? End::kStopped : End::kLeft;  // a ray COMET has ended is not handed on
        if (!stopped && base_out)
          for (int a = 0; a < 3; ++a) base_out[a] = base[a];
        break;
      }
    }
    SampleTag tag;
    for (int a = 0; a < 3; ++a) tag.w[a] = int32_t((P[a] & fmask) >> (F - W)), tag.P[a] = P[a];
    tag.ray = s.ray, tag.pixel = ray.pixel, tag.k = k, tag.last = k == ray.count - 1, tag.cue = cue;
    const int lx = base[0] - origin_[0], ly = base[1] - origin_[1], lz = base[2] - origin_[2];
    uint64_t t = 0, mend = 0, rdy = rdy0;
    if (mem_.parity() && mem_.inside(lx, ly, lz, off_lo_, off_hi_)) {
      const uint16_t* d = mem_.voxels() + mem_.index(lx, ly, lz);
      const Lane* lane = lane_[(lx & 1) | (ly & 1) << 1 | (lz & 1) << 2];
      if (A_ == 1)  // the fast mode: eight lanes, unrolled
        for (int i = 0; i < 8; ++i) win[lane[i].slot] = int32_t(d[lane[i].at] >> vshift);
      else
        for (int i = 0, n = 8 * A_; i < n; ++i) win[lane[i].slot] = int32_t(d[lane[i].at] >> vshift);
      for (int a = 0; a < A_; ++a) {
        const VoluMemTarget::Served sv = mem_.serve_inside(rdy);
        t = sv.start, mend = sv.end;
        mem_wait += t - rdy;
        rdy = t + 1;
      }
    } else {
      for (int a = 0; a < A_; ++a) {
        for (int n = 0; n < 8; ++n)
          acc.x[n] = lx + off_[a][n][0], acc.y[n] = ly + off_[a][n][1], acc.z[n] = lz + off_[a][n][2];
        const VoluMemTarget::Served sv = mem_.serve(acc, rdy);
        t = sv.start, mend = sv.end;
        mem_wait += t - rdy;
        rdy = t + 1;
        for (int n = 0; n < 8; ++n) win[slot_[a][n]] = int32_t(acc.v[n] >> vshift);
      }
    }
    mem_end_ = mend;
    st_.accesses += uint64_t(A_);
    ++st_.points;
    // REX: the window is complete one edge after the last octet, taken when the unit is free.
    const uint64_t pop = std::max(mend + 2, rex_next_);
    rex_next_ = pop + occ;
    st_.rex_busy_cycles += occ;
    pops_[slot] = pop;
    ++point_;
    if (++slot == D) slot = 0;
    const uint64_t c = pop + occ - 1 + pipe_;  // COMET's edge for this sample
    last_c_ = c, seg_c_ = c;
    // The data path (skipping what COMET does not read; see the header).
    if (comet_.ended(s.ray)) {
      sh.r.tag = tag;
    } else {
      rex_reconstruct(dp_.rp, dp_.rf, win, tag, sh.r, value_only_);
      if (!value_only_) {
        lut_classify_into(dp_.lp, dp_.lf, sh);
        if (composite_ ? sh.alpha != 0 : sh.opaque)
          for (const auto& cp : dp_.cps) colossus_shade(cp, dp_.cf, sh);
      }
    }
    PixelWrite px;
    bool stop = false;
    if (comet_.accept(sh, px, stop)) {
      for (int q = 0; q < 4; ++q) fb_[size_t(px.pixel) * 4 + size_t(q)] = px.rgba[q];
      if (stop) stopped = true, stop_seen = c + 1;
    }
    present = t;  // the last access's edge: the next point is presented there
    prev_ = t;
    for (int a = 0; a < 3; ++a) P[a] += ray.dp[size_t(a)];
    cue += ray.dcue;
  }
  st_.memory_wait_cycles += mem_wait;
  if (end == End::kStopped) {
    prev_ = std::max(stop_seen, present);
    ++st_.terminated_rays;
    st_.points_skipped += uint64_t(ray.count - k);
  }
  s.k = k, s.cue = cue;
  for (int a = 0; a < 3; ++a) s.P[a] = P[a];
  return end;
}

}  // namespace vrw::tlmc::vogue
