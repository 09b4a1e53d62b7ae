// A target's address map: named regions with a base, a size and the element size accesses
// must be aligned to. A TLM target decodes every transaction through it (region and offset,
// or an address error), and the host driver takes region bases from the same map, so host
// and target agree; describe() prints the map for the docs and --help.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "reference/error.h"

namespace vrw::tlmc {

struct AddressRegion {
  std::string name;
  uint64_t base = 0, size = 0;
  unsigned align = 1;  // accesses start and end on multiples of this (element size)
  bool readable = true, writable = true;
  std::string what;  // one line for describe()
};

class AddressMap {
 public:
  explicit AddressMap(std::string who) : who_(std::move(who)) {}
  // Regions may not overlap; returns the region's index.
  size_t add(AddressRegion r) {
    if (r.size == 0 || r.align == 0) throw param_error(who_ + ": region " + r.name + " is empty or unaligned");
    for (const auto& o : regions_)
      if (r.base < o.base + o.size && o.base < r.base + r.size)
        throw param_error(who_ + ": region " + r.name + " overlaps " + o.name);
    regions_.push_back(std::move(r));
    return regions_.size() - 1;
  }
  const AddressRegion& region(size_t i) const { return regions_.at(i); }
  const AddressRegion& region(const std::string& name) const {
    for (const auto& r : regions_)
      if (r.name == name) return r;
    throw Error(kExitInternal, who_ + ": no region " + name);
  }
  uint64_t base(const std::string& name) const { return region(name).base; }

  // The region that holds [addr, addr + len) with the region's alignment, or -1.
  int decode(uint64_t addr, uint64_t len, bool write, uint64_t& offset) const {
    for (size_t i = 0; i < regions_.size(); ++i) {
      const auto& r = regions_[i];
      if (addr < r.base || addr - r.base >= r.size) continue;
      offset = addr - r.base;
      if (len == 0 || len > r.size - offset || offset % r.align || len % r.align) return -1;
      if (write ? !r.writable : !r.readable) return -1;
      return int(i);
    }
    return -1;
  }

  std::string describe() const {
    std::string s = who_ + " address map:\n";
    char line[256];
    for (const auto& r : regions_) {
      std::snprintf(line, sizeof line, "  0x%08llx..0x%08llx  %-10s %s%s  %s\n", (unsigned long long)r.base,
                    (unsigned long long)(r.base + r.size - 1), r.name.c_str(), r.readable ? "r" : "-",
                    r.writable ? "w" : "-", r.what.c_str());
      s += line;
    }
    return s;
  }

 private:
  std::string who_;
  std::vector<AddressRegion> regions_;
};

}  // namespace vrw::tlmc
