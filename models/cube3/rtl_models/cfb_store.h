// The CFB's untimed functional core: n memory modules of n^2 voxels and the voxel-to-module
// mapping, shared by the pin-level CFB (cfb.h: ports, cycles, conflicts) and the TLM CFB target
// (tlm/cfb_target.h: transactions, annotated access time), so the two hold the same data the
// same way.
#pragma once
#include <cstdint>
#include <string>

#include "models/cube3/rtl_models/cfb_mapping.h"
#include "tlm/common/storage.h"

namespace vrw::rtl::cube3 {

class CfbStore {
 public:
  CfbStore(const std::string& who, int n, CfbMapping m) : n_(n), m_(m), mem_(who, size_t(n), size_t(n) * size_t(n)) {}
  int n() const { return n_; }
  CfbMapping mapping() const { return m_; }
  void map(int x, int y, int z, int& module, int& address) const { cfb_map(m_, n_, x, y, z, module, address); }
  // Beam position `pos` of the beam along `axis` with fixed coordinates (c0, c1) in ascending
  // axis order (axis x -> (y,z), y -> (x,z), z -> (x,y)).
  void beam_map(int axis, int c0, int c1, int pos, int& module, int& address) const {
    int c[3];
    c[axis] = pos;
    c[axis == 0 ? 1 : 0] = c0;
    c[axis == 2 ? 1 : 2] = c1;
    map(c[0], c[1], c[2], module, address);
  }
  uint16_t read(int module, int address) const { return mem_.read(size_t(module), size_t(address)); }
  void write(int module, int address, uint16_t v) { mem_.write(size_t(module), size_t(address), v); }
  // Unchecked, for the beam path after the request has been range-checked.
  uint16_t word(int module, int address) const { return mem_.at(size_t(module), size_t(address)); }

 private:
  int n_;
  CfbMapping m_;
  vrw::tlmc::BankedStorage<uint16_t> mem_;  // [module][address]
};

}  // namespace vrw::rtl::cube3
