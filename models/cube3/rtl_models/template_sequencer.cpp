#include "models/cube3/rtl_models/template_sequencer.h"

#include <algorithm>

namespace vrw::rtl::cube3 {

FetchRegion fetch_region_from_string(const std::string& s) {
  if (s == "cfb") return FetchRegion::kCfb;
  if (s == "data") return FetchRegion::kData;
  throw param_error("cube3: fetch region must be cfb or data, not '" + s + "'");
}

const char* to_string(FetchRegion f) { return f == FetchRegion::kCfb ? "cfb" : "data"; }

BeamSweep::BeamSweep(const SequencerFrame& f, int n) : f_(&f), n_(n) {
  if (f.fetch == FetchRegion::kData) {
    j0_ = f.first_prp, j1_ = f.last_prp;
    t0_ = 0, t1_ = f.dims[2] - 1;
    w0_ = 0, w1_ = f.dims[1] - 1;
  } else {
    t0_ = f.flip[2] ? f.dims[2] - n : 0, t1_ = t0_ + n - 1;
    w0_ = f.flip[1] ? f.dims[1] - n : 0, w1_ = w0_ + n - 1;
    // Tw is non-decreasing from Tw = 0: the PRPs with a CFB row in some slice.
    j0_ = std::min(f.first_prp, w0_ - tw(t1_)), j1_ = std::max(f.last_prp, w1_ - tw(t0_));
  }
  j_ = j0_, t_ = t0_ - 1;
  if (f.perspective) j_ = f.first_prp, t_ = 0, ph_ = -1;
}

void BeamSweep::request(SweepBeam& b) const {
  int c[3];
  c[f_->vol_axis[1]] = f_->flip[1] ? f_->dims[1] - 1 - b.w : b.w;
  c[f_->vol_axis[2]] = f_->flip[2] ? f_->dims[2] - 1 - b.t : b.t;
  b.axis = f_->vol_axis[0];
  b.c0 = c[b.axis == 0 ? 1 : 0];
  b.c1 = c[b.axis == 2 ? 1 : 2];
}

bool BeamSweep::next(SweepBeam& b) {
  if (f_->perspective) return next_perspective(b);
  for (;;) {
    if (++t_ > t1_) {
      t_ = t0_;
      if (++j_ > j1_) return false;
    }
    const int w = j_ + tw(t_);
    if (w < w0_ || w > w1_) continue;
    b.prp = j_, b.t = t_, b.w = w;
    b.discard = !is_data(j_, t_, w);
    request(b);
    return true;
  }
}

bool BeamSweep::next_perspective(SweepBeam& b) {
  const int n = n_;
  const int tlo = f_->flip[2] ? f_->dims[2] - n : 0, wlo = f_->flip[1] ? f_->dims[1] - n : 0;
  if (fetched_.empty()) fetched_.assign(size_t(n) * size_t(n), 0);
  while (!tail_) {
    if (++ph_ > 1) {
      ph_ = 0;
      if (++t_ >= f_->dims[2]) {
        t_ = 0;
        if (++j_ >= f_->last_prp) {
          tail_ = true;
          break;
        }
      }
    }
    const int64_t r = f_->row_of(j_, t_), w = r + ph_;
    if (ph_ == 0 && j_ > f_->first_prp && r <= f_->row_of(j_ - 1, t_) + 1) continue;  // held: the row above's bottom
    if (w < 0 || w >= f_->dims[1]) continue;
    b.prp = j_, b.t = t_, b.w = int(w), b.discard = false;
    fetched_[size_t(w - wlo) * size_t(n) + size_t(t_ - tlo)] = 1;
    request(b);
    return true;
  }
  if (f_->fetch == FetchRegion::kData) return false;
  while (++tail_i_ < n * n) {
    if (fetched_[size_t(tail_i_)]) continue;
    b.prp = f_->last_prp, b.w = wlo + tail_i_ / n, b.t = tlo + tail_i_ % n, b.discard = true;
    request(b);
    return true;
  }
  return false;
}

uint64_t BeamSweep::count() const {
  BeamSweep s(*f_, n_);
  SweepBeam b;
  uint64_t c = 0;
  while (s.next(b)) ++c;
  return c;
}

TemplateSequencer::TemplateSequencer(sc_core::sc_module_name name, int n) : ClockedBlock(name), n_(n) {
  if (n < 2) throw param_error(std::string(this->name()) + ": n must be at least 2");
  on_clock(&TemplateSequencer::tick);
}

void TemplateSequencer::configure(const SequencerFrame& f) {
  if (int(f.tu.size()) != n_ || int(f.tw.size()) != n_)
    throw param_error(std::string(name()) + ": templates must have n entries");
  if (f.last_prp < f.first_prp) throw param_error(std::string(name()) + ": empty PRP range");
  for (int a = 0; a < 3; ++a)
    if (f.dims[size_t(a)] < 1 || f.dims[size_t(a)] > n_)
      throw param_error(std::string(name()) + ": volume extent " + std::to_string(f.dims[size_t(a)]) +
                        " does not fit the CFB (n = " + std::to_string(n_) + ")");
  f_ = f;
}

void TemplateSequencer::drive() {
  req_axis.write(beam_.axis);
  req_c0.write(beam_.c0);
  req_c1.write(beam_.c1);
  BeamTag tag;
  tag.prp = beam_.prp;
  tag.row = beam_.t;
  tag.shift = beam_.discard || f_.perspective ? 0 : -f_.tu[size_t(beam_.t)] - f_.col0;
  tag.wrow = beam_.w;
  tag.reverse = f_.flip[0];
  tag.discard = beam_.discard;
  // Last data beam of its PRP: no later slice of this PRP is inside the volume.
  tag.last = !beam_.discard && !f_.perspective;
  for (int t = beam_.t + 1; tag.last && t < n_; ++t)
    if (sweep_->is_data(beam_.prp, t, beam_.prp + f_.tw[size_t(t)])) tag.last = false;
  req_tag.write(tag);
}

void TemplateSequencer::tick() {
  if (rst.read()) {
    running_ = pending_ = false;
    req_valid.write(false);
    done.write(false);
    return;
  }
  if (start.read() && !running_ && !pending_) {
    running_ = true;
    sweep_ = std::make_unique<BeamSweep>(f_, n_);
    done.write(false);
    pending_ = sweep_->next(beam_);
    if (pending_)
      drive();
    else
      running_ = false, done.write(true);
  } else if (pending_ && req_valid.read() && req_ready.read()) {
    ++issued_;
    pending_ = sweep_->next(beam_);
    if (pending_) {
      drive();
    } else {
      running_ = false;
      done.write(true);
    }
  }
  req_valid.write(pending_);
}

void TemplateSequencer::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(start, n + ".start");
  tf.trace(req_valid, n + ".req_valid");
  tf.trace(req_ready, n + ".req_ready");
  tf.trace(req_axis, n + ".req_axis");
  tf.trace(req_c0, n + ".req_c0");
  tf.trace(req_c1, n + ".req_c1");
  tf.trace(req_tag, n + ".req_tag");
  tf.trace(done, n + ".done");
}

}  // namespace vrw::rtl::cube3
