// A regular scalar volume as every caster and model sees it.
//
// Convention (design.md): dims (nx, ny, nz), x fastest in memory, voxel (i,j,k)
// sits at world position (i*sx, j*sy, k*sz); a sample outside the data reads 0.
//
// Datapath voxels. Whatever the file type, voxels are held as 16-bit unsigned
// "datapath values" (VOGUE and Cube-3 use 16-bit voxels), mapped linearly from
// the native range through a window [lo, hi] that becomes [0, 65535]:
//   uint8   : window [0, 255]        -> v * 257 (exact: 255 -> 65535)
//   uint16  : window [0, 65535]      -> v
//   int16   : window [-32768, 32767] -> v + 32768
//   float32 : window [min, max] of the data -> round((v-lo)/(hi-lo) * 65535)
// Any window can be given instead (values outside clamp). Transfer functions
// work on the normalised value d/65535 in [0, 1]; Volume::normalize() turns a
// native value into it, so users can write TF points in their data's units.
// A bit-accurate datapath narrower than 16 bits uses the top voxel_bits.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vrw {

enum class VoxelType { kUInt8, kUInt16, kInt16, kFloat32 };
const char* to_string(VoxelType t);
VoxelType voxel_type_from_string(const std::string& s);  // throws param_error
int voxel_type_size(VoxelType t);

struct Volume {
  std::array<int, 3> dims{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::vector<uint16_t> data;  // datapath values, x fastest
  VoxelType source_type = VoxelType::kUInt16;
  double window_lo = 0, window_hi = 65535;  // native values mapped to 0 and 65535
  std::string name;
  // The file's own orientation fields as read ("space left-posterior-superior, directions
  // (1,0,0) (0,1,0) (0,0,1)"), empty when it has none. Reported, not applied: world x, y, z
  // are always the voxel axes i, j, k scaled by the spacing (the directions' lengths).
  std::string orientation;

  size_t voxel_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t index(int i, int j, int k) const { return (size_t(k) * dims[1] + j) * dims[0] + i; }
  uint16_t at(int i, int j, int k) const { return data[index(i, j, k)]; }
  // Zero outside the data cube, as VIRIM's memory controller does.
  uint16_t at_or_zero(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) return 0;
    return data[index(i, j, k)];
  }
  // Native data value -> normalised TF domain [0,1] (clamped).
  double normalize(double native) const;
  // FNV-1a 64 over the datapath values (little-endian bytes): a stable checksum.
  uint64_t checksum() const;
  // World-space extent of the voxel centres: (n-1)*s per axis.
  std::array<double, 3> extent() const;
};

// Allocate a zeroed volume after checking that the size is sane: every dim >= 1,
// the product does not overflow and fits max_bytes. `what` names the source.
// Checks dims (at least 1, no overflow, within max_bytes of 16-bit voxels) and spacing without
// allocating; returns the voxel count. Readers call it before they trust a file's sizes.
uint64_t check_volume_shape(const std::array<int64_t, 3>& dims, const std::array<double, 3>& spacing,
                            const std::string& what, size_t max_bytes);
Volume make_volume(std::array<int64_t, 3> dims, std::array<double, 3> spacing, const std::string& what,
                   size_t max_bytes = size_t(4) << 30);
void check_spacing(const std::array<double, 3>& s, const std::string& what);

// Convert native samples to datapath values with the given window.
// lo == hi (a constant float volume) maps everything to 0.
template <typename T>
void fill_from_native(Volume& v, const T* src, double lo, double hi);

}  // namespace vrw
