// The host of one VIRIM module: a TLM initiator that does what the host software does - load
// the volume, density LUT, weight memories, ray table and frame registers over the host link,
// start the frame, wait for the module's done interrupt, read the frame buffer back.
#pragma once
#include <functional>
#include <systemc>
#include <vector>

#include "models/virim/testbench/host_setup.h"
#include "models/virim/tlm/host_interface.h"
#include "reference/error.h"
#include "reference/volume.h"
#include "testbench/common/host_driver.h"

namespace vrw::bench::virim {

class VirimHost : public sc::HostDriver {
 public:
  VirimHost(sc_core::sc_module_name name, const Volume& vol, const HostSetup& setup, int module,
            const sc_core::sc_event& irq, std::function<void()> on_done);
  std::vector<int64_t> pixels;  // the module's planes x W x RGBA, read back
  uint64_t frame_cycles = 0;
  sc_core::sc_time frame_start;
  uint64_t bulk_bytes = 0;  // loaded and read back through the debug path (time modelled)

 private:
  void run();
  void bulk(tlm::tlm_command cmd, uint64_t base, void* data, size_t bytes);
  const Volume& vol_;
  const HostSetup& h_;
  int module_;
  const sc_core::sc_event& irq_;
  std::function<void()> on_done_;
};

}  // namespace vrw::bench::virim
