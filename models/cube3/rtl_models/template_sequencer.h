// The PRP fetch sequencer: "PRPs are fetched according to the discrete ray
// templates as a sequence of voxel beams" (Section 5.2). For every PRP j of
// the frame (base-plane row, first_prp..last_prp) and every slice t, the PRP's
// row in that slice is w = j + Tw[t]; if it lies inside the volume, the beam
// along the traversal u axis at (w, t) is requested from the CFB. Rows outside
// are not fetched with --fetch data (they read 0 in the ray buffers); with the
// default --fetch cfb every beam of the CFB is fetched once per frame (n^2 beams
// whatever the volume and view) and those outside the data's PRPs are dropped.
//
// Traversal (u, w, m) -> volume axes: vol_axis[] with flips (the golden
// hybrid's HybridGeometry): the request names the volume axis of u and the
// volume coordinates of (w, t). Each beam's tag carries the ray-buffer column
// of u = 0 (shift = -Tu[t] - col0) and whether u runs against the volume axis.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

// Fetch region. kCfb (the paper's frame, the default): every one of the CFB's n^2 beams crosses
// the Fast Bus once per frame, as the paper's machine streams its whole CFB (Table 3's rates are
// for full frames). kData: only the beams of the frame's PRPs that lie inside the data box.
// Both give the same image: the beams kData leaves out hold only zero padding or voxels no ray of
// the base plane uses, and in kCfb they are tagged `discard` and dropped at the ray buffers.
enum class FetchRegion { kCfb, kData };
FetchRegion fetch_region_from_string(const std::string& s);  // "cfb" or "data"; param_error otherwise
const char* to_string(FetchRegion f);

struct SequencerFrame {
  std::array<int, 3> vol_axis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  std::vector<int> tu, tw;  // templates, n entries
  int first_prp = 0, last_prp = 0;
  int col0 = 0;                      // continuous/discrete ray index of ray-buffer column 0
  std::array<int, 3> dims{0, 0, 0};  // the data's extent along u, w, m (<= n; the rest of the CFB is zero padding)
  FetchRegion fetch = FetchRegion::kCfb;
  // Perspective (reference/hybrid/templates.h, B = S = 1): scanline j's rows in slice t are
  // r(j, t) = (j*2^F + t*DW(j)) >> F and r + 1, with its own slope DW(j) = DW0 + ((j*KAP) >> 16).
  bool perspective = false;
  int F = 16;
  int64_t DW0 = 0, KAP = 0;
  int64_t ray_DW(int64_t j) const { return DW0 + ((j * KAP) >> 16); }
  int64_t row_of(int64_t j, int t) const { return (j * (int64_t(1) << F) + int64_t(t) * ray_DW(j)) >> F; }
};

// The order in which a frame's beams are fetched, shared by the pin-level sequencer and the TLM
// model (so the two fetch the same beams in the same order). PRP by PRP, slice by slice within a
// PRP: PRP j's beam in slice t is row w = j + Tw[t] (Tw = 0 in front of the base plane, t < 0).
// kData: j in [first_prp, last_prp], 0 <= w < n_w, 0 <= t < n_m. kCfb: the CFB in traversal
// coordinates spans w in [w_lo, w_lo + n), t in [t_lo, t_lo + n) (w_lo = n_w - n when w is
// flipped, else 0; the same for t), and j runs over every PRP that holds one of its beams, so each
// CFB beam is fetched exactly once; beams outside kData's set are `discard`.
// Perspective: scanline by scanline (j in [first_prp, last_prp), the planes the reader takes),
// slice by slice, the top row r(j, t) unless the scanline above already holds it (its bottom row
// r(j-1, t) + 1) and the bottom row r + 1, rows inside the data only: each beam at most once, as
// the golden's BeamBuffer fetches them (rows the spread skips are not fetched). kCfb then sends
// every CFB beam not yet fetched as a discard, slice by slice, at the end of the frame.
struct SweepBeam {
  int prp = 0, t = 0, w = 0;
  bool discard = false;
  int axis = 0, c0 = 0, c1 = 0;  // the CFB beam request: volume axis of u and the other two coordinates
};
class BeamSweep {
 public:
  BeamSweep(const SequencerFrame& f, int n);
  bool next(SweepBeam& b);  // the next beam of the frame; false after the last
  uint64_t count() const;   // beams in the frame (walks a copy of the sweep)
  // A data beam: inside the data box and on a PRP of the frame.
  bool is_data(int j, int t, int w) const {
    return j >= f_->first_prp && j <= f_->last_prp && w >= 0 && w < f_->dims[1] && t >= 0 && t < f_->dims[2];
  }
  int tw(int t) const { return t < 0 ? 0 : f_->tw[size_t(t)]; }

 private:
  bool next_perspective(SweepBeam& b);
  void request(SweepBeam& b) const;  // the CFB coordinates of b's (w, t)
  const SequencerFrame* f_;
  int n_, j0_ = 0, j1_ = 0, t0_ = 0, t1_ = 0, w0_ = 0, w1_ = 0;
  int j_ = 0, t_ = 0;
  int ph_ = -1;                   // perspective: 0 top row, 1 bottom row
  bool tail_ = false;             // perspective, kCfb: the discards after the data beams
  int tail_i_ = -1;               // CFB beam index (w - w_lo)*n + (t - t_lo) of the tail
  std::vector<uint8_t> fetched_;  // perspective, kCfb: CFB beams already fetched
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
  void drive();
  int n_;
  SequencerFrame f_;
  bool running_ = false, pending_ = false;
  std::unique_ptr<BeamSweep> sweep_;
  SweepBeam beam_;
  uint64_t issued_ = 0;
};

}  // namespace vrw::rtl::cube3
