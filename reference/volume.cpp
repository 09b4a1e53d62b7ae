#include "reference/volume.h"

#include <cmath>
#include <limits>

#include "reference/error.h"

namespace vrw {

const char* to_string(VoxelType t) {
  switch (t) {
    case VoxelType::kUInt8:
      return "uint8";
    case VoxelType::kUInt16:
      return "uint16";
    case VoxelType::kInt16:
      return "int16";
    case VoxelType::kFloat32:
      return "float32";
  }
  return "?";
}

VoxelType voxel_type_from_string(const std::string& s) {
  if (s == "uint8" || s == "u8" || s == "uchar") return VoxelType::kUInt8;
  if (s == "uint16" || s == "u16" || s == "ushort") return VoxelType::kUInt16;
  if (s == "int16" || s == "i16" || s == "short") return VoxelType::kInt16;
  if (s == "float32" || s == "float" || s == "f32") return VoxelType::kFloat32;
  throw param_error("unsupported voxel type '" + s + "' (use uint8, uint16, int16 or float32)");
}

int voxel_type_size(VoxelType t) {
  switch (t) {
    case VoxelType::kUInt8:
      return 1;
    case VoxelType::kUInt16:
    case VoxelType::kInt16:
      return 2;
    case VoxelType::kFloat32:
      return 4;
  }
  return 0;
}

double Volume::normalize(double native) const {
  if (window_hi == window_lo) return 0.0;
  double t = (native - window_lo) / (window_hi - window_lo);
  return t < 0 ? 0 : (t > 1 ? 1 : t);
}

uint64_t Volume::checksum() const {
  uint64_t h = 1469598103934665603ull;
  for (uint16_t v : data) {
    h = (h ^ (v & 0xff)) * 1099511628211ull;
    h = (h ^ (v >> 8)) * 1099511628211ull;
  }
  return h;
}

std::array<double, 3> Volume::extent() const {
  return {(dims[0] - 1) * spacing[0], (dims[1] - 1) * spacing[1], (dims[2] - 1) * spacing[2]};
}

void check_spacing(const std::array<double, 3>& s, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(s[a]) || s[a] <= 0)
      throw input_error(
          what, "spacing must be finite and positive (axis " + std::to_string(a) + " is " + std::to_string(s[a]) + ")");
  }
}

uint64_t check_volume_shape(const std::array<int64_t, 3>& dims, const std::array<double, 3>& spacing,
                            const std::string& what, size_t max_bytes) {
  uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 1)
      throw input_error(what,
                        "dimension " + std::to_string(a) + " is " + std::to_string(dims[a]) + " (must be at least 1)");
    if (dims[a] > std::numeric_limits<int>::max() || count > std::numeric_limits<uint64_t>::max() / uint64_t(dims[a]))
      throw input_error(what, "dimensions overflow");
    count *= uint64_t(dims[a]);
  }
  if (count > max_bytes / sizeof(uint16_t))
    throw input_error(what, "volume of " + std::to_string(count) + " voxels exceeds the " +
                                std::to_string(max_bytes >> 20) + " MiB limit");
  check_spacing(spacing, what);
  return count;
}

Volume make_volume(std::array<int64_t, 3> dims, std::array<double, 3> spacing, const std::string& what,
                   size_t max_bytes) {
  const uint64_t count = check_volume_shape(dims, spacing, what, max_bytes);
  Volume v;
  v.dims = {int(dims[0]), int(dims[1]), int(dims[2])};
  v.spacing = spacing;
  v.name = what;
  v.data.assign(size_t(count), 0);
  return v;
}

template <typename T>
void fill_from_native(Volume& v, const T* src, double lo, double hi) {
  v.window_lo = lo;
  v.window_hi = hi;
  const size_t n = v.voxel_count();
  const double scale = hi > lo ? 65535.0 / (hi - lo) : 0.0;
  for (size_t i = 0; i < n; ++i) {
    double t = (double(src[i]) - lo) * scale;
    if (!(t > 0)) t = 0;  // also catches NaN
    if (t > 65535) t = 65535;
    v.data[i] = uint16_t(std::lround(t));
  }
}

// The integer types map exactly; specialise them for speed and exactness.
template <>
void fill_from_native<uint8_t>(Volume& v, const uint8_t* src, double lo, double hi) {
  if (lo == 0 && hi == 255) {
    v.window_lo = lo;
    v.window_hi = hi;
    for (size_t i = 0, n = v.voxel_count(); i < n; ++i) v.data[i] = uint16_t(src[i] * 257);
    return;
  }
  v.window_lo = lo;
  v.window_hi = hi;
  const double scale = hi > lo ? 65535.0 / (hi - lo) : 0.0;
  for (size_t i = 0, n = v.voxel_count(); i < n; ++i) {
    double t = (double(src[i]) - lo) * scale;
    v.data[i] = uint16_t(std::lround(t < 0 ? 0 : (t > 65535 ? 65535 : t)));
  }
}

template void fill_from_native<uint16_t>(Volume&, const uint16_t*, double, double);
template void fill_from_native<int16_t>(Volume&, const int16_t*, double, double);
template void fill_from_native<float>(Volume&, const float*, double, double);

}  // namespace vrw
