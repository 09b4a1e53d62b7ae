// The cost layer of an in-order core (the SPU, and the PPE with its own figures): code is
// written on these operations, each of which computes its value and issues one instruction
// (or a counted sequence, for what the SPU has no instruction for). Time is what the code
// executes: an instruction issues when its operands are ready (every value carries the cycle
// it is ready), in program order, two per cycle when one goes to the even pipe and one to the
// odd pipe (SPU dual issue, [HB] 3.1); taken branches that were not hinted cost the mispredict
// penalty ([PAPER] IV: "a branch costs around 20 cycles").
//
// Values are computed with the host's IEEE single-precision arithmetic, rounded to nearest,
// every operation rounded on its own (fa, fm, fs: the SPU has them as separate instructions;
// the kernel never fuses a multiply and an add where the golden rounds twice). The real SPU
// rounds single precision by truncation ([PAPER] VIII) and its divide and exp are estimate +
// Newton sequences; this layer counts those sequences but computes the IEEE result, so the
// image can be compared bit for bit with the golden float path (see the model's README).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "models/cell/tlm/params.h"

namespace vrw::cellbe {

enum class Pipe : uint8_t { kEven, kOdd };

struct CoreStats {
  uint64_t instructions = 0, even = 0, odd = 0, dual_issued = 0;
  uint64_t dependency_stall_cycles = 0, branches = 0, branch_misses = 0, branch_miss_cycles = 0;
};

class Core {
 public:
  explicit Core(const CoreParams& p) : p_(p), predictor_(p.branch_predictor ? 4096 : 0, 1) {}
  const CoreParams& params() const { return p_; }
  uint64_t cycle() const { return cycle_; }  // the issue cursor: the next instruction issues at or after it
  // The core was blocked (DMA wait, mailbox) until t.
  void advance_to(uint64_t t) {
    if (t > cycle_) cycle_ = t, paired_ = true;
  }
  // Issues one instruction whose operands are ready at `ready`; returns when its result is.
  uint64_t issue(Pipe pipe, int latency, uint64_t ready) {
    uint64_t t = std::max(ready, cycle_);
    // Dual issue: the previous instruction went at cycle_ on the other pipe and was not paired.
    if (t == last_ && p_.dual_issue && !paired_ && pipe != last_pipe_) {
      paired_ = true;
      ++st_.dual_issued;
    } else {
      if (t <= last_) t = last_ + 1;
      paired_ = false;
    }
    if (t > cycle_ + 1) st_.dependency_stall_cycles += t - cycle_ - 1;
    // Extra instructions of the same operation (ops_per_instruction > 1): issue slots only.
    if (p_.ops_per_instruction > 1.0) {
      extra_ += p_.ops_per_instruction - 1.0;
      const uint64_t whole = uint64_t(extra_);
      extra_ -= double(whole);
      t += whole;
      st_.instructions += whole;
    }
    last_ = t;
    last_pipe_ = pipe;
    cycle_ = t;
    ++st_.instructions;
    ++(pipe == Pipe::kEven ? st_.even : st_.odd);
    return t + uint64_t(latency);
  }
  // A counted sequence of n dependent instructions (emulations: 64-bit multiply, divide, exp).
  uint64_t sequence(int even, int odd, int latency_each, uint64_t ready) {
    uint64_t r = ready;
    for (int i = 0; i < even + odd; ++i) r = issue(i < even ? Pipe::kEven : Pipe::kOdd, latency_each, r);
    return r;
  }
  // A conditional branch at static site `site`; `hinted`: the code hints it taken (hbr) on the SPU.
  void branch(bool taken, bool hinted, uint32_t site, uint64_t ready) {
    issue(Pipe::kOdd, 1, ready);
    ++st_.branches;
    bool predicted;
    if (p_.branch_predictor) {
      uint8_t& c = predictor_[site & 4095];
      predicted = c >= 2;
      c = taken ? uint8_t(std::min(3, c + 1)) : uint8_t(std::max(0, c - 1));
    } else {
      predicted = hinted;
    }
    if (predicted != taken) {
      ++st_.branch_misses;
      st_.branch_miss_cycles += uint64_t(p_.branch_miss);
      cycle_ += uint64_t(p_.branch_miss);
      paired_ = true;
    }
  }
  const CoreStats& stats() const { return st_; }

 private:
  CoreParams p_;
  uint64_t cycle_ = 0, last_ = 0;
  double extra_ = 0;
  Pipe last_pipe_ = Pipe::kEven;
  bool paired_ = true;
  std::vector<uint8_t> predictor_;
  CoreStats st_;
};

// A value in a register: up to four lanes and the cycle it is ready.
template <typename T, int N = 1>
struct Reg {
  T v[N];
  uint64_t t = 0;
  T operator[](int i) const { return v[i]; }
};
using F1 = Reg<float, 1>;
using F4 = Reg<float, 4>;
using I1 = Reg<int64_t, 1>;
using I4 = Reg<int64_t, 4>;

template <typename T, int N>
inline Reg<T, N> splat(T x, uint64_t t = 0) {
  Reg<T, N> r;
  for (int i = 0; i < N; ++i) r.v[i] = x;
  r.t = t;
  return r;
}

// Lane-wise operations: one instruction for all lanes.
struct Ops {
  Core& c;
  const CoreParams& p;
  explicit Ops(Core& core) : c(core), p(core.params()) {}

  template <typename T, int N, typename Fn>
  Reg<T, N> map2(const Reg<T, N>& a, const Reg<T, N>& b, Pipe pipe, int lat, Fn fn) {
    Reg<T, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = fn(a.v[i], b.v[i]);
    r.t = c.issue(pipe, lat, std::max(a.t, b.t));
    return r;
  }
  template <int N>
  Reg<float, N> fa(const Reg<float, N>& a, const Reg<float, N>& b) {
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x + y; });
  }
  template <int N>
  Reg<float, N> fs(const Reg<float, N>& a, const Reg<float, N>& b) {
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x - y; });
  }
  template <int N>
  Reg<float, N> fm(const Reg<float, N>& a, const Reg<float, N>& b) {
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x * y; });
  }
  // fcgt + selb: two instructions.
  template <int N>
  Reg<float, N> fmin(const Reg<float, N>& a, const Reg<float, N>& b) {
    Reg<float, N> m = map2(a, b, Pipe::kEven, p.fx, [](float x, float y) { return std::min(x, y); });
    m.t = c.issue(Pipe::kEven, p.fx, m.t);
    return m;
  }
  template <int N>
  Reg<float, N> fmax(const Reg<float, N>& a, const Reg<float, N>& b) {
    Reg<float, N> m = map2(a, b, Pipe::kEven, p.fx, [](float x, float y) { return std::max(x, y); });
    m.t = c.issue(Pipe::kEven, p.fx, m.t);
    return m;
  }
  // Reciprocal: frest (odd), fi, fnms, fma (even): the SDK's divide sequence; IEEE result.
  template <int N>
  Reg<float, N> frecip(const Reg<float, N>& a) {
    Reg<float, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = 1.0f / a.v[i];
    uint64_t t = c.issue(Pipe::kOdd, p.shuf, a.t);
    t = c.issue(Pipe::kEven, p.conv, t);
    t = c.issue(Pipe::kEven, p.fp, t);
    r.t = c.issue(Pipe::kEven, p.fp, t);
    return r;
  }
  // int -> float (csflt) and float -> int truncating (cflts): one even instruction each.
  template <int N>
  Reg<float, N> itof(const Reg<int64_t, N>& a) {
    Reg<float, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = float(a.v[i]);
    r.t = c.issue(Pipe::kEven, p.conv, a.t);
    return r;
  }
  template <int N>
  Reg<int64_t, N> ftoi(const Reg<float, N>& a) {
    Reg<int64_t, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = int64_t(int(a.v[i]));
    r.t = c.issue(Pipe::kEven, p.conv, a.t);
    return r;
  }
  template <int N, typename Fn>
  Reg<int64_t, N> ix(const Reg<int64_t, N>& a, const Reg<int64_t, N>& b, Fn fn) {  // simple fixed point
    return map2(a, b, Pipe::kEven, p.fx, fn);
  }
  template <int N>
  Reg<int64_t, N> isub(const Reg<int64_t, N>& a, const Reg<int64_t, N>& b) {
    return ix(a, b, [](int64_t x, int64_t y) { return x - y; });
  }
  // 32 x 32 -> 64-bit product: the SPU multiplies 16 x 16 bits (mpy, mpyh, mpyhhu, mpyu: 7
  // cycles, even) and adds the partial products with carries (cg, addx, shlqbyi: odd shuffles).
  template <int N>
  Reg<int64_t, N> imul64(const Reg<int64_t, N>& a, const Reg<int64_t, N>& b) {
    Reg<int64_t, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] * b.v[i];
    const uint64_t ready = std::max(a.t, b.t);
    if (p.mul64_native) {
      r.t = c.issue(Pipe::kEven, p.conv, ready);
      return r;
    }
    uint64_t t = ready;
    for (int k = 0; k < 4; ++k) t = std::max(t, c.issue(Pipe::kEven, p.conv, ready));  // 4 partial products
    t = c.issue(Pipe::kOdd, p.shuf, t);
    t = c.issue(Pipe::kEven, p.fx, t);
    t = c.issue(Pipe::kEven, p.fx, t);
    t = c.issue(Pipe::kOdd, p.shuf, t);
    r.t = c.issue(Pipe::kEven, p.fx, t);
    return r;
  }
  template <int N>
  Reg<int64_t, N> isub64(const Reg<int64_t, N>& a, const Reg<int64_t, N>& b) {  // bg, sfx: two instructions
    Reg<int64_t, N> r = isub(a, b);
    r.t = c.issue(Pipe::kEven, p.fx, r.t);
    return r;
  }
  // A shuffle/rotate that moves lanes (the result's lanes given by the caller).
  template <typename T, int N>
  Reg<T, N> shuffle(Reg<T, N> a, uint64_t ready_other = 0) {
    a.t = c.issue(Pipe::kOdd, p.shuf, std::max(a.t, ready_other));
    return a;
  }
  // A compare or select producing a value computed by the caller.
  template <typename T, int N>
  Reg<T, N> select(Reg<T, N> a, uint64_t ready_other = 0) {
    a.t = c.issue(Pipe::kEven, p.fx, std::max(a.t, ready_other));
    return a;
  }
  // Double-precision op (the SPU stalls issue on DP, [HB] app. B).
  double dop(double v, uint64_t ready, uint64_t* out) {
    *out = c.issue(Pipe::kEven, p.dp, ready);
    c.advance_to(c.cycle() + uint64_t(p.dp_stall));
    return v;
  }
};

}  // namespace vrw::cellbe
