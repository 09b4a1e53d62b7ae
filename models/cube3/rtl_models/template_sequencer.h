// The PRP fetch sequencer: "PRPs are fetched according to the discrete ray
// templates as a sequence of voxel beams" (Section 5.2). For every PRP j of
// the frame (base-plane row, first_prp..last_prp) and every slice t, the PRP's
// row in that slice is w = j + Tw[t]; if it lies inside the volume, the beam
// along the traversal u axis at (w, t) is requested from the CFB. Rows outside
// are not fetched (they read 0 in the ray buffers), so every voxel is fetched
// exactly once per frame: n^2 beams for an n^3 volume, whatever the view.
//
// Traversal (u, w, m) -> volume axes: vol_axis[] with flips (the golden
// hybrid's HybridGeometry): the request names the volume axis of u and the
// volume coordinates of (w, t). Each beam's tag carries the ray-buffer column
// of u = 0 (shift = -Tu[t] - col0) and whether u runs against the volume axis.
#pragma once
#include <array>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct SequencerFrame {
  std::array<int, 3> vol_axis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  std::vector<int> tu, tw;  // templates, n entries
  int first_prp = 0, last_prp = 0;
  int col0 = 0;                      // continuous/discrete ray index of ray-buffer column 0
  std::array<int, 3> dims{0, 0, 0};  // the data's extent along u, w, m (<= n; the rest of the CFB is zero padding)
};

class TemplateSequencer : public ClockedBlock {
 public:
  sc_core::sc_in<bool> start{"start"};
  sc_core::sc_out<bool> req_valid{"req_valid"};
  sc_core::sc_in<bool> req_ready{"req_ready"};
  sc_core::sc_out<int> req_axis{"req_axis"}, req_c0{"req_c0"}, req_c1{"req_c1"};
  sc_core::sc_out<BeamTag> req_tag{"req_tag"};
  sc_core::sc_out<bool> done{"done"};  // every beam of the frame has been requested

  TemplateSequencer(sc_core::sc_module_name name, int n);
  void configure(const SequencerFrame& f);
  uint64_t beams_requested() const { return issued_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  bool next_beam();  // advance (j_, t_) to the next beam inside the volume; false at the end
  void drive();
  int n_;
  SequencerFrame f_;
  bool running_ = false, pending_ = false;
  int j_ = 0, t_ = -1;
  uint64_t issued_ = 0;
};

}  // namespace vrw::rtl::cube3
