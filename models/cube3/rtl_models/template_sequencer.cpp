#include "models/cube3/rtl_models/template_sequencer.h"

namespace vrw::rtl::cube3 {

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

bool TemplateSequencer::next_beam() {
  for (;;) {
    if (++t_ == n_) {
      t_ = 0;
      if (++j_ > f_.last_prp) return false;
    }
    const int w = j_ + f_.tw[size_t(t_)];
    if (w >= 0 && w < f_.dims[1] && t_ < f_.dims[2]) return true;
  }
}

void TemplateSequencer::drive() {
  const int w = j_ + f_.tw[size_t(t_)];
  int c[3];
  c[f_.vol_axis[1]] = f_.flip[1] ? f_.dims[1] - 1 - w : w;
  c[f_.vol_axis[2]] = f_.flip[2] ? f_.dims[2] - 1 - t_ : t_;
  const int ax = f_.vol_axis[0];
  req_axis.write(ax);
  req_c0.write(c[ax == 0 ? 1 : 0]);
  req_c1.write(c[ax == 2 ? 1 : 2]);
  BeamTag tag;
  tag.prp = j_;
  tag.row = t_;
  tag.shift = -f_.tu[size_t(t_)] - f_.col0;
  tag.reverse = f_.flip[0];
  // Last beam of its PRP: no later slice of this PRP is inside the volume.
  tag.last = true;
  for (int t = t_ + 1; t < n_; ++t) {
    const int ww = j_ + f_.tw[size_t(t)];
    if (ww >= 0 && ww < f_.dims[1] && t < f_.dims[2]) {
      tag.last = false;
      break;
    }
  }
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
    j_ = f_.first_prp;
    t_ = -1;
    done.write(false);
    pending_ = next_beam();
    if (pending_)
      drive();
    else
      running_ = false, done.write(true);
  } else if (pending_ && req_valid.read() && req_ready.read()) {
    ++issued_;
    pending_ = next_beam();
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
