// The host of a VOGUE bench: a TLM-2.0 initiator (HostDriver) that drives the unit through its
// host interface as host software would: it loads the volume into VoluMem one x-row per
// transaction, writes the frame registers and LUTs, sends the ray table, starts the frame,
// waits for the done interrupt, reads the frame buffer back and stops the simulation.
#pragma once
#include <cstdint>
#include <systemc>
#include <vector>

#include "models/vogue/testbench/host_setup.h"
#include "reference/volume.h"
#include "testbench/common/host_driver.h"
#include "tlm/common/address_map.h"

namespace vrw::bench::vogue {

class VogueHost : public vrw::sc::HostDriver {
 public:
  SC_HAS_PROCESS(VogueHost);
  // `registers`, `rays`: the encoded words; `done` the unit's done interrupt.
  VogueHost(sc_core::sc_module_name name, const Volume& vol, const tlmc::AddressMap& map,
            std::vector<uint32_t> registers, std::vector<uint32_t> rays, const sc_core::sc_event& done);

  // Read back over TLM.
  std::vector<int64_t> pixels;  // R, G, B, A per pixel
  int width = 0, height = 0;
  uint64_t frame_cycles = 0;
  sc_core::sc_time load_time, frame_start, frame_end;
  bool finished = false;

 private:
  void run();
  void write_words(uint64_t base, const std::vector<uint32_t>& w);
  const Volume& vol_;
  const tlmc::AddressMap& map_;
  std::vector<uint32_t> regs_, rays_;
  const sc_core::sc_event& done_;
};

}  // namespace vrw::bench::vogue
