// The local master CPU (Section 3.3): "collects all scan lines of the final image from the
// DSP memories and transfers the results to the host system". When the DSPs are done it
// copies each plane's pixels from DSP-local memory into the frame buffer the host reads,
// taking bytes / host-link bandwidth (a parameter) of the module clock: the frame is done when
// the image has reached the host. Pixels go as four 32-bit words (RGBA, accum_bits fraction),
// what the host reads back.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/dsp_array.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

struct MasterCpuParams {
  double link_mbytes_per_s = 40;  // open choice: a VME-class host link
  double clock_mhz = 40;
  void validate(const std::string& who) const;
};

struct MasterCpuStats {
  uint64_t bytes = 0, transfer_cycles = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MasterCpuStats, bytes, transfer_cycles)

class MasterCpu : public ClockedBlock {
 public:
  static constexpr unsigned kPixelBytes = 16;
  sc_core::sc_in<bool> dsp_done{"dsp_done"};
  sc_core::sc_out<bool> done{"done"};

  MasterCpu(sc_core::sc_module_name name, const MasterCpuParams& p, const DspArray& dsps);
  void configure(int width, int planes);
  // The frame buffer: planes x W x RGBA.
  const std::vector<int64_t>& image() const { return image_; }
  const MasterCpuStats& stats() const { return st_; }
  // Clocks to send `bytes` to the host: ceil(bytes x clock / link bandwidth).
  static uint64_t transfer_cycles(uint64_t bytes, const MasterCpuParams& p);

 private:
  void tick();
  MasterCpuParams p_;
  const DspArray& dsps_;
  int W_ = 1, P_ = 1;
  bool armed_ = false, sending_ = false, done_ = false;  // done_: what done holds
  uint64_t remaining_ = 0;
  std::vector<int64_t> image_;
  MasterCpuStats st_;
  Pin<bool> rst_, dsp_done_;  // the input lines, read without the port call
};

}  // namespace vrw::rtl::virim
