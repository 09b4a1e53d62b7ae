// Several VOGUE units (tlm/multi_unit.h) on one frame: the dataset split into the units'
// VoluMem targets, the rays started at the unit holding their first point, handed from unit to
// unit over the bus or the ring network; the frame buffer, frame time and network traffic.
// One elaboration per process (as bench.h).
#pragma once
#include <vector>

#include "models/vogue/testbench/bench.h"
#include "models/vogue/tlm/multi_unit.h"

namespace vrw::bench::vogue {

struct NetworkTraffic {
  double frame_hz = 0;
  uint64_t bytes = 0, messages = 0;
  size_t links_used = 0, links = 0;
  double total_mb_per_s = 0;      // all links, at the simulated frame rate
  double mean_link_mb_per_s = 0;  // over the links that carried something
  double max_link_mb_per_s = 0;
  double mean_all_links_mb_per_s = 0;  // over every link of the network (the paper's "per link")
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NetworkTraffic, frame_hz, bytes, messages, links_used, links, total_mb_per_s,
                                   mean_link_mb_per_s, max_link_mb_per_s, mean_all_links_mb_per_s)

struct VogueMultiResult {
  ModelRun run;
  std::vector<int64_t> pixels;
  tlmc::vogue::MultiUnitStats stats;
  NetworkTraffic traffic;
};
VogueMultiResult run_vogue_multi(const Volume& vol, const RenderParams& p, const VogueOptions& opt,
                                 const tlmc::vogue::MultiUnitParams& mp);

}  // namespace vrw::bench::vogue
