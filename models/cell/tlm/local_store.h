// An SPE's local store: 256 KB that code, stack and buffers are allocated in ([HB] ch.3; the
// SPU sees nothing else). Allocation is explicit and an overflow is an error naming what did
// not fit and what fills the store. DMA writes land when the MFC completes them; a load of
// bytes that a DMA is still writing (or a store into bytes a put is still reading) is a hazard,
// reported with the SPE, the tag and the address.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "reference/error.h"

namespace vrw::cellbe {

struct LsAllocation {
  std::string name;
  uint32_t base = 0, size = 0;
};

struct Hazard {
  std::string what;  // one line
  uint32_t lsa = 0;
  int tag = 0;
  uint64_t cycle = 0;
};

class LocalStore {
 public:
  LocalStore(std::string who, uint32_t bytes) : who_(std::move(who)), mem_(bytes, 0) {}
  uint32_t size() const { return uint32_t(mem_.size()); }
  uint32_t allocate(const std::string& name, uint32_t bytes, uint32_t align = 128) {
    const uint32_t base = (top_ + align - 1) & ~(align - 1);
    if (uint64_t(base) + bytes > mem_.size()) {
      std::string used;
      for (const auto& a : allocs_) used += (used.empty() ? "" : ", ") + a.name + " " + std::to_string(a.size);
      throw param_error(who_ + " local store: " + name + " (" + std::to_string(bytes) + " bytes) does not fit: " +
                        std::to_string(top_) + " of " + std::to_string(mem_.size()) + " bytes used (" + used + ")");
    }
    allocs_.push_back({name, base, bytes});
    top_ = base + bytes;
    return base;
  }
  const std::vector<LsAllocation>& allocations() const { return allocs_; }
  uint32_t high_water() const { return top_; }
  uint8_t* raw() { return mem_.data(); }

  // Pending DMA traffic (kept by the MFC).
  struct Pending {
    uint32_t lsa, size;
    int tag;
    bool get;  // get: writes the LS at `complete`; put: reads it until `complete`
    uint64_t complete;
    std::vector<uint8_t> data;
  };
  void add_pending(Pending p) { pending_.push_back(std::move(p)); }
  // Lands every get that has completed by `now`.
  void retire(uint64_t now) {
    size_t k = 0;
    for (size_t i = 0; i < pending_.size(); ++i) {
      Pending& p = pending_[i];
      if (p.complete <= now) {
        if (p.get) std::memcpy(mem_.data() + p.lsa, p.data.data(), p.size);
      } else {
        if (k != i) pending_[k] = std::move(p);
        ++k;
      }
    }
    pending_.resize(k);
  }
  uint64_t last_completion(uint32_t tag_mask) const {
    uint64_t t = 0;
    for (const auto& p : pending_)
      if (tag_mask >> p.tag & 1) t = std::max(t, p.complete);
    return t;
  }
  // The SPU reads [lsa, lsa+n) at `now` (write: stores into it). Returns the hazard, if any.
  bool check(uint32_t lsa, uint32_t n, uint64_t now, bool write, Hazard* h) {
    retire(now);
    if (uint64_t(lsa) + n > mem_.size())
      throw Error(kExitInternal, who_ + ": local-store access at 0x" + hex(lsa) + " beyond the store");
    for (const auto& p : pending_) {
      if (lsa >= p.lsa + p.size || p.lsa >= lsa + n) continue;
      if (!write && !p.get) continue;  // reading what a put reads: fine
      h->lsa = lsa;
      h->tag = p.tag;
      h->cycle = now;
      h->what = who_ + ": hazard: " + (write ? "store to" : "load from") + " local-store 0x" + hex(lsa) +
                " while DMA tag " + std::to_string(p.tag) +
                (p.get ? " (get) is still writing " : " (put) is still reading ") + "0x" + hex(p.lsa) + "+" +
                std::to_string(p.size) + " (completes at cycle " + std::to_string(p.complete) + ", access at " +
                std::to_string(now) + "; missing tag wait)";
      return true;
    }
    return false;
  }
  size_t pending() const { return pending_.size(); }
  static std::string hex(uint64_t v) {
    char b[32];
    std::snprintf(b, sizeof b, "%05llx", (unsigned long long)v);
    return b;
  }

 private:
  std::string who_;
  std::vector<uint8_t> mem_;
  std::vector<LsAllocation> allocs_;
  uint32_t top_ = 0;
  std::vector<Pending> pending_;
};

}  // namespace vrw::cellbe
