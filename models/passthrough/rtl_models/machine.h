// The skeleton machine: an input memory the host fills, a reader streaming it a word of `lanes`
// voxels per clock into the Scaler, and a writer putting the Scaler's words into an output
// memory the host reads back. Frame registers (gain, shift, words) are a RegisterLayout the
// host writes; the machine decodes them at start. Frame cycles: start edge to last write.
#pragma once
#include <memory>
#include <string>
#include <systemc>
#include <vector>

#include "models/passthrough/rtl_models/scaler.h"
#include "rtl_models/common/handshake.h"
#include "rtl_models/common/register_file.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::passthrough {

struct MachineParams {
  int lanes = 4;
  int max_words = 1 << 14;  // words of `lanes` voxels in each memory
  double clock_mhz = 100;
  void validate(const std::string& who) const;
};

struct MachineFrame {
  ScalerFrame scaler;
  uint32_t words = 0;
};
RegisterLayout<MachineFrame> register_layout(const MachineParams& p);

class Machine : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Machine);
  Machine(sc_core::sc_module_name name, const MachineParams& p);
  const MachineParams& params() const { return p_; }
  // Host side.
  size_t register_count() const { return regs_.size(); }
  void write_register(size_t i, uint32_t v);
  vrw::tlmc::BankedStorage<uint16_t>& input() { return in_; }
  const vrw::tlmc::BankedStorage<uint16_t>& output() const { return out_; }
  void request_start();
  bool busy() const { return running_ || start_req_; }
  bool done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_ev_; }
  uint64_t frame_cycles() const { return frame_cycles_; }
  const Scaler& scaler() const { return *scaler_; }
  void trace(vrw::sc::VcdTrace& tf) const;

  sc_core::sc_clock clk;

 private:
  void tick();
  void control();
  void reader();
  void writer();
  MachineParams p_;
  RegisterWords regs_{"passthrough registers", 0};
  MachineFrame f_;
  vrw::tlmc::BankedStorage<uint16_t> in_, out_;
  bool start_req_ = false, running_ = false, done_ = false;
  uint64_t cycle_ = 0, start_cycle_ = 0, frame_cycles_ = 0;
  uint32_t next_read_ = 0, written_ = 0;
  bool reading_ = false;
  sc_core::sc_event done_ev_;
  sc_core::sc_signal<bool> rst_{"rst"};
  Handshake<LaneVec<uint16_t>> to_scaler_{"to_scaler"}, from_scaler_{"from_scaler"};
  LaneVec<uint16_t> word_;
  std::unique_ptr<Scaler> scaler_;
};

}  // namespace vrw::rtl::passthrough
