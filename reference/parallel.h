// Threads over image tiles. Each tile is rendered by exactly one thread and
// every pixel depends only on its own inputs, so images are bit-identical for
// any thread count. Per-thread statistics are summed after the join.
#pragma once
#include <functional>

namespace vrw {

// Resolve a requested thread count (0 = all hardware threads).
int resolve_threads(int requested);

// Calls fn(thread_index, x0, y0, x1, y1) for every tile of the w x h image
// (half-open ranges). With `progress`, prints a percentage to stderr when it is
// a terminal.
void parallel_tiles(int w, int h, int tile, int threads, const std::function<void(int, int, int, int, int)>& fn,
                    bool progress = false);

}  // namespace vrw
