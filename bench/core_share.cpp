// How much of a second core does this machine's second CPU give? Two loops, each timed on one CPU
// alone and then on both CPUs at once (a copy per CPU, pinned):
//   - throughput: 16 independent SSE multiply-add chains, enough to keep the FP units busy;
//   - latency: one dependent 64-bit multiply chain, one operation in flight at a time;
//   - memory: a read and a write pass over a 64 MiB buffer per copy (far beyond the caches).
// On two real cores both copies run as fast as one. On two hardware threads of one core (SMT, as a
// VM's vCPUs may be without saying so) the throughput copies share the FP units and each slows
// down, while the latency copies barely notice. A compute-bound caster's 2-thread speed-up is
// bounded by 2 / (the throughput slowdown), a memory-bound one's by 2 / (the memory slowdown);
// bench/thread_scaling.sh prints these beside its figures.
// Usage: core_share [ROUNDS]   (one JSON line; each figure is the best of ROUNDS)
#include <emmintrin.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

__attribute__((noinline)) float throughput_loop(long n) {
  constexpr int kChains = 16;
  __m128 a[kChains];
  for (int i = 0; i < kChains; ++i) a[i] = _mm_set1_ps(1.0f + float(i) * 1e-3f);
  const __m128 m = _mm_set1_ps(0.9999f), c = _mm_set1_ps(1e-4f);
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < kChains; ++i) a[i] = _mm_add_ps(_mm_mul_ps(a[i], m), c);
  float r = 0;
  for (int i = 0; i < kChains; ++i) r += _mm_cvtss_f32(a[i]);
  return r;
}

__attribute__((noinline)) long latency_loop(long n) {
  long x = 12345;
  for (long k = 0; k < n; ++k) x = x * 6364136223846793005L + 1442695040888963407L;
  return x;
}

// Each pass reads every 64-byte line of the buffer and writes it back, plus one.
__attribute__((noinline)) long memory_loop(std::vector<long>& buf, int passes) {
  long sum = 0;
  for (int p = 0; p < passes; ++p)
    for (size_t i = 0; i < buf.size(); i += 8) sum += buf[i]++;
  return sum;
}

volatile float g_sink_f;
volatile long g_sink_l;

// Run `copies` concurrent copies of f, copy i pinned to CPU i; each copy times its own work
// (f returns its seconds), and the slower copy's time is returned.
template <typename F>
double run(F f, int copies) {
  double t[2] = {0, 0};
  std::thread th[2];
  for (int i = 0; i < copies; ++i)
    th[i] = std::thread([&f, &t, i] {
      pin(i);
      t[i] = f();
    });
  for (int i = 0; i < copies; ++i) th[i].join();
  return std::max(t[0], t[1]);
}

// The seconds f() takes.
template <typename F>
double timed(F f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 3;
  if (rounds < 1 || rounds > 100) {
    std::fprintf(stderr, "core_share: ROUNDS must be 1..100\n");
    return 2;
  }
  if (std::thread::hardware_concurrency() < 2) {
    std::fprintf(stderr, "core_share: this machine has one CPU\n");
    return 2;
  }
  auto thr = [] { return timed([] { g_sink_f = throughput_loop(60000000); }); };
  auto lat = [] { return timed([] { g_sink_l = latency_loop(300000000); }); };
  auto mem = [] {
    std::vector<long> buf(size_t(64) << 20 >> 3, 1);  // 64 MiB, its pages faulted in before the timed passes
    g_sink_l = memory_loop(buf, 1);
    return timed([&] { g_sink_l = memory_loop(buf, 30); });
  };
  double t1 = 1e30, t2 = 1e30, l1 = 1e30, l2 = 1e30, m1 = 1e30, m2 = 1e30;
  for (int r = 0; r < rounds; ++r) {  // interleaved: noise hits alone and both alike
    t1 = std::min(t1, run(thr, 1));
    t2 = std::min(t2, run(thr, 2));
    l1 = std::min(l1, run(lat, 1));
    l2 = std::min(l2, run(lat, 2));
    m1 = std::min(m1, run(mem, 1));
    m2 = std::min(m2, run(mem, 2));
  }
  std::printf(
      "{\"throughput_alone_s\": %.4f, \"throughput_both_s\": %.4f, \"throughput_slowdown\": %.3f, "
      "\"latency_alone_s\": %.4f, \"latency_both_s\": %.4f, \"latency_slowdown\": %.3f, "
      "\"memory_alone_s\": %.4f, \"memory_both_s\": %.4f, \"memory_slowdown\": %.3f, "
      "\"compute_bound_scaling_ceiling\": %.3f, \"memory_bound_scaling_ceiling\": %.3f}\n",
      t1, t2, t2 / t1, l1, l2, l2 / l1, m1, m2, m2 / m1, 2 * t1 / t2, 2 * m1 / m2);
  return 0;
}
