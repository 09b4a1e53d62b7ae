// One VOGUE unit at pin level (Figure 4a of the paper): ASQ -> VoluMem -> REX -> LUTs ->
// COLOSSUS (1..4 cascaded) -> COMET -> frame buffer, on one clock, with the REX window credit
// and COMET's early-termination report running back to the ASQ.
//
// Host side (the TLM host interface, tlm/host_interface.h, sits on it): VoluMem's host port,
// the register words (registers.h: frame registers and LUTs), the ray table words, a start
// request, a done event and the frame buffer. The image comes out of COMET into the frame
// buffer; the machine never sees the volume other than through VoluMem.
//
// Frame: at start the words are decoded into every block's configuration, the blocks get a
// one-clock start pulse, and the frame ends when the ASQ has issued every ray and every issued
// point has left COMET. Frame cycles: clock edges from the start pulse to that edge.
#pragma once
#include <memory>
#include <string>
#include <systemc>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/asq.h"
#include "models/vogue/rtl_models/colossus.h"
#include "models/vogue/rtl_models/comet.h"
#include "models/vogue/rtl_models/luts.h"
#include "models/vogue/rtl_models/registers.h"
#include "models/vogue/rtl_models/rex.h"
#include "models/vogue/rtl_models/volumem.h"
#include "reference/render_params.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::vogue {

struct VogueParams {
  FixedPointConfig widths;  // the datapath widths (the golden's names)
  VoluMemParams memory;
  int width = 16, height = 16;  // frame buffer
  int colossus_units = 4;       // cascaded shading units (lights supported)
  int rex_windows = 8;
  int stencil_corners_per_clock = 1;
  double clock_mhz = 40;
  int max_count = 1 << 20;  // samples per ray the ASQ's counter holds
  int trace_bank = 0;       // VoluMem bank traced in the VCD
  void validate(const std::string& who) const;
};

struct VogueStats {
  uint64_t frame_cycles = 0;
  AsqStats asq;
  VoluMemStats volumem;
  RexStats rex;
  LutStats luts;
  std::vector<ColossusStats> colossus;
  CometStats comet;
};

class Vogue : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Vogue);
  Vogue(sc_core::sc_module_name name, const VogueParams& p);
  ~Vogue() override;

  sc_core::sc_clock clk;

  const VogueParams& params() const { return p_; }
  // Host side.
  VoluMem& volumem() { return *mem_; }
  size_t register_count() const { return regs_.size(); }
  size_t ray_table_words() const { return rays_.size(); }
  size_t ray_entry_words() const { return ray_layout_.words(); }
  void write_register(size_t index, uint32_t v);
  uint32_t read_register(size_t index) const;
  void write_ray_word(size_t index, uint32_t v);
  uint32_t read_ray_word(size_t index) const;
  void request_start();  // decodes the words (param_error on a bad one); the frame starts at the next edge
  bool busy() const { return running_ || start_req_; }
  bool frame_done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_ev_; }
  int fb_width() const { return frame_.width; }
  int fb_height() const { return frame_.height; }
  const std::vector<int32_t>& frame_buffer() const { return fb_; }  // R, G, B, A per pixel
  uint64_t frame_cycles() const { return frame_cycles_; }
  VogueStats stats() const;
  const RegisterLayout<VogueFrame>& layout() const { return layout_; }
  const RegisterLayout<RayEntry>& ray_entry_layout() const { return ray_layout_; }
  void trace(vrw::sc::VcdTrace& tf);

 private:
  void control();
  void pixel_sink();
  VogueParams p_;
  RegisterLayout<VogueFrame> layout_;
  RegisterLayout<RayEntry> ray_layout_;
  RegisterWords regs_{"vogue registers", 0};
  std::vector<uint32_t> rays_;
  VogueFrame frame_;
  std::vector<int32_t> fb_;
  bool start_req_ = false, running_ = false, done_ = false;
  uint64_t cycle_ = 0, start_cycle_ = 0, frame_cycles_ = 0;
  sc_core::sc_event done_ev_;

  sc_core::sc_signal<bool> rst_{"rst"}, start_{"start"};
  sc_core::sc_signal<bool> req_valid_{"req_valid"}, req_ready_{"req_ready"};
  sc_core::sc_signal<AccessReq> req_{"req"};
  sc_core::sc_signal<bool> oct_valid_{"oct_valid"}, win_free_{"win_free"};
  sc_core::sc_signal<Octet> oct_{"oct"};
  sc_core::sc_signal<bool> rex_valid_{"rex_valid"};
  sc_core::sc_signal<RexSample> rex_{"rex"};
  std::vector<std::unique_ptr<sc_core::sc_signal<bool>>> sh_valid_;  // LUTs -> COLOSSUS 0 -> ... -> COMET
  std::vector<std::unique_ptr<sc_core::sc_signal<ShadedSample>>> sh_;
  sc_core::sc_signal<bool> px_valid_{"px_valid"}, term_valid_{"term_valid"}, asq_done_{"asq_done"};
  sc_core::sc_signal<PixelWrite> px_{"px"};
  sc_core::sc_signal<int> term_ray_{"term_ray"};
  sc_core::sc_signal<uint64_t> points_{"points"}, retired_{"retired"};

  std::unique_ptr<ASQ> asq_;
  std::unique_ptr<VoluMem> mem_;
  std::unique_ptr<REX> rex_unit_;
  std::unique_ptr<LUTs> luts_;
  std::vector<std::unique_ptr<COLOSSUS>> colossus_;
  std::unique_ptr<COMET> comet_;
};

}  // namespace vrw::rtl::vogue
