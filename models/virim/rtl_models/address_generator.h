// VIRIM's address generation (Section 3.2): "for each scanline of light rays, the starting
// point of the ray and the vector to the next resample location are stored. Address
// generation hardware generates the positions of the sampling points, whereby the rounded X-,
// Y-, Z-components denote the addresses of the neighbors in the original dataset."
//
// The host stores per ray (u, v) its start P0 and step DP in the ray memory (index space,
// pos_frac_bits F fraction; the golden resampler's RayAddress). The generator walks the
// resampled grid slice by slice (k = -1..K), and within a slice row by row (v = v0-1..v1, the
// module's planes and the Sobel's border rows), column by column (u = -1..W); a position
// register per ray steps by DP in fixed point each slice, so P_k = P0 + (k+1) DP exactly.
// Per location (the golden's stages 1-2):
//   R = P + 2^(F-b-1); cell = R >> F; fraction f = (R mod 2^F) >> (F-b); waddr = fx<<2b | fy<<b | fz.
// Open choice: slice-major order. It keeps all DSPs busy at once (each gets a W-element row of
// each of its planes per slice) and lets the Sobel run on line buffers; the per-ray position
// registers are the price. One location per clock into a two-entry output register.
// Per-ray entry and exit (AddressConfig::clip): every position register still steps each
// slice, but a location outside its ray's gen_lo..gen_hi is not generated; the generator steps
// over any run of them in the clock it emits the next generated one (skipping costs no clock,
// as the TLM module assumes), so nothing enters the pipeline for a skipped location. The Sobel
// and the DSPs read the same ranges (ray memory; the DSPs' copy in their local memory) and fill
// the skipped positions themselves.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "rtl_models/common/output_queue.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

struct RayRegisters {
  int64_t p0[3] = {}, dp[3] = {};
  // Per-ray entry and exit (frames with ray clipping, VirimFrame::ray_clip): the slices (from
  // -1) whose locations the geometry unit generates, and those whose words it sends to the
  // DSP; inclusive, lo > hi for none. Unused without clipping.
  int32_t gen_lo = -1, gen_hi = -2, word_lo = -1, word_hi = -2;
};

// Frame configuration of the generator (decoded from the frame registers at start).
struct AddressConfig {
  int width = 1, rows = 3, slices = 1;  // W, module planes + 2 border rows, K
  int pos_frac_bits = 16, weight_frac_bits = 6;
  bool centres = false;  // data cube kCentres: flag locations outside the centres' box
  bool clip = false;     // per-ray entry and exit: generate only gen_lo..gen_hi of each ray
  int dims[3] = {1, 1, 1};
  void validate(const std::string& who) const;
};

struct AddressGeneratorStats {
  uint64_t cycles = 0, locations = 0, output_stall_cycles = 0, idle_cycles = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AddressGeneratorStats, cycles, locations, output_stall_cycles, idle_cycles)

class AddressGenerator : public ClockedBlock {
 public:
  sc_core::sc_in<bool> start{"start"};  // pulse: begin a frame with the loaded rays
  sc_core::sc_out<bool> out_valid{"out_valid"};
  sc_core::sc_in<bool> out_ready{"out_ready"};
  sc_core::sc_out<Location> out_data{"out_data"};

  explicit AddressGenerator(sc_core::sc_module_name name);
  // Host side: the ray memory, (W+2) x rows entries, ray (u, r) at r*(W+2) + (u+1).
  std::vector<RayRegisters>& ray_memory() { return rays_; }
  void configure(const AddressConfig& c);
  bool busy() const { return running_ || !q_.empty(); }
  const AddressGeneratorStats& stats() const { return st_; }
  void trace(vrw::sc::VcdTrace& tf) const;
  // The location of position P (stages 1-2), for the block and its tests.
  static Location split(const int64_t P[3], const AddressConfig& c);

 private:
  void tick();
  size_t ray() const { return size_t(r_) * size_t(c_.width + 2) + size_t(u_ + 1); }
  void advance();  // the counters to the next location (running_ false after the last)
  void skip();     // with clipping: step over locations outside their rays' ranges, in no time
  AddressConfig c_;
  std::vector<RayRegisters> rays_;
  std::vector<int64_t> pos_;  // 3 per ray: the position registers
  bool running_ = false;
  int u_ = 0, r_ = 0, k_ = 0;  // the counters (traced as registers: nothing outside reads them)
  OutputQueue<Location, 2> q_;
  bool valid_ = false;  // what out_valid and out_data hold
  Location data_;
  Pin<bool> rst_, start_, out_ready_;  // the input lines, read without the port call
  AddressGeneratorStats st_;
};

}  // namespace vrw::rtl::virim
