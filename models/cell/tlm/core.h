// The cost layer of an in-order core (the SPU, and the PPE with its own figures): code is
// written on these operations, each of which computes its value and issues one instruction
// (or a counted sequence, for what the SPU has no instruction for). Time is what the code
// executes: an instruction issues when its operands are ready (every value carries the cycle
// it is ready), in program order, two per cycle when one goes to the even pipe and one to the
// odd pipe (SPU dual issue, [HB] 3.1); taken branches that were not hinted cost the mispredict
// penalty ([PAPER] IV: "a branch costs around 20 cycles").
//
// Values: CoreParams::float_mode. kIeee (default): the host's IEEE single precision, rounded to
// nearest, every operation rounded on its own (fa, fm, fs are separate SPU instructions; the
// kernel never fuses where the golden's default float path rounds twice), so the image
// compares bit for bit with that path. kSpe: the SPU's own single precision (spu_float below):
// every result truncated toward zero, denormal results flushed to zero, and madd / nmsub are
// one fused instruction that does not round the product; checked against the golden's
// SPE-order float mode. Divide and exp are estimate + Newton sequences on the SPU; the layer
// counts those sequences, and computes the correctly rounded (kIeee) or correctly truncated
// (kSpe) value: the frest table is not public bit for bit (see the model's README).
#pragma once
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

#include "models/cell/tlm/params.h"

namespace vrw::cellbe {

enum class Pipe : uint8_t { kEven, kOdd };

// The SPU's single-precision arithmetic: round toward zero, denormals flushed to zero.
// Why double works: a float has 24 significand bits, so a product of two floats (48 bits) is
// exact in double. A sum (or a*b + c) may not be, so it is split into its double value s and
// the exact error e (Knuth's TwoSum, exact in round-to-nearest double): the true result is
// s + e with |e| <= half an ulp of s. Truncating s to float is then the truncation of the true
// result, except when s itself is a float and e points toward zero: then the true result is
// just inside |s| and truncates to the next float toward zero. A quotient of two floats is
// never within 2^-47 (relative) of a float unless equal to it, far more than the double's
// rounding, so truncating the double quotient is exact too. Inputs are floats the SPU made,
// so they are never denormal; the SPU's extended range (no infinities) is not needed here:
// the kernel's values stay far below 2^127.
namespace spu_float {
inline float ftz(float f) { return std::fabs(f) < FLT_MIN ? std::copysign(0.0f, f) : f; }
// s + e (exact) truncated toward zero.
inline float truncate(double s, double e = 0) {
  float f = float(s);
  if (std::fabs(double(f)) > std::fabs(s)) f = std::nextafter(f, 0.0f);
  if (double(f) == s && e != 0 && (e < 0) != (s < 0) && s != 0) f = std::nextafter(f, 0.0f);
  return ftz(f);
}
inline float sum(double a, double b) {
  const double s = a + b, bb = s - a, e = (a - (s - bb)) + (b - bb);
  return truncate(s, e);
}
inline float add(float a, float b) { return sum(a, b); }
inline float sub(float a, float b) { return sum(a, -double(b)); }
inline float mul(float a, float b) { return truncate(double(a) * double(b)); }
inline float madd(float a, float b, float c) { return sum(double(a) * double(b), c); }      // fma: a*b + c
inline float nmsub(float a, float b, float c) { return sum(c, -(double(a) * double(b))); }  // fnms: c - a*b
inline float div(float a, float b) { return truncate(double(a) / double(b)); }
inline float exp(float a) { return truncate(std::exp(double(a))); }  // CHOICE: truncated exp (see README)
inline float from_int(int64_t v) { return truncate(double(v)); }     // csflt truncates (|v| < 2^53 here)
}  // namespace spu_float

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
  bool spe() const { return p.float_mode == FloatMode::kSpe; }
  template <int N>
  Reg<float, N> fa(const Reg<float, N>& a, const Reg<float, N>& b) {
    if (spe()) return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return spu_float::add(x, y); });
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x + y; });
  }
  template <int N>
  Reg<float, N> fs(const Reg<float, N>& a, const Reg<float, N>& b) {
    if (spe()) return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return spu_float::sub(x, y); });
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x - y; });
  }
  template <int N>
  Reg<float, N> fm(const Reg<float, N>& a, const Reg<float, N>& b) {
    if (spe()) return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return spu_float::mul(x, y); });
    return map2(a, b, Pipe::kEven, p.fp, [](float x, float y) { return x * y; });
  }
  // a * b + c and c - a * b. kSpe: fma / fnms, one even instruction, the product not rounded.
  // kIeee: fm then fa / fs, two instructions, each rounded (the golden's default float path).
  template <int N>
  Reg<float, N> madd(const Reg<float, N>& a, const Reg<float, N>& b, const Reg<float, N>& c) {
    if (!spe()) return fa(fm(a, b), c);
    Reg<float, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = spu_float::madd(a.v[i], b.v[i], c.v[i]);
    r.t = c_issue_fp(std::max({a.t, b.t, c.t}));
    return r;
  }
  template <int N>
  Reg<float, N> nmsub(const Reg<float, N>& a, const Reg<float, N>& b, const Reg<float, N>& c) {
    if (!spe()) return fs(c, fm(a, b));
    Reg<float, N> r;
    for (int i = 0; i < N; ++i) r.v[i] = spu_float::nmsub(a.v[i], b.v[i], c.v[i]);
    r.t = c_issue_fp(std::max({a.t, b.t, c.t}));
    return r;
  }
  uint64_t c_issue_fp(uint64_t ready) { return c.issue(Pipe::kEven, p.fp, ready); }
  // Values of the counted sequences (divide, exp), in the core's float mode.
  float div_value(float a, float b) const { return spe() ? spu_float::div(a, b) : a / b; }
  float exp_value(float a) const { return spe() ? spu_float::exp(a) : std::exp(a); }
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
    for (int i = 0; i < N; ++i) r.v[i] = div_value(1.0f, a.v[i]);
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
    for (int i = 0; i < N; ++i) r.v[i] = spe() ? spu_float::from_int(a.v[i]) : float(a.v[i]);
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
