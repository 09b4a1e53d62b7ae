// One VOGUE unit's per-point timing and datapath, loosely timed: the one implementation the unit
// model (tlm/unit_model.h) and every unit of the multi-unit model (tlm/multi_unit.h) run.
//
// Per ray segment, per point, in the ASQ's order: the point waits for a REX window credit (freed
// when REX took the window D points earlier), its 1, 4 or 7 accesses are served by the unit's
// VoluMem target (tlm/volumem_target.h: its banks are the contention points and give each access
// its start and end edge), the window reaches REX one clock after its last access, REX takes it
// when its unit is free (8 clocks per window in the stencil mode), and the sample leaves COMET a
// fixed pipeline latency later. COMET's early termination reaches the ASQ one clock after COMET,
// so points issued before that are wasted, as in the pin-level unit. Every latency is from
// rtl_models/timing.h, the ones the pin-level blocks are built with.
//
// The datapath is the pin-level blocks' untimed cores (rex_reconstruct, lut_classify,
// colossus_shade, CometCore), so the frame buffer is the pin-level unit's bit for bit. Work whose
// result COMET never reads is skipped (the time does not depend on it): shading of a sample that
// COMET ignores (alpha 0 when compositing, not opaque for first/last opaque), the gradient, LUTs
// and shading under MIP and the weighted sum (COMET reads S only), and every stage for samples of
// a ray COMET has already ended (in flight behind the termination; COMET counts them discarded).
//
// A segment is one call: no TLM transaction, wait or heap allocation per point. Time is kept in
// unit edges counted from the start pulse (edge 0, the ASQ loads the first ray at edge 1); the
// models annotate it through their quantum keeper per segment.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/vogue.h"
#include "models/vogue/tlm/volumem_target.h"

namespace vrw::tlmc::vogue {

// The blocks' arithmetic configured from a frame, as the pin-level unit configures its blocks at
// start.
struct UnitDatapath {
  rtl::vogue::RexParams rp;
  rtl::vogue::RexFrame rf;
  rtl::vogue::LutParams lp;
  rtl::vogue::LutFrame lf;
  rtl::vogue::ColossusFrame cf;
  std::vector<rtl::vogue::ColossusParams> cps;
  rtl::vogue::CometFrame mf;
};
UnitDatapath unit_datapath(const rtl::vogue::VogueParams& p, const rtl::vogue::VogueFrame& f);

struct PipelineStats {
  uint64_t points = 0, accesses = 0, terminated_rays = 0, points_skipped = 0;
  uint64_t credit_wait_cycles = 0, memory_wait_cycles = 0, rex_busy_cycles = 0;
};

class UnitPipeline {
 public:
  // `mem`: the unit's VoluMem; `origin`: the dataset coordinates of its voxel (0, 0, 0) (a
  // subvolume's first replicated voxel; 0 for a unit holding the whole dataset).
  UnitPipeline(const rtl::vogue::VogueParams& p, VoluMemTarget& mem, std::array<int, 3> origin = {0, 0, 0});
  // The frame (datapath, COMET) and the frame buffer the pixels go to (R, G, B, A per pixel).
  void configure(const rtl::vogue::VogueFrame& f, std::vector<int32_t>& fb);

  // A ray from sample k on: position and depth-cue ramp of that sample.
  struct Segment {
    int32_t ray = 0;
    int k = 0;
    int64_t P[3] = {0, 0, 0}, cue = 0;
  };
  // The unit's own cells: base voxels (clamped into the dataset `dims`) in [lo, hi) per axis.
  struct Box {
    std::array<int, 3> lo{}, hi{}, dims{};
  };
  enum class End { kRayDone, kStopped, kLeft };
  // Runs `s` on from edge `ready` (the ASQ loads the ray there) until the ray's last sample,
  // COMET's early termination, or (box) the first point after the segment's first whose base
  // voxel is outside the box; `s` then holds that point (kLeft) and base its base voxel.
  End run(const rtl::vogue::RayEntry& ray, Segment& s, uint64_t ready, const Box* box = nullptr,
          int base_out[3] = nullptr);

  uint64_t prev() const { return prev_; }            // the ASQ's last accepted access (or ray drop)
  uint64_t last_comet() const { return last_c_; }    // COMET's edge of the unit's last sample
  uint64_t segment_comet() const { return seg_c_; }  // ... of the last run's last sample
  uint64_t busy_until() const { return std::max(prev_, last_c_) + 1; }
  rtl::vogue::CometCore& comet() { return comet_; }
  const rtl::vogue::CometCore& comet() const { return comet_; }
  const PipelineStats& stats() const { return st_; }

 private:
  rtl::vogue::VogueParams p_;
  VoluMemTarget& mem_;
  std::array<int, 3> origin_;
  UnitDatapath dp_;
  rtl::vogue::CometCore comet_;
  int32_t* fb_ = nullptr;
  int A_ = 1, occ_ = 1, D_ = 8;
  uint64_t pipe_ = 0;
  bool value_only_ = false, composite_ = true;
  // Per access and lane: offset from the base voxel and the window slot it fills.
  int off_[7][8][3] = {}, slot_[7][8] = {};
  // The same as storage offsets in the VoluMem target (VoluMemTarget::offset, by the base
  // voxel's parity) with their window slots, for the points whose window lies inside the volume
  // (VoluMemTarget::serve_inside), and the offsets' range over the mode's accesses.
  struct Lane {
    ptrdiff_t at;
    int slot;
  };
  Lane lane_[8][7 * 8] = {};  // [parity][access * 8 + lane]
  int off_lo_ = 0, off_hi_ = 1;
  // The cycle counters (ASQ, VoluMem port, REX, COMET) and the REX pop edges of the last D points.
  uint64_t prev_ = 1, mem_end_ = 0, rex_next_ = 0, last_c_ = 0, seg_c_ = 0, point_ = 0;
  std::vector<uint64_t> pops_;
  PipelineStats st_;
};

}  // namespace vrw::tlmc::vogue
