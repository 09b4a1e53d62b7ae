// Volume readers: raw with explicit layout, NRRD (via teem), and generated
// datasets named "gen:<kind>:<n>". All failures throw vrw::Error naming the file.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "reference/volume.h"

namespace vrw {

struct RawLayout {
  std::array<int64_t, 3> dims{0, 0, 0};
  VoxelType type = VoxelType::kUInt8;
  bool big_endian = false;
  std::array<double, 3> spacing{1, 1, 1};
  int64_t header_bytes = 0;  // bytes to skip at the start of the file
};

struct LoadOptions {
  std::optional<std::array<double, 2>> window;  // native [lo, hi] -> [0, 65535]
  size_t max_bytes = size_t(4) << 30;           // refuse volumes larger than this
};

// Raw file: its size must equal header_bytes + product(dims) * type size exactly.
Volume load_raw(const std::string& path, const RawLayout& layout, const LoadOptions& opt = {});
// NRRD with attached (.nrrd) or detached (.nhdr) header, raw or gzip encoding.
Volume load_nrrd(const std::string& path, const LoadOptions& opt = {});
// Dispatch: "gen:..." -> generator, .nrrd/.nhdr -> NRRD, else raw (layout required).
Volume load_volume(const std::string& spec, const std::optional<RawLayout>& raw = {}, const LoadOptions& opt = {});

// Convert native samples (as read from disk, host order) into v.
void convert_native(Volume& v, const void* src, VoxelType type, const LoadOptions& opt);

}  // namespace vrw
