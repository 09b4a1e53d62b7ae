// parallel_tiles and the worker pool it keeps across calls (reference/parallel.cpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "reference/parallel.h"

namespace vrw {
namespace {

// Every tile exactly once, with its exact bounds, on thread indices below the thread count.
bool covers_once(int w, int h, int tile, int threads) {
  std::vector<std::atomic<int>> hits(size_t(w) * size_t(h));
  std::atomic<bool> ok{true};
  parallel_tiles(w, h, tile, threads, [&](int t, int x0, int y0, int x1, int y1) {
    if (t < 0 || t >= threads || x1 - x0 > tile || y1 - y0 > tile || x0 % tile || y0 % tile) ok = false;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) ++hits[size_t(y) * size_t(w) + size_t(x)];
  });
  for (const auto& c : hits) ok = ok && c == 1;
  return ok;
}

TEST(Parallel, EveryTileOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 4, 2, 1, 4})  // the pool grows and shrinks between calls
    EXPECT_TRUE(covers_once(37, 23, 8, threads)) << threads << " threads";
}

TEST(Parallel, NestedCallRunsOnItsOwnThread) {
  std::atomic<int> inner{0};
  parallel_tiles(4, 4, 1, 2, [&](int, int, int, int, int) {
    parallel_tiles(3, 3, 1, 2, [&](int t, int, int, int, int) {
      EXPECT_EQ(t, 0);  // inside a job: one thread
      ++inner;
    });
  });
  EXPECT_EQ(inner, 16 * 9);
}

TEST(Parallel, ExceptionReachesTheCallerAndThePoolStillWorks) {
  EXPECT_THROW(parallel_tiles(64, 64, 4, 2,
                              [](int, int x0, int y0, int, int) {
                                if (x0 == 32 && y0 == 32) throw std::runtime_error("tile");
                              }),
               std::runtime_error);
  EXPECT_TRUE(covers_once(64, 64, 4, 2));
}

TEST(Parallel, CallersOnTwoThreadsBothFinish) {
  bool a = true, b = true;
  std::thread other([&] {
    for (int i = 0; i < 50; ++i) a = covers_once(40, 40, 4, 2) && a;
  });
  for (int i = 0; i < 50; ++i) b = covers_once(40, 40, 4, 2) && b;
  other.join();
  EXPECT_TRUE(a);
  EXPECT_TRUE(b);
}

TEST(Parallel, ForkedChildHasAPoolOfItsOwn) {
  ASSERT_TRUE(covers_once(32, 32, 4, 2));  // the parent's workers exist
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) _exit(covers_once(32, 32, 4, 2) ? 0 : 1);  // would hang on the parent's workers
  int status = 0;
  pid_t r = 0;
  for (int i = 0; i < 1000 && (r = waitpid(pid, &status, WNOHANG)) == 0; ++i) usleep(10000);
  if (r == 0) kill(pid, SIGKILL), waitpid(pid, &status, 0);
  ASSERT_EQ(r, pid) << "the child hung for 10 s";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace vrw
