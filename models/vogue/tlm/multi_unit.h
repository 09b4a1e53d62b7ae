// Several VOGUE units (paper 4.2) as a loosely-timed model: "The dataset is divided into
// subvolumes, which are distributed across different units. Each unit processes a given ray as
// long as it traverses through its own subvolume. On exit, the properties defining the ray at
// this point are sent to the neighboring unit."
//
// - Split: g x g x g units (g = 1, 2, 4: 1, 8, 64 units), unit (i, j, k) owns the cells whose
//   base voxel lies in [lo, hi) per axis (lo = i*n/g). Its own VoluMem target holds the voxels
//   [lo-1, hi+2) (the 4x4x4 window of every mode reaches offsets -1..2 around the base voxel):
//   the replicated boundary voxels, so a unit never needs a neighbour's memory and there are no
//   gaps. Voxels outside the dataset are stored as 0 (VoluMem's "0 outside the cube").
// - A point belongs to the unit owning its base voxel (clamped into the volume). When a ray's
//   next point belongs to another unit, the ray's state (HandOff: ray table entry, sample index,
//   position, depth cue, COMET's accumulated colour and opacity / MIP max / X-ray sum) is sent,
//   once the segment's last sample has left COMET, over the interconnect to that unit.
// - Interconnects (contention points, tlm/common/resource.h ResourceTarget, one bank per link):
//   the multi-master bus (one shared resource, up to 8 units) or the 4x4x4 ring-connected cubic
//   network (64 units: per axis 16 rings of 4 links, 192 links; dimension-order routing x, y, z,
//   the shorter way round each ring, a message holds each link of its route in turn). A link
//   carries one byte per link clock at link_mbps MHz (MB/s) after latency_ns.
// - Concurrency: an event-driven scheduler with one cycle counter set (ASQ, VoluMem port, REX,
//   COMET) per unit; the unit whose next ray segment starts earliest runs next, so transactions
//   reach the shared links in time order; a unit takes a hand-off that has arrived before a new
//   ray of its own. Frame time = the edge the last sample of the last ray leaves its unit.
// Each unit is a unit pipeline (tlm/unit_pipeline.h), the single unit model's timing and
// datapath on its own VoluMem target: with one unit the multi-unit model gives the unit model's
// cycles.
#pragma once
#include <tlm_utils/simple_initiator_socket.h>
#include <array>
#include <memory>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/tlm/unit_model.h"
#include "models/vogue/tlm/unit_pipeline.h"
#include "models/vogue/tlm/volumem_target.h"
#include "reference/volume.h"
#include "tlm/common/resource.h"

namespace vrw::tlmc::vogue {

enum class Interconnect { kBus, kRing };
const char* to_string(Interconnect i);
Interconnect interconnect_from_string(const std::string& s);  // param_error on anything else

// Bytes of one hand-off message on the wire (the paper does not give its format; our choice):
// pixel 4, remaining count 2, sample index 2, position 3 x 4, step 3 x 4, cue and its step 2 x 4,
// COMET's colour 3 x 2 and opacity 2 (MIP max / X-ray sum travel in the same colour field).
constexpr unsigned kHandOffBytes = 4 + 2 + 2 + 12 + 12 + 8 + 6 + 2;

struct MultiUnitParams {
  int units = 8;  // 1, 8 or 64
  Interconnect interconnect = Interconnect::kBus;
  double link_mbps = 164;       // bus: 4 bytes per unit clock; ring: set per link
  double link_latency_ns = 50;  // per message (bus) or per hop (ring)
  void validate(const std::string& who) const;
  int grid() const { return units == 1 ? 1 : units == 8 ? 2 : 4; }
};

struct LinkStats {
  std::string name;
  uint64_t messages = 0, bytes = 0, busy_cycles = 0, wait_cycles = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LinkStats, name, messages, bytes, busy_cycles, wait_cycles)

struct MultiUnitStats {
  uint64_t frame_cycles = 0, rays = 0, points = 0, accesses = 0, terminated_rays = 0, points_skipped = 0;
  uint64_t handoffs = 0, handoff_bytes = 0, hops = 0, segments = 0, idle_cycles = 0;
  uint64_t credit_wait_cycles = 0, memory_wait_cycles = 0, network_wait_link_cycles = 0;
  std::vector<uint64_t> unit_points, unit_busy_until;  // per unit
  std::vector<LinkStats> links;                        // links that carried something
  double wall_seconds = 0, cpu_seconds = 0;            // the frame's wall and CPU time
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MultiUnitStats, frame_cycles, rays, points, accesses, terminated_rays,
                                   points_skipped, handoffs, handoff_bytes, hops, segments, idle_cycles,
                                   credit_wait_cycles, memory_wait_cycles, network_wait_link_cycles, unit_points,
                                   unit_busy_until, links, wall_seconds, cpu_seconds)

class MultiUnitModel : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<MultiUnitModel> network{"network"};
  SC_HAS_PROCESS(MultiUnitModel);
  // `up`: one unit's parameters (memory.dims = the whole dataset; each unit's VoluMem gets its
  // subvolume's dims, the same capacity, bank cycle and mapping).
  MultiUnitModel(sc_core::sc_module_name name, const rtl::vogue::VogueParams& up, const MultiUnitParams& mp);
  ~MultiUnitModel() override;
  // Host side: the dataset into the units' VoluMem targets (untimed, x-row transactions; each
  // unit receives its subvolume with the replicated boundary).
  void load(const Volume& vol);
  void configure(const rtl::vogue::VogueFrame& f, std::vector<rtl::vogue::RayEntry> rays);
  bool done() const { return done_; }
  const MultiUnitStats& stats() const { return stats_; }
  const std::vector<int32_t>& frame_buffer() const { return fb_; }
  rtl::vogue::VoluMemStats volumem_stats() const;  // summed over the units
  rtl::vogue::CometStats comet_stats() const;      // summed
  const MultiUnitParams& params() const { return mp_; }
  size_t links() const { return net_->banks(); }
  std::string link_name(size_t l) const;

 private:
  struct Unit;
  void run();
  int owner(const int base[3]) const;
  int64_t send(int from, int to, uint64_t ready_cycle);  // returns the arrival edge
  rtl::vogue::VogueParams up_;
  MultiUnitParams mp_;
  int g_ = 1;
  std::array<int, 3> dims_{};
  std::vector<std::array<int, 3>> lo_, hi_;  // per unit, per axis: owned base voxels
  std::vector<std::unique_ptr<VoluMemTarget>> mems_;
  std::vector<std::unique_ptr<tlm_utils::simple_initiator_socket<MultiUnitModel>>>
      mem_sockets_;  // unit u -> its VoluMem
  std::unique_ptr<ResourceTarget> net_;
  rtl::vogue::VogueFrame f_;
  std::vector<rtl::vogue::RayEntry> rays_;
  bool configured_ = false, done_ = false;
  MultiUnitStats stats_;
  std::vector<int32_t> fb_;
  std::vector<std::unique_ptr<Unit>> units_;
  std::vector<uint64_t> link_msgs_;
  tlm::tlm_generic_payload msg_;  // the hand-off message (its stamp is a member: no allocation per message)
  CycleStamp msg_stamp_;
};

}  // namespace vrw::tlmc::vogue
