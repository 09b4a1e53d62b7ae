// One VIRIM module as a loosely-timed TLM model: the same datapath as the pin-level machine
// (rtl_models/virim.h) run through the same untimed cores - AddressGenerator::split, the
// DramBanks eight-neighbour memory, DensityLut::map, WeightMemory::fetch,
// Interpolator::interpolate, Sobel::window, the DSPs' HeidelbergProgram - a row of W+2
// locations per step instead of one process activation per clock, so a 256^3 frame takes
// seconds. Nothing waits per element: one SC_THREAD computes each row's cycles and annotates
// them through a tlm_quantumkeeper (the bench sets the global quantum).
//
// Time comes from the same constants as the pin-level blocks (rtl_models/latency.h, dram::,
// dsp::, MasterCpu::transfer_cycles) and from the contention points, in edges after the start:
//   memory    location i is accepted when the previous read is done (its DramBanks cost: page
//             hit, miss, cache hit, outside) and the pipeline behind it has room (kInFlight);
//   bus       one word per clock, kMemToBus after the read; each output row of W words crosses
//             the bus as one transaction to a ResourceTarget (6 bytes per clock), which grants
//             the bus to one row at a time;
//   FIFO      a word enters DSP d's FIFO only after the DSP took the word `depth` before it
//             (back-pressure: the bus, and behind it the memory, wait);
//   DSP       takes a word kFifoToDsp after it entered and when it is free, busy
//             cycles_per_element, plus the light-1 pass after a slice of a plane;
//   master    the image transfer after the last DSP is done.
// The tests require its frame cycles to match the pin-level machine's within 1 % (equal where
// no FIFO fills; 0.3 % off under heavy back-pressure, where kInFlight approximates the
// pipeline's capacity) and its image to be bit-exact, over the box and with per-ray entry and
// exit (VirimFrame::ray_clip): skipped locations cost no clock, skipped elements no DSP time,
// as in the pin-level address generator, Sobel and DSPs.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "models/virim/rtl_models/dram_banks.h"
#include "models/virim/rtl_models/dsp_array.h"
#include "models/virim/rtl_models/fifo_series.h"
#include "models/virim/rtl_models/host_side.h"
#include "models/virim/rtl_models/master_cpu.h"
#include "models/virim/rtl_models/virim.h"
#include "tlm/common/resource.h"
#include "tlm/common/storage.h"

namespace vrw::tlmc::virim {

class VirimLt : public sc_core::sc_module, public rtl::virim::ModuleHostSide {
 public:
  SC_HAS_PROCESS(VirimLt);
  VirimLt(sc_core::sc_module_name name, const rtl::virim::VirimParams& p);
  const rtl::virim::VirimParams& params() const { return p_; }

  // Host side.
  void set_shape(int lut_value_bits, int slices) override { lut_bits_ = lut_value_bits, slices_ = slices; }
  std::vector<uint32_t>& register_words() override { return regs_; }
  size_t register_word_count() const override;
  rtl::virim::DramBanks& dram() override { return dram_; }
  std::vector<uint16_t>& density_table() override { return dlut_; }
  vrw::tlmc::BankedStorage<uint16_t>& weight_memories() override { return weights_; }
  std::vector<rtl::virim::RayRegisters>& ray_memory() override { return rays_; }
  void set_ray_shape(int width, int planes) override;
  const std::vector<int64_t>& frame_buffer() const override { return image_; }
  void request_start() override;
  bool busy() const override { return running_; }
  bool frame_done() const override { return frame_done_; }
  uint64_t frame_cycles() const override { return frame_cycles_; }
  const sc_core::sc_event& done_event() const override { return done_ev_; }
  sc_core::sc_time period() const { return T_; }

  // The same blocks and fields as the pin-level machine's block_stats().
  nlohmann::json block_stats() const { return stats_; }

 private:
  void run();
  void frame();
  rtl::virim::VirimParams p_;
  sc_core::sc_time T_;
  rtl::virim::DramBanks dram_;
  std::vector<uint16_t> dlut_;
  vrw::tlmc::BankedStorage<uint16_t> weights_;
  std::vector<rtl::virim::RayRegisters> rays_;
  std::vector<uint32_t> regs_;
  int lut_bits_ = 12, slices_ = 1;
  rtl::virim::VirimFrame frame_;
  std::vector<int64_t> image_;
  bool running_ = false, frame_done_ = false;
  uint64_t frame_cycles_ = 0;
  sc_core::sc_event start_ev_, done_ev_;
  nlohmann::json stats_;
  tlm_utils::simple_initiator_socket<VirimLt> bus_socket_{"bus_socket"};
  vrw::tlmc::ResourceTarget bus_;  // the 240 MB/s bus: one row of words at a time
};

}  // namespace vrw::tlmc::virim
