// One VIRIM module at pin level: the geometry unit (address generator, eight-neighbour DRAM,
// density LUT, weight memory, interpolator, Sobel), the 240 MB/s bus, one FIFO per DSP, the
// DSP ray-casting unit and the local master CPU, on one clock (40 MHz). The host side
// (tlm/host_interface.h drives it) loads the memories and LUTs, writes the frame registers,
// starts a frame and reads the frame buffer back; everything is reloadable between frames.
//
//   address generator -> memory -> density LUT -> weight memory -> interpolator -> Sobel
//     -> bus -> FIFO[d] -> DSP d -> (DSP-local memory) -> master CPU -> host
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/bus.h"
#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/density_lut.h"
#include "models/virim/rtl_models/dsp_array.h"
#include "models/virim/rtl_models/dsp_fifos.h"
#include "models/virim/rtl_models/fifo_series.h"
#include "models/virim/rtl_models/host_side.h"
#include "models/virim/rtl_models/interpolator.h"
#include "models/virim/rtl_models/master_cpu.h"
#include "models/virim/rtl_models/neighbour_memory.h"
#include "models/virim/rtl_models/registers.h"
#include "models/virim/rtl_models/sobel.h"
#include "models/virim/rtl_models/weight_memory.h"
#include "rtl_models/common/handshake.h"

namespace vrw::rtl::virim {

struct VirimParams {
  double clock_mhz = 40;
  NeighbourMemoryParams memory;
  // Open choice: words per DSP FIFO. The geometry unit streams a plane's row of a slice (W
  // words) to one DSP before the next plane's; a FIFO shallower than a row makes the bus wait on
  // that one DSP while the others starve. 512 holds a row of the largest resampled volume
  // (512^3, Section 3.2).
  unsigned fifo_depth = 512;
  DspArrayParams dsp;
  MasterCpuParams master;
  int voxel_bits = 16, weight_frac_bits = 6, weight_bits = 16, density_bits = 16, grad_bits = 16;
  int trace_bank = 0, trace_dsp = 0;
  uint64_t inject_bus_drop = 0;      // fault injection: the bus loses every n-th word (0: never)
  uint64_t inject_weight_fault = 0;  // fault injection: every n-th location reads weight address a^1
  void validate(const std::string& who) const;
  nlohmann::json to_json() const;
};

// The frame registers decoded at start (so a bad frame fails in the host's transaction),
// checked against the hardware's widths and the loaded ray memory (`rays` entries).
VirimFrame decode_frame(const std::string& who, const VirimParams& p, const std::vector<uint32_t>& words,
                        int lut_value_bits, int slices, size_t rays);

struct FifoStats {
  uint64_t pushes = 0, pops = 0, full_cycles = 0, empty_cycles = 0;
  unsigned max_occupancy = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FifoStats, pushes, pops, full_cycles, empty_cycles, max_occupancy)

class Virim : public sc_core::sc_module, public ModuleHostSide {
 public:
  SC_HAS_PROCESS(Virim);
  // clock_signal: the clock is a real sc_clock (its waveform in a VCD); false: the machine's
  // process times itself (clock_edge()), the same edges at the same times and deltas without
  // the clock's two callbacks, its negedge timestep and its signal updates - about a sixth of
  // the pin-level run. The sc_clock is still there for the blocks' clk ports and the
  // watchdog's period, its first edge parked at the end of time.
  Virim(sc_core::sc_module_name name, const VirimParams& p, bool clock_signal = true);
  ~Virim() override;
  const VirimParams& params() const { return p_; }

  // Host side (the host interface calls these).
  void set_shape(int lut_value_bits, int slices) override { lut_bits_ = lut_value_bits, slices_ = slices; }
  std::vector<uint32_t>& register_words() override { return regs_; }
  size_t register_word_count() const override { return make_register_layout(lut_bits_, slices_).words(); }
  NeighbourMemory& memory() { return *mem_; }
  DramBanks& dram() override { return mem_->core(); }
  std::vector<uint16_t>& density_table() override { return lut_->table(); }
  tlmc::BankedStorage<uint16_t>& weight_memories() override { return wm_->memories(); }
  std::vector<RayRegisters>& ray_memory() override { return ag_->ray_memory(); }
  size_t ray_entries() const { return size_t(frame_.width + 2) * size_t(frame_.planes + 2); }
  void set_ray_shape(int width, int planes) override;
  const std::vector<int64_t>& frame_buffer() const override { return master_->image(); }
  void request_start() override;
  bool busy() const override { return running_ || start_requested_; }
  bool frame_done() const override { return frame_done_; }
  uint64_t frame_cycles() const override { return frame_cycles_; }
  const sc_core::sc_event& done_event() const override { return done_ev_; }
  const VirimFrame& frame() const { return frame_; }
  sc_core::sc_time period() const { return period_; }

  nlohmann::json block_stats() const;
  AddressGeneratorStats address_stats() const { return ag_->stats(); }
  NeighbourMemoryStats memory_stats() const { return mem_->stats(); }
  BusStats bus_stats() const { return bus_->stats(); }
  DspArrayStats dsp_stats() const { return dsps_->stats(); }
  std::vector<FifoStats> fifo_stats() const;
  MasterCpuStats master_stats() const { return master_->stats(); }
  const FifoSeries& fifo_series() const { return sampler_.series(); }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void control();
  void clock_edge();  // without the clock signal: a rising edge, control() one delta later
  void start_of_simulation() override;
  VirimParams p_;
  bool clock_signal_;
  sc_core::sc_time period_;
  sc_core::sc_clock clk_;
  sc_core::sc_event edge_ev_, control_ev_;
  ClockGroup blocks_;  // every block's tick, run by control() at each rising edge
  sc_core::sc_signal<bool> rst_{"rst"}, start_{"start"}, dsp_done_{"dsp_done"}, done_{"done"};
  Handshake<Location> ag_mem_{"ag_mem"};
  Handshake<Cell> mem_lut_{"mem_lut"}, lut_wm_{"lut_wm"};
  Handshake<Weighted> wm_ip_{"wm_ip"};
  Handshake<uint16_t> ip_sobel_{"ip_sobel"};
  Handshake<PlaneWord> sobel_bus_{"sobel_bus"};
  sc_core::sc_signal<BusWord> bus_data_{"bus_data"};
  sc_core::sc_vector<sc_core::sc_signal<bool>> bus_valid_, bus_ready_, dsp_valid_, dsp_ready_;
  sc_core::sc_vector<sc_core::sc_signal<BusWord>> dsp_data_;
  std::unique_ptr<AddressGenerator> ag_;
  std::unique_ptr<NeighbourMemory> mem_;
  std::unique_ptr<DensityLut> lut_;
  std::unique_ptr<WeightMemory> wm_;
  std::unique_ptr<Interpolator> ip_;
  std::unique_ptr<Sobel> sobel_;
  std::unique_ptr<Bus> bus_;
  std::unique_ptr<DspFifos> fifos_;
  std::unique_ptr<DspArray> dsps_;
  std::unique_ptr<MasterCpu> master_;
  std::vector<uint32_t> regs_;
  int lut_bits_ = 12, slices_ = 1;
  VirimFrame frame_;
  bool start_requested_ = false, running_ = false, frame_done_ = false, start_reg_ = false;
  uint64_t cycle_ = 0, start_cycle_ = 0, frame_cycles_ = 0;
  sc_core::sc_event done_ev_;
  FifoSampler sampler_;
};

}  // namespace vrw::rtl::virim
