#include "models/vogue/rtl_models/vogue.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void VogueParams::validate(const std::string& who) const {
  widths.validate();
  memory.validate(who + ".VoluMem");
  check_range(who, "frame width", width, 1, 8192);
  check_range(who, "frame height", height, 1, 8192);
  check_range(who, "COLOSSUS units", colossus_units, 1, 4);
  check_range(who, "REX window FIFO depth", rex_windows, 1, 64);
  check_range(who, "stencil corners per clock", stencil_corners_per_clock, 1, 8);
  check_range(who, "clock MHz", clock_mhz, 1e-3, 1e5);
  check_range(who, "samples per ray", max_count, 1, 1 << 24);
  check_range(who, "traced bank", trace_bank, 0, 7);
}

namespace {
sc_core::sc_time validated_period(const VogueParams& p, const std::string& who) {
  p.validate(who);
  return sc_core::sc_time(1e6 / p.clock_mhz, sc_core::SC_PS);
}
}  // namespace

Vogue::Vogue(sc_core::sc_module_name name, const VogueParams& p)
    : sc_module(name),
      clk("clk", validated_period(p, std::string(name))),
      p_(p),
      layout_(frame_layout(p.widths, p.width * p.height)),
      ray_layout_(ray_layout(p.width * p.height, p.max_count)) {
  const FixedPointConfig& w = p_.widths;
  regs_ = RegisterWords("vogue registers", layout_.words());
  rays_.assign(size_t(p_.width) * size_t(p_.height) * ray_layout_.words(), 0);
  AsqParams ap;
  ap.pos_frac_bits = w.pos_frac_bits, ap.weight_bits = w.weight_bits, ap.windows = p_.rex_windows;
  asq_ = std::make_unique<ASQ>("ASQ", ap);
  mem_ = std::make_unique<VoluMem>("VoluMem", p_.memory);
  RexParams rp;
  rp.voxel_bits = w.voxel_bits, rp.weight_bits = w.weight_bits, rp.grad_bits = w.grad_bits;
  rp.windows = p_.rex_windows, rp.stencil_corners_per_clock = p_.stencil_corners_per_clock;
  rex_unit_ = std::make_unique<REX>("REX", rp);
  LutParams lp;
  lp.voxel_bits = w.voxel_bits, lp.lut_value_bits = w.lut_value_bits, lp.lut_grad_bits = w.lut_grad_bits;
  luts_ = std::make_unique<LUTs>("LUTs", lp);
  for (int i = 0; i <= p_.colossus_units; ++i) {
    const std::string s = std::to_string(i);
    sh_valid_.push_back(std::make_unique<sc_core::sc_signal<bool>>(("sh_valid" + s).c_str()));
    sh_.push_back(std::make_unique<sc_core::sc_signal<ShadedSample>>(("sh" + s).c_str()));
  }
  for (int i = 0; i < p_.colossus_units; ++i) {
    ColossusParams cp;
    cp.index = i, cp.last = i == p_.colossus_units - 1;
    cp.normal_bits = w.normal_bits, cp.accum_bits = w.accum_bits, cp.color_bits = w.color_bits;
    cp.ks_bits = w.ks_bits;
    colossus_.push_back(std::make_unique<COLOSSUS>(("COLOSSUS" + std::to_string(i)).c_str(), cp));
  }
  CometParams mp;
  mp.accum_bits = w.accum_bits, mp.alpha_bits = w.alpha_bits;
  comet_ = std::make_unique<COMET>("COMET", mp);

  asq_->clk(clk), asq_->rst(rst_), asq_->start(start_);
  asq_->req_valid(req_valid_), asq_->req_ready(req_ready_), asq_->req(req_);
  asq_->win_free(win_free_), asq_->term_valid(term_valid_), asq_->term_ray(term_ray_);
  asq_->done(asq_done_), asq_->points_issued(points_);
  mem_->clk(clk), mem_->rst(rst_);
  mem_->req_valid(req_valid_), mem_->req_ready(req_ready_), mem_->req(req_);
  mem_->out_valid(oct_valid_), mem_->out(oct_);
  rex_unit_->clk(clk), rex_unit_->rst(rst_);
  rex_unit_->in_valid(oct_valid_), rex_unit_->in(oct_), rex_unit_->win_free(win_free_);
  rex_unit_->out_valid(rex_valid_), rex_unit_->out(rex_);
  luts_->clk(clk), luts_->rst(rst_);
  luts_->in_valid(rex_valid_), luts_->in(rex_), luts_->out_valid(*sh_valid_[0]), luts_->out(*sh_[0]);
  for (int i = 0; i < p_.colossus_units; ++i) {
    auto& c = *colossus_[size_t(i)];
    c.clk(clk), c.rst(rst_);
    c.in_valid(*sh_valid_[size_t(i)]), c.in(*sh_[size_t(i)]);
    c.out_valid(*sh_valid_[size_t(i) + 1]), c.out(*sh_[size_t(i) + 1]);
  }
  comet_->clk(clk), comet_->rst(rst_);
  comet_->in_valid(*sh_valid_.back()), comet_->in(*sh_.back());
  comet_->px_valid(px_valid_), comet_->px(px_), comet_->term_valid(term_valid_), comet_->term_ray(term_ray_);
  comet_->retired(retired_);

  SC_METHOD(control);
  sensitive << clk.posedge_event();
  dont_initialize();
  SC_METHOD(pixel_sink);
  sensitive << clk.posedge_event();
  dont_initialize();
}

Vogue::~Vogue() = default;

void Vogue::write_register(size_t i, uint32_t v) { regs_.write(i, v, busy()); }

uint32_t Vogue::read_register(size_t i) const { return regs_.read(i); }

void Vogue::write_ray_word(size_t i, uint32_t v) {
  if (i >= rays_.size())
    throw param_error("vogue ray table: word " + std::to_string(i) + " outside the table (" +
                      std::to_string(rays_.size()) + " words)");
  if (busy()) throw param_error("vogue ray table: written while a frame is running");
  rays_[i] = v;
}

uint32_t Vogue::read_ray_word(size_t i) const {
  if (i >= rays_.size()) throw param_error("vogue ray table: read outside the table");
  return rays_[i];
}

void Vogue::request_start() {
  if (busy()) throw param_error("vogue: start while a frame is running");
  VogueFrame f;
  layout_.decode(regs_.words(), f);
  if (size_t(f.width) * size_t(f.height) > size_t(p_.width) * size_t(p_.height))
    throw param_error("vogue registers: frame " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                      " larger than the frame buffer");
  if (f.num_lights > p_.colossus_units)
    throw param_error("vogue registers: colossus.num_lights = " + std::to_string(f.num_lights) + " needs " +
                      std::to_string(f.num_lights) + " cascaded COLOSSUS units, the machine has " +
                      std::to_string(p_.colossus_units));
  const size_t ew = ray_layout_.words();
  std::vector<RayEntry> rays(size_t(f.num_rays));
  for (size_t r = 0; r < rays.size(); ++r) {
    std::vector<uint32_t> words(rays_.begin() + std::ptrdiff_t(r * ew), rays_.begin() + std::ptrdiff_t((r + 1) * ew));
    ray_layout_.decode(words, rays[r]);
    if (rays[r].pixel >= f.width * f.height)
      throw param_error("vogue ray table: ray " + std::to_string(r) + " pixel " + std::to_string(rays[r].pixel) +
                        " outside the frame");
  }
  frame_ = f;
  asq_->configure(gradient_accesses(f.gradient), std::move(rays));
  RexFrame rf;
  rf.gradient = f.gradient;
  rf.axis_scale = f.axis_scale;
  rex_unit_->configure(rf);
  LutFrame lf;
  lf.grad_index_scale = f.grad_index_scale;
  lf.alpha = f.alpha, lf.opaque = f.opaque, lf.rgb = f.rgb, lf.ks = f.ks;
  luts_->configure(std::move(lf));
  ColossusFrame cf;
  cf.shading = f.shading, cf.ka = f.ka, cf.kd = f.kd, cf.num_lights = f.num_lights;
  cf.light_pos = f.light_pos, cf.light_intensity = f.light_intensity, cf.perspective = f.perspective;
  cf.view_vec = f.view_vec, cf.eye_pos = f.eye_pos, cf.world_scale = f.world_scale, cf.depth_cue = f.depth_cue;
  cf.spec_pow = f.spec_pow;
  for (auto& c : colossus_) c->configure(cf);
  CometFrame mf;
  mf.projection = f.projection, mf.ert = f.ert, mf.xray_scale = f.xray_scale;
  comet_->configure(mf);
  fb_.assign(size_t(f.width) * size_t(f.height) * 4, 0);
  done_ = false;
  start_req_ = true;
}

void Vogue::control() {
  ++cycle_;
  if (start_req_) {
    start_req_ = false;
    running_ = true;
    start_cycle_ = cycle_;
    start_.write(true);
    return;
  }
  start_.write(false);
  // The ASQ saw the start pulse at start_cycle_ + 1; its outputs are valid from + 2.
  if (running_ && cycle_ >= start_cycle_ + 2 && asq_done_.read() && points_.read() == retired_.read()) {
    running_ = false;
    done_ = true;
    frame_cycles_ = cycle_ - start_cycle_;
    done_ev_.notify(sc_core::SC_ZERO_TIME);
  }
}

void Vogue::pixel_sink() {
  if (!px_valid_.read()) return;
  const PixelWrite& p = px_.read();
  if (p.pixel < 0 || size_t(p.pixel) * 4 >= fb_.size())
    throw Error(kExitInternal, "vogue: COMET pixel outside the frame buffer");
  for (int q = 0; q < 4; ++q) fb_[size_t(p.pixel) * 4 + size_t(q)] = p.rgba[q];
}

VogueStats Vogue::stats() const {
  VogueStats s;
  s.frame_cycles = frame_cycles_;
  s.asq = asq_->stats();
  s.volumem = mem_->stats();
  s.rex = rex_unit_->stats();
  s.luts = luts_->stats();
  for (const auto& c : colossus_) s.colossus.push_back(c->stats());
  s.comet = comet_->stats();
  return s;
}

void Vogue::trace(vrw::sc::VcdTrace& tf) {
  const std::string n = name();
  tf.trace(clk, n + ".clk");
  tf.trace(start_, n + ".start");
  asq_->trace(tf);
  mem_->trace(tf, p_.trace_bank);
  rex_unit_->trace(tf);
  luts_->trace(tf);
  for (auto& c : colossus_) c->trace(tf);
  comet_->trace(tf);
}

}  // namespace vrw::rtl::vogue
