#include "reference/parallel.h"

#include <algorithm>
#include <atomic>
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

void parallel_tiles(int w, int h, int tile, int threads, const std::function<void(int, int, int, int, int)>& fn,
                    bool progress) {
  const int tx = (w + tile - 1) / tile, ty = (h + tile - 1) / tile;
  const int total = tx * ty;
  threads = std::max(1, std::min(resolve_threads(threads), total));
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
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace vrw
