// Memory in transparent huge pages where the host has them, for large arrays read far apart
// (a volume's slices, a gradient cache, a table read at random): with 4 KiB pages such reads
// miss the TLB and walk the page tables. Blocks of 2 MiB and more are 2 MiB aligned and
// advised (Linux madvise; elsewhere, or when the kernel refuses, they are ordinary pages).
#pragma once
#include <cstddef>
#include <cstdlib>
#include <vector>

namespace vrw {

// Released with std::free; throws std::bad_alloc.
void* huge_page_alloc(size_t bytes);

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(huge_page_alloc(n * sizeof(T))); }
  void deallocate(T* p, size_t) { std::free(p); }
  bool operator==(const HugePageAllocator&) const { return true; }
  bool operator!=(const HugePageAllocator&) const { return false; }
};

}  // namespace vrw
