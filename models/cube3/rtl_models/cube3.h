// The whole Cube-3 machine at pin level (Figure 5b of the paper): the CFB, the
// PRP fetch sequencer, the Fast Bus, the discrete ray buffers, the n TRILINs,
// the ABC buffers, the n Shaders and the RPC, on one clock (the bus clock),
// with a base-plane memory the host reads back.
//
// Host side (used by the TLM host interface, tlm/host_interface.h):
// the CFB's host port, the register file (a RegisterLayout, registers.h), a start
// request, a done event, and the base-plane memory. The machine never sees a
// volume other than through its CFB, and its image comes out of its RPC.
//
// Frame: on start the register words are decoded into every unit's frame
// configuration, the units get a one-cycle start pulse, and the frame ends
// when the RPC has written every base-plane pixel; the cycles in between are
// the frame's cycles (at the bus clock: the modelled frame time).
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/abc_buffer.h"
#include "models/cube3/rtl_models/cfb.h"
#include "models/cube3/rtl_models/fast_bus.h"
#include "models/cube3/rtl_models/ray_buffer.h"
#include "models/cube3/rtl_models/registers.h"
#include "models/cube3/rtl_models/rpc.h"
#include "models/cube3/rtl_models/shader.h"
#include "models/cube3/rtl_models/template_sequencer.h"
#include "models/cube3/rtl_models/trilin.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct Cube3Params {
  int n = 16;
  int bus_width = 1;   // Fast Bus voxels per cycle
  double bus_mhz = 8;  // the machine's clock
  CfbMapping mapping = CfbMapping::kSkewed;
  int ray_buffer_slots = 3;
  Cube3Widths widths;
  int trace_module = 0;  // CFB module traced in the VCD
  int trace_lane = 0;    // TRILIN / ABC / shader lane traced
  void validate(const std::string& who) const;
  int max_width() const { return 2 * n + 3; }  // ray-buffer columns: base plane at 45 degrees + borders
};

struct Cube3Stats {
  uint64_t frame_cycles = 0;
  double frame_seconds = 0, frame_rate_hz = 0;
  uint64_t bus_busy_cycles = 0, bus_voxels = 0, beams = 0;
  double bus_bytes = 0, bus_utilisation = 0;
  std::array<uint64_t, 3> cfb_conflicts{0, 0, 0}, cfb_conflict_cycles{0, 0, 0};
  uint64_t rays = 0, samples = 0, pixels = 0, terminated = 0;
  double rpc_pixels_per_clock = 0;  // pixels per clock while a ray was in the RPC (1 when rays stream back to back)
  uint64_t ray_buffer_conflicts = 0, ray_buffer_waits = 0, bus_credit_stalls = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Cube3Stats, frame_cycles, frame_seconds, frame_rate_hz, bus_busy_cycles, bus_voxels,
                                   beams, bus_bytes, bus_utilisation, cfb_conflicts, cfb_conflict_cycles, rays, samples,
                                   pixels, terminated, rpc_pixels_per_clock, ray_buffer_conflicts, ray_buffer_waits,
                                   bus_credit_stalls)

class Cube3 : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Cube3);
  Cube3(sc_core::sc_module_name name, const Cube3Params& p);
  ~Cube3() override;

  const Cube3Params& params() const { return p_; }
  // Host side.
  CFB& cfb() { return *cfb_; }
  // The blocks, for their statistics.
  const CFB& cfb() const { return *cfb_; }
  const FastBus& fast_bus() const { return *bus_; }
  const RayBuffers& ray_buffers() const { return *rb_; }
  const TRILIN& trilin() const { return *trilin_; }
  const RPC& rpc() const { return *rpc_; }
  size_t register_count() const { return regs_.size(); }
  void write_register(size_t index, uint32_t v);
  uint32_t read_register(size_t index) const;
  void request_start();  // the frame starts at the next clock edge
  bool busy() const { return running_ || start_req_; }
  bool frame_done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_ev_; }
  int base_width() const { return frame_.base_width; }
  int base_height() const { return frame_.base_height; }
  // Base-plane pixel (a, b): R, G, B, A integers (accum_bits; MIP: the value).
  const int32_t* base_pixel(int a, int b) const {
    return &base_[(size_t(b) * size_t(frame_.base_width) + size_t(a)) * 4];
  }
  Cube3Stats stats() const;
  void trace(vrw::sc::VcdTrace& tf);

  sc_core::sc_clock clk;

 private:
  void control();
  void pixel_sink();
  void write_pixel();
  Cube3Params p_;
  RegisterWords regs_{"Cube-3 registers", 0};
  Cube3Frame frame_;
  std::vector<int32_t> base_;
  bool start_req_ = false, running_ = false, done_ = false;
  uint64_t cycle_ = 0, start_cycle_ = 0, end_cycle_ = 0, pixels_ = 0;
  uint64_t beams_ = 0, frame_beams_ = 0;  // beams across the Fast Bus so far / in the frame's sweep
  sc_core::sc_event done_ev_;

  sc_core::sc_signal<bool> rst_{"rst"}, start_{"start"};
  // Sequencer -> CFB
  sc_core::sc_signal<bool> req_valid_{"req_valid"}, req_ready_{"req_ready"};
  sc_core::sc_signal<int> req_axis_{"req_axis"}, req_c0_{"req_c0"}, req_c1_{"req_c1"};
  sc_core::sc_signal<BeamTag> req_tag_{"req_tag"};
  sc_core::sc_signal<bool> seq_done_{"seq_done"};
  // CFB -> Fast Bus
  sc_core::sc_signal<bool> beam_valid_{"beam_valid"}, beam_ready_{"beam_ready"};
  sc_core::sc_signal<LaneVec<uint16_t>> beam_{"beam"};
  sc_core::sc_signal<BeamTag> beam_tag_{"beam_tag"};
  // Fast Bus -> ray buffers
  sc_core::sc_signal<int> wr_limit_{"wr_limit"};
  sc_core::sc_signal<bool> bus_valid_{"bus_valid"};
  sc_core::sc_signal<LaneVec<uint16_t>> bus_data_{"bus_data"};
  sc_core::sc_signal<BeamTag> bus_tag_{"bus_tag"};
  sc_core::sc_signal<int> bus_pos_{"bus_pos"}, bus_count_{"bus_count"};
  // Ray buffers -> TRILIN
  sc_core::sc_signal<bool> rd_valid_{"rd_valid"}, rd_done_{"rd_done"};
  sc_core::sc_signal<int> rd_plane_{"rd_plane"}, rd_col_{"rd_col"};
  sc_core::sc_signal<LaneVec<uint16_t>> rd_top_{"rd_top"}, rd_bottom_{"rd_bottom"};
  sc_core::sc_signal<LaneVec<uint16_t>> rd_top2_{"rd_top2"}, rd_bottom2_{"rd_bottom2"};  // perspective
  sc_core::sc_signal<LaneVec<int32_t>> rd_fu_{"rd_fu"}, rd_fw_{"rd_fw"};
  // TRILIN -> ABC
  sc_core::sc_signal<bool> s_valid_{"s_valid"};
  sc_core::sc_signal<int> s_plane_{"s_plane"}, s_ray_{"s_ray"};
  sc_core::sc_signal<LaneVec<uint16_t>> s_sample_{"s_sample"};
  // ABC -> Shader
  sc_core::sc_signal<bool> g_valid_{"g_valid"};
  sc_core::sc_signal<int> g_plane_{"g_plane"}, g_ray_{"g_ray"};
  sc_core::sc_signal<LaneVec<uint16_t>> g_sample_{"g_sample"};
  sc_core::sc_signal<LaneVec<int32_t>> g_gu_{"g_gu"}, g_gw_{"g_gw"}, g_gm_{"g_gm"};
  // Shader -> RPC
  sc_core::sc_signal<bool> l_valid_{"l_valid"};
  sc_core::sc_signal<int> l_plane_{"l_plane"}, l_ray_{"l_ray"};
  sc_core::sc_signal<LaneVec<Leaf>> l_leaf_{"l_leaf"};
  sc_core::sc_signal<int64_t> l_len_{"l_len"};
  // RPC -> base-plane memory
  sc_core::sc_signal<bool> px_valid_{"px_valid"};
  sc_core::sc_signal<int> px_plane_{"px_plane"}, px_ray_{"px_ray"};
  sc_core::sc_signal<LaneVec<int32_t>> px_rgba_{"px_rgba"};

  std::unique_ptr<TemplateSequencer> seq_;
  std::unique_ptr<CFB> cfb_;
  std::unique_ptr<FastBus> bus_;
  std::unique_ptr<RayBuffers> rb_;
  std::unique_ptr<TRILIN> trilin_;
  std::unique_ptr<ABCBuffer> abc_;
  std::unique_ptr<Shader> shader_;
  std::unique_ptr<RPC> rpc_;
  uint64_t frame_cycles_ = 0;
};

}  // namespace vrw::rtl::cube3
