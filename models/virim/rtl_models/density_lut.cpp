#include "models/virim/rtl_models/density_lut.h"

#include "rtl_models/common/params.h"

namespace vrw::rtl::virim {

DensityLut::DensityLut(sc_core::sc_module_name name, int voxel_bits) : PipeStage(name), voxel_bits_(voxel_bits) {
  check_range(this->name(), "voxel bits", voxel_bits, 4, 16);
  lut_.assign(size_t(1) << voxel_bits, 0);
}

bool DensityLut::process(const Cell& in, Cell& out) {
  map(in, out, lut_, voxel_bits_);
  return true;
}

}  // namespace vrw::rtl::virim
