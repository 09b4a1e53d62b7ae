#include "models/cube3/rtl_models/cube3.h"

namespace vrw::rtl::cube3 {

void Cube3Params::validate(const std::string& who) const {
  CfbParams{n, mapping}.validate(who + ".CFB");
  FastBusParams bp;
  bp.n = n, bp.width = bus_width, bp.clock_mhz = bus_mhz, bp.voxel_bits = widths.voxel_bits;
  bp.validate(who + ".FastBus");
  RayBufferParams{n, max_width(), ray_buffer_slots}.validate(who + ".RayBuffers");
  widths.validate(who);
  if (trace_module < 0 || trace_module >= n) throw param_error(who + ": traced CFB module must be 0..n-1");
  if (trace_lane < 0 || trace_lane >= n) throw param_error(who + ": traced lane must be 0..n-1");
}

namespace {
// Validates before the clock is built (the clock is the first member).
sc_core::sc_time validated_period(const Cube3Params& p, const std::string& who) {
  p.validate(who);
  return sc_core::sc_time(1e6 / p.bus_mhz, sc_core::SC_PS);
}
}  // namespace

Cube3::Cube3(sc_core::sc_module_name name, const Cube3Params& p)
    : sc_module(name), clk("clk", validated_period(p, std::string(name))), p_(p) {
  const int n = p_.n;
  const Cube3Widths& w = p_.widths;
  regs_ = RegisterWords("Cube-3 registers", register_words(n, w));
  seq_ = std::make_unique<TemplateSequencer>("TemplateSequencer", n);
  cfb_ = std::make_unique<CFB>("CFB", CfbParams{n, p_.mapping});
  FastBusParams bp;
  bp.n = n, bp.width = p_.bus_width, bp.clock_mhz = p_.bus_mhz, bp.voxel_bits = w.voxel_bits;
  bus_ = std::make_unique<FastBus>("FastBus", bp);
  rb_ = std::make_unique<RayBuffers>("RayBuffers", RayBufferParams{n, p_.max_width(), p_.ray_buffer_slots});
  trilin_ = std::make_unique<TRILIN>("TRILIN", TrilinParams{n, w.voxel_bits, w.weight_bits});
  AbcParams ap;
  ap.n = n, ap.max_rays = p_.max_width(), ap.voxel_bits = w.voxel_bits, ap.grad_bits = w.grad_bits;
  ap.pos_frac_bits = w.pos_frac_bits;
  abc_ = std::make_unique<ABCBuffer>("ABC", ap);
  ShaderParams sp;
  sp.n = n, sp.voxel_bits = w.voxel_bits, sp.lut_value_bits = w.lut_value_bits, sp.lut_grad_bits = w.lut_grad_bits;
  sp.color_bits = w.color_bits, sp.ks_bits = w.ks_bits, sp.normal_bits = w.normal_bits, sp.accum_bits = w.accum_bits;
  sp.depth_frac_bits = w.depth_frac_bits, sp.tau_bits = w.tau_bits, sp.pos_frac_bits = w.pos_frac_bits;
  shader_ = std::make_unique<Shader>("Shader", sp);
  rpc_ = std::make_unique<RPC>("RPC", RpcParams{n, w.accum_bits, w.depth_frac_bits});

  seq_->clk(clk), seq_->rst(rst_), seq_->start(start_);
  seq_->req_valid(req_valid_), seq_->req_ready(req_ready_), seq_->req_axis(req_axis_);
  seq_->req_c0(req_c0_), seq_->req_c1(req_c1_), seq_->req_tag(req_tag_), seq_->done(seq_done_);
  cfb_->clk(clk), cfb_->rst(rst_);
  cfb_->req_valid(req_valid_), cfb_->req_ready(req_ready_), cfb_->req_axis(req_axis_);
  cfb_->req_c0(req_c0_), cfb_->req_c1(req_c1_), cfb_->req_tag(req_tag_);
  cfb_->beam_valid(beam_valid_), cfb_->beam_ready(beam_ready_), cfb_->beam(beam_), cfb_->beam_tag(beam_tag_);
  bus_->clk(clk), bus_->rst(rst_);
  bus_->beam_valid(beam_valid_), bus_->beam_ready(beam_ready_), bus_->beam(beam_), bus_->beam_tag(beam_tag_);
  bus_->wr_limit(wr_limit_), bus_->bus_valid(bus_valid_), bus_->bus_data(bus_data_), bus_->bus_tag(bus_tag_);
  bus_->bus_pos(bus_pos_), bus_->bus_count(bus_count_);
  rb_->clk(clk), rb_->rst(rst_), rb_->start(start_);
  rb_->bus_valid(bus_valid_), rb_->bus_data(bus_data_), rb_->bus_tag(bus_tag_), rb_->bus_pos(bus_pos_);
  rb_->bus_count(bus_count_), rb_->wr_limit(wr_limit_);
  rb_->rd_valid(rd_valid_), rb_->rd_plane(rd_plane_), rb_->rd_col(rd_col_), rb_->rd_top(rd_top_);
  rb_->rd_bottom(rd_bottom_), rb_->rd_done(rd_done_);
  rb_->rd_top2(rd_top2_), rb_->rd_bottom2(rd_bottom2_), rb_->rd_fu(rd_fu_), rb_->rd_fw(rd_fw_);
  trilin_->clk(clk), trilin_->rst(rst_);
  trilin_->in_valid(rd_valid_), trilin_->in_plane(rd_plane_), trilin_->in_col(rd_col_);
  trilin_->in_top(rd_top_), trilin_->in_bottom(rd_bottom_);
  trilin_->in_top2(rd_top2_), trilin_->in_bottom2(rd_bottom2_), trilin_->in_fu(rd_fu_), trilin_->in_fw(rd_fw_);
  trilin_->out_valid(s_valid_), trilin_->out_plane(s_plane_), trilin_->out_ray(s_ray_), trilin_->out_sample(s_sample_);
  abc_->clk(clk), abc_->rst(rst_);
  abc_->in_valid(s_valid_), abc_->in_plane(s_plane_), abc_->in_ray(s_ray_), abc_->in_sample(s_sample_);
  abc_->out_valid(g_valid_), abc_->out_plane(g_plane_), abc_->out_ray(g_ray_), abc_->out_sample(g_sample_);
  abc_->out_gu(g_gu_), abc_->out_gw(g_gw_), abc_->out_gm(g_gm_);
  shader_->clk(clk), shader_->rst(rst_);
  shader_->in_valid(g_valid_), shader_->in_plane(g_plane_), shader_->in_ray(g_ray_), shader_->in_sample(g_sample_);
  shader_->in_gu(g_gu_), shader_->in_gw(g_gw_), shader_->in_gm(g_gm_);
  shader_->out_valid(l_valid_), shader_->out_plane(l_plane_), shader_->out_ray(l_ray_), shader_->out_leaf(l_leaf_);
  shader_->out_len(l_len_);
  rpc_->clk(clk), rpc_->rst(rst_);
  rpc_->in_valid(l_valid_), rpc_->in_plane(l_plane_), rpc_->in_ray(l_ray_), rpc_->in_leaf(l_leaf_);
  rpc_->in_len(l_len_);
  rpc_->px_valid(px_valid_), rpc_->px_plane(px_plane_), rpc_->px_ray(px_ray_), rpc_->px_rgba(px_rgba_);

  SC_METHOD(control);
  sensitive << clk.posedge_event();
  dont_initialize();
  SC_METHOD(pixel_sink);
  sensitive << clk.posedge_event();
  dont_initialize();
}

Cube3::~Cube3() = default;

void Cube3::write_register(size_t index, uint32_t v) { regs_.write(index, v, busy()); }

uint32_t Cube3::read_register(size_t index) const { return regs_.read(index); }

void Cube3::request_start() {
  if (busy()) throw param_error("Cube-3: start while a frame is running");
  // Decode now, so a bad register file is reported to the host at once.
  frame_ = decode_registers(regs_.words(), p_.n, p_.widths);
  if (frame_.seq.perspective) {
    // The ray buffers' beam count per scanline: what the sequencer's sweep will send (its
    // non-discarded beams), counted as a scanline counter would.
    frame_.rb.expected.assign(size_t(frame_.seq.last_prp - frame_.seq.first_prp + 1), 0);
    BeamSweep sw(frame_.seq, p_.n);
    SweepBeam b;
    while (sw.next(b))
      if (!b.discard) ++frame_.rb.expected[size_t(b.prp - frame_.seq.first_prp)];
  }
  rb_->configure(frame_.rb);
  seq_->configure(frame_.seq);
  trilin_->configure(frame_.trilin);
  abc_->configure(frame_.abc);
  shader_->configure(frame_.shader);
  rpc_->configure(frame_.rpc);
  base_.assign(size_t(frame_.base_width) * size_t(frame_.base_height) * 4, 0);
  pixels_ = 0;
  beams_ = 0;
  frame_beams_ = BeamSweep(frame_.seq, p_.n).count();
  done_ = false;
  start_req_ = true;
}

void Cube3::control() {
  ++cycle_;
  if (start_req_) {
    start_req_ = false;
    running_ = true;
    start_cycle_ = cycle_;
    start_.write(true);
  } else {
    start_.write(false);
  }
}

void Cube3::pixel_sink() {
  if (!running_) return;
  // The frame ends when every base-plane pixel is written and every beam of the sweep has
  // crossed the Fast Bus (with fetch region cfb the sweep may outlast the image).
  if (bus_valid_.read() && bus_pos_.read() + bus_count_.read() >= p_.n) ++beams_;
  const uint64_t pixels = uint64_t(frame_.base_width) * uint64_t(frame_.base_height);
  if (px_valid_.read()) write_pixel();
  if (pixels_ == pixels && beams_ == frame_beams_) {
    running_ = false;
    done_ = true;
    end_cycle_ = cycle_;
    frame_cycles_ = end_cycle_ - start_cycle_ + 1;
    done_ev_.notify(sc_core::SC_ZERO_TIME);
  }
}

void Cube3::write_pixel() {
  const int a = px_ray_.read() - 1, b = px_plane_.read() - frame_.b_min;
  if (a < 0 || a >= frame_.base_width || b < 0 || b >= frame_.base_height)
    throw Error(kExitInternal, "Cube-3: RPC pixel outside the base plane");
  const auto& px = px_rgba_.read();
  for (int q = 0; q < 4; ++q)
    base_[(size_t(b) * size_t(frame_.base_width) + size_t(a)) * 4 + size_t(q)] = px[size_t(q)];
  ++pixels_;
}

Cube3Stats Cube3::stats() const {
  Cube3Stats s;
  s.frame_cycles = frame_cycles_;
  s.frame_seconds = double(frame_cycles_) / (p_.bus_mhz * 1e6);
  s.frame_rate_hz = s.frame_seconds > 0 ? 1.0 / s.frame_seconds : 0;
  const auto& bs = bus_->stats();
  s.bus_busy_cycles = bs.busy_cycles;
  s.bus_voxels = bs.voxels;
  s.beams = bs.beams;
  s.bus_bytes = bs.bytes(p_.widths.voxel_bits);
  s.bus_utilisation = frame_cycles_ ? double(bs.busy_cycles) / double(frame_cycles_) : 0;
  s.bus_credit_stalls = bs.credit_stalls;
  s.cfb_conflicts = cfb_->stats().conflicts;
  s.cfb_conflict_cycles = cfb_->stats().conflict_cycles;
  s.rays = rb_->stats().rays_read;
  s.samples = trilin_->samples();
  s.pixels = rpc_->stats().pixels;
  s.terminated = rpc_->stats().terminated;
  s.rpc_pixels_per_clock =
      rpc_->stats().cycles_active ? double(rpc_->stats().pixels) / double(rpc_->stats().cycles_active) : 0;
  s.ray_buffer_conflicts = rb_->stats().write_conflicts + rb_->stats().read_conflicts;
  s.ray_buffer_waits = rb_->stats().read_waits;
  return s;
}

void Cube3::trace(vrw::sc::VcdTrace& tf) {
  const std::string n = name();
  tf.trace(clk, n + ".clk");
  tf.trace(start_, n + ".start");
  seq_->trace(tf);
  cfb_->trace(tf, p_.trace_module);
  bus_->trace(tf);
  rb_->trace(tf);
  trilin_->trace(tf, p_.trace_lane);
  abc_->trace(tf, p_.trace_lane);
  shader_->trace(tf, p_.trace_lane);
  rpc_->trace(tf);
}

}  // namespace vrw::rtl::cube3
