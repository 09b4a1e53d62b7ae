// What the host sees of one VIRIM module, whatever models it: the memories and LUTs it loads,
// the frame registers, start, done and the frame buffer. The pin-level machine (virim.h) and
// the loosely-timed module (tlm/module_model.h) both implement it, so one host interface
// (tlm/host_interface.h) and one host (testbench/host.h) drive either.
#pragma once
#include <cstdint>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/dram_banks.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::virim {

class ModuleHostSide {
 public:
  virtual ~ModuleHostSide() = default;
  virtual void set_shape(int lut_value_bits, int slices) = 0;
  virtual std::vector<uint32_t>& register_words() = 0;
  virtual size_t register_word_count() const = 0;
  virtual DramBanks& dram() = 0;
  virtual std::vector<uint16_t>& density_table() = 0;
  virtual tlmc::BankedStorage<uint16_t>& weight_memories() = 0;
  virtual std::vector<RayRegisters>& ray_memory() = 0;
  virtual void set_ray_shape(int width, int planes) = 0;  // sizes the ray memory before the host loads it
  virtual const std::vector<int64_t>& frame_buffer() const = 0;
  virtual void request_start() = 0;
  virtual bool busy() const = 0;
  virtual bool frame_done() const = 0;
  virtual uint64_t frame_cycles() const = 0;
  virtual const sc_core::sc_event& done_event() const = 0;
};

}  // namespace vrw::rtl::virim
