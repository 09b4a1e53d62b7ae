#include "models/passthrough/tlm/timing.h"

#include <vector>

#include "models/passthrough/rtl_models/latency.h"
#include "rtl_models/common/params.h"

namespace vrw::tlmc::passthrough {

void TimingParams::validate(const std::string& who) const {
  rtl::check_range(who, "lanes", lanes, 1, 64);
  rtl::check_range(who, "words", words, 1u, 1u << 20);
}

namespace {
ResourceParams scaler_params(const TimingParams& p, const std::string& who) {
  p.validate(who);
  ResourceParams r;
  r.clock_mhz = p.clock_mhz;
  r.bytes_per_cycle = unsigned(2 * p.lanes);  // one word of `lanes` 16-bit voxels per clock
  return r;
}
}  // namespace

PassthroughTiming::PassthroughTiming(sc_core::sc_module_name name, const TimingParams& p)
    : sc_module(name), p_(p), scaler_("Scaler", scaler_params(p, std::string(name))) {
  socket_.bind(scaler_.socket);
  SC_THREAD(run);
}

void PassthroughTiming::run() {
  namespace lat = rtl::passthrough::latency;
  tlm_utils::tlm_quantumkeeper qk;
  qk.reset();
  const sc_core::sc_time T = scaler_.params().period();
  std::vector<uint16_t> word(size_t(p_.lanes), 0);
  tlm::tlm_generic_payload tx;
  CycleStamp stamp;
  tx.set_extension(&stamp);
  uint64_t end = 0;
  for (uint32_t w = 0; w < p_.words; ++w) {
    stamp.ready = lat::kReaderFirstEdge + w;  // the reader drives a word per clock from edge 1
    tx.set_command(tlm::TLM_WRITE_COMMAND);
    tx.set_data_ptr(reinterpret_cast<unsigned char*>(word.data()));
    tx.set_data_length(unsigned(2 * word.size()));
    tx.set_streaming_width(unsigned(2 * word.size()));
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time d = sc_core::SC_ZERO_TIME;
    socket_->b_transport(tx, d);
    end = stamp.end;
    qk.set(T * double(end) - sc_core::sc_time_stamp());
    if (qk.need_sync()) qk.sync();
  }
  tx.clear_extension(&stamp);
  frame_cycles_ = end + lat::frame_tail();
  qk.set(T * double(frame_cycles_) - sc_core::sc_time_stamp());
  qk.sync();
  done_ = true;
}

}  // namespace vrw::tlmc::passthrough
