#include "models/virim/rtl_models/master_cpu.h"

#include <cmath>

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

void MasterCpuParams::validate(const std::string& who) const {
  check_range(who, "host link MB/s", link_mbytes_per_s, 0.001, 1e6);
  check_range(who, "clock MHz", clock_mhz, 0.001, 1e4);
}

MasterCpu::MasterCpu(sc_core::sc_module_name name, const MasterCpuParams& p, const DspArray& dsps)
    : ClockedBlock(name), p_(p), dsps_(dsps) {
  p_.validate(this->name());
  if (!ClockGroup::adopt([this] { tick(); })) on_clock(&MasterCpu::tick);
}

uint64_t MasterCpu::transfer_cycles(uint64_t bytes, const MasterCpuParams& p) {
  return uint64_t(std::ceil(double(bytes) * p.clock_mhz / p.link_mbytes_per_s));
}

void MasterCpu::configure(int width, int planes) {
  W_ = width, P_ = planes;
  image_.assign(size_t(W_) * size_t(P_) * 4, 0);
  armed_ = true;
  sending_ = false;
  st_ = {};
}

void MasterCpu::tick() {
  bool d = false;
  if (!rst_(rst)) {
    if (armed_ && dsp_done_(dsp_done)) {
      for (int pl = 0; pl < P_; ++pl) {
        const int64_t* src = dsps_.plane_pixels(pl);
        std::copy(src, src + size_t(W_) * 4, &image_[size_t(pl) * size_t(W_) * 4]);
      }
      st_.bytes = uint64_t(W_) * uint64_t(P_) * kPixelBytes;
      remaining_ = transfer_cycles(st_.bytes, p_);
      st_.transfer_cycles = remaining_;
      armed_ = false;
      sending_ = true;
    }
    if (sending_) {
      if (remaining_ > 0) --remaining_;
      if (remaining_ == 0) sending_ = false, d = true;
    } else {
      d = !armed_ && done_;
    }
  }
  drive(done, done_, d);
}

}  // namespace vrw::rtl::virim
