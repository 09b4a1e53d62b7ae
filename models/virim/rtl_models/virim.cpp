#include "models/virim/rtl_models/virim.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void VirimParams::validate(const std::string& who) const {
  check_range(who, "clock MHz", clock_mhz, 0.001, 1e4);
  check_range(who, "FIFO depth", fifo_depth, 1u, 1u << 20);
  check_range(who, "DSPs", dsp.dsps, 1, 256);
  check_range(who, "traced DSP", trace_dsp, 0, dsp.dsps - 1);
  check_range(who, "voxel bits", voxel_bits, 4, 16);
  check_range(who, "weight fraction bits", weight_frac_bits, 1, 8);
  // Also checked by the pin-level blocks that use them; here too, so the TLM model (which has no
  // interpolator or Sobel block) refuses the same values.
  check_range(who, "weight bits", weight_bits, 4, 16);
  check_range(who, "density bits", density_bits, 8, 16);
  check_range(who, "gradient bits", grad_bits, 6, density_bits);
  check_range(who, "traced bank", trace_bank, 0, 7);
}

namespace {
// The clock is made before the body runs: validate first (a clock of 0 MHz is an infinite period).
sc_core::sc_time validated_period(const VirimParams& p, const std::string& who) {
  p.validate(who);
  return sc_core::sc_time(1e6 / p.clock_mhz, sc_core::SC_PS);
}
}  // namespace

nlohmann::json VirimParams::to_json() const {
  return {{"clock_mhz", clock_mhz},
          {"page_words", memory.page_words},
          {"dram_layout", memory.layout == DramLayout::kBrick ? "brick" : "linear"},
          {"page_hit_cycles", memory.page_hit_cycles},
          {"page_miss_cycles", memory.page_miss_cycles},
          {"dram_words_per_bank", memory.words_per_bank},
          {"cache", memory.cache},
          {"fifo_depth", fifo_depth},
          {"dsps", dsp.dsps},
          {"dsp_cycles_per_element", dsp.cycles_per_element},
          {"dsp_light_pass_cycles_per_column", dsp.light_pass_cycles},
          {"host_link_mbytes_per_s", master.link_mbytes_per_s},
          {"inject_bus_drop", inject_bus_drop},
          {"inject_weight_fault", inject_weight_fault}};
}

Virim::Virim(sc_core::sc_module_name name, const VirimParams& p, bool clock_signal)
    : sc_module(name),
      p_(p),
      clock_signal_(clock_signal),
      period_(validated_period(p, this->name())),
      clk_("clk", period_, 0.5, clock_signal ? sc_core::SC_ZERO_TIME : sc_core::sc_max_time()),
      bus_valid_("bus_valid"),
      bus_ready_("bus_ready"),
      dsp_valid_("dsp_valid"),
      dsp_ready_("dsp_ready"),
      dsp_data_("dsp_data") {
  p_.master.clock_mhz = p.clock_mhz;
  ClockGroup::Collect one_process(blocks_);  // the blocks below join control()'s process
  ag_ = std::make_unique<AddressGenerator>("address_generator");
  mem_ = std::make_unique<NeighbourMemory>("memory", p.memory, p.trace_bank);
  lut_ = std::make_unique<DensityLut>("density_lut", p.voxel_bits);
  wm_ = std::make_unique<WeightMemory>("weight_memory", p.weight_frac_bits);
  ip_ = std::make_unique<Interpolator>("interpolator", p.weight_bits, p.density_bits);
  sobel_ = std::make_unique<Sobel>("sobel", p.density_bits, p.grad_bits);
  BusParams bp;
  bp.dsps = p.dsp.dsps;
  bus_ = std::make_unique<Bus>("bus", bp);
  bus_->inject_drop(p.inject_bus_drop);
  wm_->inject_wrong_address(p.inject_weight_fault);
  mem_->on_accept([wm = wm_.get()](uint32_t a) { wm->prefetch(a); });
  dsps_ = std::make_unique<DspArray>("dsps", p.dsp);
  master_ = std::make_unique<MasterCpu>("master_cpu", p_.master, *dsps_);

  auto clock = [&](ClockedBlock& b) { b.clk(clk_), b.rst(rst_); };
  clock(*ag_), clock(*mem_), clock(*lut_), clock(*wm_), clock(*ip_), clock(*sobel_), clock(*bus_), clock(*dsps_),
      clock(*master_);
  ag_->start(start_);
  ag_mem_.bind_producer(ag_->out_valid, ag_->out_ready, ag_->out_data);
  ag_mem_.bind_consumer(mem_->in_valid, mem_->in_ready, mem_->in_data);
  mem_lut_.bind_producer(mem_->out_valid, mem_->out_ready, mem_->out_data);
  mem_lut_.bind_consumer(lut_->in_valid, lut_->in_ready, lut_->in_data);
  lut_wm_.bind_producer(lut_->out_valid, lut_->out_ready, lut_->out_data);
  lut_wm_.bind_consumer(wm_->in_valid, wm_->in_ready, wm_->in_data);
  wm_ip_.bind_producer(wm_->out_valid, wm_->out_ready, wm_->out_data);
  wm_ip_.bind_consumer(ip_->in_valid, ip_->in_ready, ip_->in_data);
  ip_sobel_.bind_producer(ip_->out_valid, ip_->out_ready, ip_->out_data);
  ip_sobel_.bind_consumer(sobel_->in_valid, sobel_->in_ready, sobel_->in_data);
  sobel_bus_.bind_producer(sobel_->out_valid, sobel_->out_ready, sobel_->out_data);
  sobel_bus_.bind_consumer(bus_->in_valid, bus_->in_ready, bus_->in_data);
  bus_->out_data(bus_data_);
  const size_t n = size_t(p.dsp.dsps);
  bus_valid_.init(n), bus_ready_.init(n), dsp_valid_.init(n), dsp_ready_.init(n), dsp_data_.init(n);
  DspFifosParams fp;
  fp.fifos = p.dsp.dsps;
  fp.depth = p.fifo_depth;
  fifos_ = std::make_unique<DspFifos>("fifos", fp);
  clock(*fifos_);
  fifos_->in_data(bus_data_);
  for (size_t d = 0; d < n; ++d) {
    bus_->out_valid[d](bus_valid_[d]);
    bus_->out_ready[d](bus_ready_[d]);
    fifos_->in_valid[d](bus_valid_[d]), fifos_->in_ready[d](bus_ready_[d]);
    fifos_->out_valid[d](dsp_valid_[d]), fifos_->out_ready[d](dsp_ready_[d]), fifos_->out_data[d](dsp_data_[d]);
    dsps_->in_valid[d](dsp_valid_[d]), dsps_->in_ready[d](dsp_ready_[d]), dsps_->in_data[d](dsp_data_[d]);
  }
  dsps_->done(dsp_done_);
  master_->dsp_done(dsp_done_);
  master_->done(done_);

  SC_METHOD(control);
  if (clock_signal_)
    sensitive << clk_.posedge_event();
  else
    sensitive << control_ev_;
  dont_initialize();
  if (!clock_signal_) {
    SC_METHOD(clock_edge);
    sensitive << edge_ev_;
    dont_initialize();
  }
}

void Virim::start_of_simulation() {
  // As the sc_clock's first posedge: a delta notification at time 0.
  if (!clock_signal_) edge_ev_.notify(sc_core::SC_ZERO_TIME);
}

void Virim::clock_edge() {
  // Where the sc_clock's posedge callback runs (the first delta of the edge's time); control()
  // runs one delta later, where the clock signal's posedge event would have run it.
  control_ev_.notify(sc_core::SC_ZERO_TIME);
  edge_ev_.notify(period_);  // the next edge (static sensitivity: cheaper than next_trigger)
}

Virim::~Virim() = default;

void Virim::set_ray_shape(int width, int planes) {
  check_range(name(), "ray table width", width, 1, 4096);
  check_range(name(), "ray table planes", planes, 1, 4096);
  frame_.width = width, frame_.planes = planes;
  ag_->ray_memory().resize(ray_entries());
}

VirimFrame decode_frame(const std::string& who, const VirimParams& p, const std::vector<uint32_t>& words,
                        int lut_value_bits, int slices, size_t rays) {
  const auto layout = make_register_layout(lut_value_bits, slices);
  VirimFrame f;
  layout.decode(words, f);
  if (f.voxel_bits != p.voxel_bits || f.weight_frac_bits != p.weight_frac_bits || f.weight_bits != p.weight_bits ||
      f.dsp.density_bits != p.density_bits || f.dsp.grad_bits != p.grad_bits)
    throw param_error(who + ": frame widths do not match the hardware's");
  if (size_t(f.width + 2) * size_t(f.planes + 2) != rays)
    throw param_error(who + ": the ray memory holds " + std::to_string(rays) + " rays, the frame needs " +
                      std::to_string(size_t(f.width + 2) * size_t(f.planes + 2)));
  return f;
}

void Virim::request_start() {
  const VirimFrame f = decode_frame(name(), p_, regs_, lut_bits_, slices_, ag_->ray_memory().size());
  mem_->set_dims(f.dims[0], f.dims[1], f.dims[2]);
  frame_ = f;
  ag_->configure(f.address());
  sobel_->configure(f.width, f.planes + 2);
  std::vector<WordRange> words;
  if (f.ray_clip) {
    // Per-ray entry and exit: the Sobel reads the ray memory's ranges; the host loads the DSPs'
    // copy of the word ranges (plane p's column u: ray (p+1, u+1)) with their program.
    const std::vector<RayRegisters>& rays = ag_->ray_memory();
    sobel_->clip(rays, f.slices, uint16_t(f.outside));
    words.resize(size_t(f.width) * size_t(f.planes));
    for (int pl = 0; pl < f.planes; ++pl)
      for (int u = 0; u < f.width; ++u) {
        const RayRegisters& r = rays[size_t(pl + 1) * size_t(f.width + 2) + size_t(u + 1)];
        words[size_t(pl) * size_t(f.width) + size_t(u)] = {r.word_lo, r.word_hi};
      }
  }
  bus_->configure(f.width, f.planes);
  dsps_->program() = f.dsp;
  dsps_->configure(f.width, f.slices, f.planes, std::move(words), uint16_t(f.outside));
  master_->configure(f.width, f.planes);
  mem_->new_frame();
  start_requested_ = true;
  frame_done_ = false;
}

void Virim::control() {
  // The machine's own edge first: it reads registers of the blocks (the FIFOs' occupancy) as
  // written at the previous edge, before the blocks' ticks below write this edge's.
  ++cycle_;
  bool started = false;
  if (start_requested_) {
    started = true;
    start_requested_ = false;
    running_ = true;
    start_cycle_ = cycle_;
    sampler_.reset(p_.dsp.dsps);
  } else if (running_ && cycle_ - start_cycle_ == sampler_.next_edge() + 1) {
    // The FIFOs' occupancy registers as written at edge next_edge() of the frame.
    sampler_.sample([this](size_t d) { return fifos_->occupancy(d); });
  }
  if (running_ && !started && done_.read()) {
    running_ = false;
    frame_done_ = true;
    frame_cycles_ = cycle_ - start_cycle_;
    done_ev_.notify(sc_core::SC_ZERO_TIME);
  }
  drive(start_, start_reg_, started);
  blocks_.tick();
}

std::vector<FifoStats> Virim::fifo_stats() const {
  std::vector<FifoStats> v;
  for (size_t d = 0; d < fifos_->fifos(); ++d) {
    const auto& s = fifos_->stats(d);
    v.push_back({s.pushes, s.pops, s.full_cycles, s.empty_cycles, s.max_occupancy});
  }
  return v;
}

nlohmann::json Virim::block_stats() const {
  nlohmann::json j;
  j["address_generator"] = ag_->stats();
  j["memory"] = mem_->stats();
  auto stage = [](const StageStats& s) {
    return nlohmann::json{
        {"items_in", s.items_in}, {"items_out", s.items_out}, {"output_stall_cycles", s.output_stall_cycles}};
  };
  j["density_lut"] = stage(lut_->stage_stats());
  j["weight_memory"] = stage(wm_->stage_stats());
  j["interpolator"] = stage(ip_->stage_stats());
  j["sobel"] = stage(sobel_->stage_stats());
  j["bus"] = bus_->stats();
  j["fifos"] = fifo_stats();
  j["fifo_occupancy"] = sampler_.series();
  j["dsps"] = dsps_->stats();
  j["master_cpu"] = master_->stats();
  return j;
}

void Virim::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(clk_, n + ".clk");
  tf.trace(start_, n + ".start");
  tf.trace(done_, n + ".done");
  ag_->trace(tf);
  mem_->trace(tf);
  ip_->trace(tf);
  sobel_->trace(tf);
  bus_->trace(tf);
  fifos_->trace(tf, size_t(p_.trace_dsp), n + ".fifo_" + std::to_string(p_.trace_dsp));
  dsps_->trace(tf);
}

}  // namespace vrw::rtl::virim
