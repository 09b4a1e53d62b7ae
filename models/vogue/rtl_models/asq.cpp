#include "models/vogue/rtl_models/asq.h"

#include "models/vogue/rtl_models/timing.h"
#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void AsqParams::validate(const std::string& who) const {
  check_range(who, "pos_frac_bits", pos_frac_bits, 4, 24);
  check_range(who, "weight_bits", weight_bits, 1, pos_frac_bits);
  check_range(who, "REX window credits", windows, 1, 64);
}

ASQ::ASQ(sc_core::sc_module_name name, const AsqParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  on_clock(&ASQ::tick);
}

void ASQ::configure(int accesses, std::vector<RayEntry> rays) {
  if (accesses != 1 && accesses != 4 && accesses != 7)
    throw param_error(std::string(name()) + ": accesses per point " + std::to_string(accesses) + " must be 1, 4 or 7");
  accesses_ = accesses;
  rays_ = std::move(rays);
}

void ASQ::load_ray() {
  const RayEntry& r = rays_[size_t(ray_)];
  for (int a = 0; a < 3; ++a) P_[a] = r.p0[size_t(a)];
  cue_ = r.cue0;
  k_ = 0;
  a_ = 0;
  terminate_ = false;
  ++stats_.rays;
  stats_.setup_cycles += kAsqRaySetupCycles;
}

void ASQ::next_ray() {
  if (++ray_ >= int(rays_.size()))
    state_ = kDone;
  else
    state_ = kLoad;
}

void ASQ::build(AccessReq& r) const {
  const int F = p_.pos_frac_bits, W = p_.weight_bits;
  const int64_t mask = (int64_t(1) << F) - 1;
  const RayEntry& ray = rays_[size_t(ray_)];
  int base[3];
  for (int a = 0; a < 3; ++a) {
    base[a] = int(P_[a] >> F);  // floor (arithmetic shift)
    r.tag.w[a] = int32_t((P_[a] & mask) >> (F - W));
    r.tag.P[a] = P_[a];
  }
  r.tag.ray = ray_;
  r.tag.pixel = ray.pixel;
  r.tag.k = k_;
  r.tag.last = k_ == ray.count - 1;
  r.tag.cue = cue_;
  r.access = a_;
  for (int n = 0; n < 8; ++n) {
    int d[3];
    access_offset(a_, n, d);
    r.x[n] = base[0] + d[0];
    r.y[n] = base[1] + d[1];
    r.z[n] = base[2] + d[2];
  }
}

void ASQ::tick() {
  if (rst.read()) {
    state_ = kIdle;
    valid_ = false;
    req_valid.write(false);
    done.write(false);
    return;
  }
  const bool took = valid_ && req_ready.read();
  if (win_free.read()) ++credits_;
  if (term_valid.read() && state_ == kIssue && term_ray.read() == ray_) terminate_ = true;
  if (start.read()) {
    stats_ = AsqStats{};
    ray_ = 0;
    credits_ = p_.windows;
    state_ = rays_.empty() ? kDone : kLoad;
  } else if (took) {
    ++stats_.accesses;
    if (a_ == 0) --credits_, ++stats_.points;
    if (++a_ == accesses_) {
      a_ = 0;
      ++k_;
      for (int a = 0; a < 3; ++a) P_[a] += rays_[size_t(ray_)].dp[size_t(a)];
      cue_ += rays_[size_t(ray_)].dcue;
      if (k_ == rays_[size_t(ray_)].count) next_ray();
    }
  } else if (valid_) {
    ++stats_.memory_stall_cycles;
  }
  valid_ = false;
  if (state_ == kIssue && a_ == 0 && terminate_) {
    ++stats_.terminated_rays;
    stats_.points_skipped += uint64_t(rays_[size_t(ray_)].count - k_);
    next_ray();
  }
  if (state_ == kLoad) {
    load_ray();  // the setup clock: no request
    state_ = kIssue;
  } else if (state_ == kIssue) {
    if (a_ == 0 && credits_ == 0) {
      ++stats_.credit_stall_cycles;
    } else {
      build(out_);
      valid_ = true;
    }
  }
  if (state_ == kLoad || state_ == kIssue) ++stats_.busy_cycles;
  req_valid.write(valid_);
  if (valid_) req.write(out_);
  done.write(state_ == kDone);
  points_issued.write(stats_.points);
}

void ASQ::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(start, n + ".start");
  tf.trace(req_valid, n + ".req_valid");
  tf.trace(req_ready, n + ".req_ready");
  tf.trace(win_free, n + ".win_free");
  tf.trace(term_valid, n + ".term_valid");
  tf.trace(term_ray, n + ".term_ray");
  tf.trace(done, n + ".done");
  if (tf.file()) {
    sc_trace(tf.file(), out_, n + ".req");  // the request register
    sc_core::sc_trace(tf.file(), state_, n + ".state");
    sc_core::sc_trace(tf.file(), credits_, n + ".credits");
    sc_core::sc_trace(tf.file(), ray_, n + ".ray");
    sc_core::sc_trace(tf.file(), k_, n + ".k");
    sc_core::sc_trace(tf.file(), a_, n + ".access");
  }
}

}  // namespace vrw::rtl::vogue
