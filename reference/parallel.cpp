#include "reference/parallel.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "reference/progress.h"

namespace vrw {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? int(hw) : 1;
}

namespace {

// Worker threads kept from one call to the next. Spawning and joining a thread took 70 us a call
// on the 2-core VM, in the calling thread before it rendered anything: 0.1 ms of a 12 ms hybrid
// frame per call, and a frame makes two or three calls. A job is fn(1) .. fn(n - 1) on the
// workers while the caller runs fn(0); workers past n - 1 sit it out.
class Pool {
 public:
  void run(int n, const std::function<void(int)>& fn) {
    {
      const std::lock_guard<std::mutex> lock(m_);
      while (int(workers_.size()) < n - 1) {
        const int index = int(workers_.size()) + 1;
        workers_.emplace_back([this, index] { work(index); });
      }
      job_ = &fn;
      job_n_ = n;
      pending_ = n - 1;
      ++generation_;
    }
    start_.notify_all();
    fn(0);
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void work(int index) {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      start_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (index >= job_n_) continue;
      const std::function<void(int)>* fn = job_;
      lock.unlock();
      (*fn)(index);  // never throws: parallel_tiles' worker catches
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex m_;
  std::condition_variable start_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  int job_n_ = 0, pending_ = 0;
  uint64_t generation_ = 0;
};

// One job at a time (callers on other threads wait their turn); a call from inside a job (a
// tile that renders with threads of its own) runs its tiles on its own thread instead of waiting
// for the pool it is part of. The pool is never destroyed: its idle workers wait until the
// process ends. A forked child has none of the parent's workers, so it starts a pool of its own.
std::mutex g_job;
Pool* g_pool = nullptr;
thread_local bool t_in_job = false;
std::once_flag g_atfork;

Pool& pool() {
  std::call_once(g_atfork, [] { pthread_atfork(nullptr, nullptr, [] { g_pool = nullptr; }); });
  if (!g_pool) g_pool = new Pool;
  return *g_pool;
}

}  // namespace

void parallel_tiles(int w, int h, int tile, int threads, const std::function<void(int, int, int, int, int)>& fn,
                    bool progress) {
  const int tx = (w + tile - 1) / tile, ty = (h + tile - 1) / tile;
  const int total = tx * ty;
  threads = std::max(1, std::min(resolve_threads(threads), total));
  if (t_in_job) threads = 1;
  Progress bar("rendering", progress);
  std::atomic<int> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int t) {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= total) break;
      const int x0 = (i % tx) * tile, y0 = (i / tx) * tile;
      try {
        fn(t, x0, y0, std::min(w, x0 + tile), std::min(h, y0 + tile));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = total;
      }
      const int d = done.fetch_add(1) + 1;
      if (t == 0) bar.update(double(d) / total);
    }
  };
  if (threads == 1) {
    worker(0);
  } else {
    const std::lock_guard<std::mutex> lock(g_job);
    pool().run(threads, [&](int t) {
      t_in_job = true;  // the pool is busy with this job: a call from its tiles runs serially
      worker(t);
      t_in_job = false;
    });
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace vrw
