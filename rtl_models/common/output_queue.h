// The two-entry output register of a block that must accept one item per clock behind a
// registered ready: ready written at edge e promises acceptance at e+1, so while the item at
// the head waits for the consumer, one more can arrive (docs/model-pattern.md, handshakes).
// Plain storage, no SystemC: the block calls it from its clocked process.
#pragma once
#include <array>
#include <cstddef>
#include <utility>

#include "reference/error.h"

namespace vrw::rtl {

template <typename T, size_t N = 2>
class OutputQueue {
 public:
  OutputQueue() = default;
  explicit OutputQueue(const T& init) { slots_.fill(init); }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == N; }
  size_t size() const { return count_; }
  // The slot the next push writes (so a block can fill it in place, keeping vector sizes).
  T& back_slot() {
    if (full()) throw Error(kExitInternal, "OutputQueue: push into a full queue (ready was ignored)");
    return slots_[(head_ + count_) % N];
  }
  void push() { back_slot(), ++count_; }
  void push(T v) { back_slot() = std::move(v), ++count_; }
  T& front() { return slots_[head_]; }
  const T& front() const { return slots_[head_]; }
  void pop() {
    if (empty()) throw Error(kExitInternal, "OutputQueue: pop from an empty queue");
    head_ = (head_ + 1) % N, --count_;
  }
  void clear() { head_ = count_ = 0; }

 private:
  std::array<T, N> slots_{};
  size_t head_ = 0, count_ = 0;
};

}  // namespace vrw::rtl
