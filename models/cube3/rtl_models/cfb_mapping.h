// Cube-3's CFB mappings (see cfb.h): voxel (x,y,z) of an n^3 CFB -> memory module and address.
#pragma once
#include <string>

namespace vrw::rtl::cube3 {

enum class CfbMapping { kSkewed, kNaive };
const char* to_string(CfbMapping m);
CfbMapping cfb_mapping_from_string(const std::string& s);  // "skewed" | "naive"; throws param_error

// The mapping as a function: voxel (x,y,z) of an n^3 CFB -> module and address.
inline void cfb_map(CfbMapping m, int n, int x, int y, int z, int& module, int& address) {
  module = m == CfbMapping::kSkewed ? (x + y + z) & (n - 1) : z;
  address = y * n + x;
}

}  // namespace vrw::rtl::cube3
