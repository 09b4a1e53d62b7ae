// The host of a Cube-3 bench: a TLM-2.0 initiator that drives the machine
// through its host interface exactly as host software would. It loads the
// volume into the CFB row by row, writes the frame registers and LUTs, starts
// the frame, waits for the machine's done interrupt, reads the base-plane
// image back, and stops the simulation. The 2D warp to the final image runs
// afterwards on the host side (cube3_host_setup.h: host_warp).
#pragma once
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <string>
#include <vector>

#include "cube3.h"
#include "volume.h"

namespace vrw::bench::cube3 {

class Cube3Host : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Cube3Host> socket{"socket"};
  SC_HAS_PROCESS(Cube3Host);
  // `registers`: the encoded frame registers; `done` the machine's done interrupt.
  Cube3Host(sc_core::sc_module_name name, const Volume& vol, int n, std::vector<uint32_t> registers,
            const sc_core::sc_event& done);

  // Results read back over TLM.
  std::vector<int64_t> base;  // 4 integers per pixel
  int base_width = 0, base_height = 0;
  uint64_t frame_cycles = 0;
  sc_core::sc_time load_time, frame_start, frame_end;
  bool finished = false;

 private:
  void run();
  void access(tlm::tlm_command cmd, uint64_t addr, void* data, unsigned len, sc_core::sc_time& delay);
  uint32_t read32(uint64_t addr, sc_core::sc_time& delay);
  const Volume& vol_;
  int n_;
  std::vector<uint32_t> regs_;
  const sc_core::sc_event& done_;
};

}  // namespace vrw::bench::cube3
