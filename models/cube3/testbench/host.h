// The host of a Cube-3 bench: drives the machine through its host interface exactly as host
// software would (testbench/common/host_driver.h). It loads the volume into the CFB row by
// row, writes the frame registers and LUTs, starts the frame, waits for the machine's done
// interrupt, reads the base-plane image back, and stops the simulation. The 2D warp to the
// final image runs afterwards on the host side (host_setup.h: host_warp).
// 4D (Section 5: "real-time 4D visualization of dynamically changing datasets"): a sequence of
// volumes of one size, each streamed into the CFB over the host link between frames, then its
// registers, its frame and its read-back; the simulation stops after the last.
#pragma once
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/cube3.h"
#include "reference/volume.h"
#include "testbench/common/host_driver.h"
#include "tlm/common/address_map.h"

namespace vrw::bench::cube3 {

class Cube3Host : public vrw::sc::HostDriver {
 public:
  SC_HAS_PROCESS(Cube3Host);
  // `map`: the host interface's address map; `registers`: the encoded frame registers;
  // `done`: the machine's done interrupt.
  Cube3Host(sc_core::sc_module_name name, const vrw::tlmc::AddressMap& map, const Volume& vol, int n,
            std::vector<uint32_t> registers, const sc_core::sc_event& done);
  struct Frame {
    const Volume* vol = nullptr;
    std::vector<uint32_t> registers;
  };
  Cube3Host(sc_core::sc_module_name name, const vrw::tlmc::AddressMap& map, std::vector<Frame> frames, int n,
            const sc_core::sc_event& done);

  // Results read back over TLM, per frame.
  struct Readback {
    std::vector<int64_t> base;  // 4 integers per pixel
    int base_width = 0, base_height = 0;
    uint64_t frame_cycles = 0;
    sc_core::sc_time load_start, load_end, frame_start, frame_end;  // load: the volume and registers
  };
  std::vector<Readback> readback;
  // The first frame's (one-frame benches).
  std::vector<int64_t> base;
  int base_width = 0, base_height = 0;
  uint64_t frame_cycles = 0;
  sc_core::sc_time load_time, frame_start, frame_end;
  bool finished = false;

 private:
  void run();
  const vrw::tlmc::AddressMap& map_;
  std::vector<Frame> frames_;
  int n_;
  const sc_core::sc_event& done_;
};

}  // namespace vrw::bench::cube3
