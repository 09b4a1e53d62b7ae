#include "models/vogue/rtl_models/comet.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void CometParams::validate(const std::string& who) const {
  check_range(who, "accum_bits", accum_bits, 8, 24);
  check_range(who, "alpha_bits", alpha_bits, 2, accum_bits);
}

void CometCore::configure(const CometFrame& f) {
  f_ = f;
  cur_ray_ = -1;
  finished_ = false;
  stats = CometStats{};
}

bool CometCore::accept(const ShadedSample& s, PixelWrite& px, bool& stop) {
  const SampleTag& t = s.r.tag;
  const int AB = p_.accum_bits;
  const int64_t one_a = int64_t(1) << AB;
  stop = false;
  ++stats.samples;
  if (t.ray != cur_ray_) {
    cur_ray_ = t.ray;
    finished_ = false;
    C_[0] = C_[1] = C_[2] = A_ = smax_ = 0;
    xsum_ = 0;
  }
  if (finished_) {
    ++stats.discarded;
    return false;
  }
  switch (f_.projection) {
    case Projection::kMip:
      smax_ = std::max(smax_, s.r.S);
      break;
    case Projection::kWeightedSum:
      xsum_ += uint64_t(s.r.S);
      break;
    case Projection::kComposite:
      if (s.alpha != 0) {
        ++stats.composited;
        const int64_t a = int64_t(s.alpha) << (AB - p_.alpha_bits);
        const int64_t w = ((one_a - A_) * a + (one_a >> 1)) >> AB;
        for (int q = 0; q < 3; ++q) C_[q] += (w * s.c[q] + (one_a >> 1)) >> AB;
        A_ += w;
        if (A_ >= f_.ert) stop = true, ++stats.early_terminated;
      }
      break;
    case Projection::kFirstOpaque:
    case Projection::kLastOpaque:
      if (s.opaque) {
        ++stats.composited;
        for (int q = 0; q < 3; ++q) C_[q] = s.c[q];
        A_ = one_a;
        if (f_.projection == Projection::kFirstOpaque) stop = true, ++stats.opaque_stops;
      }
      break;
  }
  if (!stop && !t.last) return false;
  finished_ = true;
  px.pixel = t.pixel;
  if (f_.projection == Projection::kMip) {
    for (int q = 0; q < 3; ++q) px.rgba[q] = int32_t(smax_);
    px.rgba[3] = int32_t(one_a);
  } else if (f_.projection == Projection::kWeightedSum) {
    const int64_t x = int64_t(std::min<uint64_t>(uint64_t(one_a), (xsum_ * f_.xray_scale) >> 32));
    for (int q = 0; q < 3; ++q) px.rgba[q] = int32_t(x);
    px.rgba[3] = int32_t(one_a);
  } else {
    for (int q = 0; q < 3; ++q) px.rgba[q] = int32_t(C_[q]);
    px.rgba[3] = int32_t(A_);
  }
  ++stats.pixels;
  if (t.last) stop = false;  // ended at its last sample anyway: nothing to tell the ASQ
  return true;
}

COMET::COMET(sc_core::sc_module_name name, const CometParams& p) : ClockedBlock(name), core_(p) {
  p.validate(this->name());
  on_clock(&COMET::tick);
}

void COMET::configure(const CometFrame& f) { core_.configure(f); }

void COMET::tick() {
  if (rst.read()) {
    px_valid.write(false);
    term_valid.write(false);
    return;
  }
  bool pv = false, tv = false;
  if (in_valid.read()) {
    bool stop = false;
    if (core_.accept(in.read(), px_reg_, stop)) {
      px.write(px_reg_);
      pv = true;
      if (stop) {
        term_ray.write(px_reg_.pixel >= 0 ? in.read().r.tag.ray : -1);
        tv = true;
      }
    }
  }
  px_valid.write(pv);
  term_valid.write(tv);
  retired.write(core_.stats.samples);
}

void COMET::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(px_valid, n + ".px_valid");
  tf.trace(term_valid, n + ".term_valid");
  tf.trace(term_ray, n + ".term_ray");
  if (!tf.file()) return;
  sc_trace(tf.file(), px_reg_, n + ".px");
  const int64_t* C = core_.accumulated_colour();
  for (int q = 0; q < 3; ++q) sc_core::sc_trace(tf.file(), C[q], n + ".C" + "rgb"[q]);
}

}  // namespace vrw::rtl::vogue
