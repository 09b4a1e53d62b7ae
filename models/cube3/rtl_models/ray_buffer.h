// The discrete ray buffers of the TRILIN units (Section 5.2): a ring of PRP
// slots, each a 2D skewed buffer of n rows (slices, one per TRILIN lane) by
// `width` columns (discrete rays of one base-plane row).
//
// Write side (Fast Bus): a beam of slice t arrives as bus words; lane p of the
// beam is traversal u = p (or n-1-p when the u axis is flipped), which lies on
// discrete ray i = u - Tu[t], stored in column c = shift + u (the tag's shift
// = -Tu[t] - col0). So the bus aligns every discrete ray of the PRP with a
// column of the buffer.
// Storage: n modules; entry (c, t) lives in module (c + t) mod n at address
// (c / n) * n + t. A bus word (consecutive columns, one row) and a discrete
// ray (one column, consecutive rows) each touch n distinct modules: both are
// conflict-free (counted, and the tests check the counts stay zero).
// Rows that no beam wrote (the PRP's row w = j + Tw[t] lies outside the volume)
// read as zero: a valid bit per row, cleared when a slot is freed.
//
// Read side (TRILINs): once PRPs p and p+1 are complete (every expected beam
// written: the beams of PRP j are the slices t with 0 <= j + Tw[t] < n), one
// column of both is read per clock and de-skewed (rotation by c mod n) into
// ray order: rd_top = discrete ray of PRP p, rd_bottom = of PRP p+1. After its
// last column, slot p is freed and the write credit (wr_limit) advances.
//
// Perspective (reference/hybrid/templates.h): each ray has its own slopes, so
// ray a's column in slice t, i = (a*2^F + t*DU(a)) >> F, differs from lane to
// lane and the column-aligned skewed read does not apply; and scanline b's
// rows r(b, t) = (b*2^F + t*DW(b)) >> F and r + 1 may skip a row below the
// scanline above. Choice (the paper is silent): per slice a ring of four row
// registers of n voxels, allocated in arrival order and looked up by row
// (four hold a scanline's two rows and the next scanline's up to two new
// ones); each lane reads its own two rows at its own two columns, so there is
// no module sharing between lanes and no conflict to count. The reader takes
// scanline p (one per pair slot of the parallel reader, same R + 1 clocks per
// scanline, column 0 a bubble) once its own beams have arrived (its top row
// may be the scanline above's bottom), and delivers per lane the 2x2 voxels
// (rd_top, rd_top2 = row r at columns i, i+1; rd_bottom, rd_bottom2 = row r + 1)
// and the W-bit fractions rd_fu, rd_fw. The credit is one scanline ahead.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

struct RayBufferParams {
  int n = 16;          // rows = slices = TRILIN lanes
  int max_width = 64;  // column capacity of a slot (the widest base plane: 2n + 2 for n^3)
  int slots = 3;       // PRP slots in the ring (2 being read while 1 is loaded)
  void validate(const std::string& who) const;
};

// Per-frame configuration (quasi-static registers loaded by the host).
struct RayBufferFrame {
  int first_prp = 0, last_prp = 0;  // PRPs read as pairs (p, p+1) for p in [first, last)
  int width = 0;                    // columns used (<= max_width)
  std::vector<int> tw;              // Tw[t]: the template of the PRP's row axis
  int volume_rows = 0;              // n_w: rows of the volume along w
  int volume_cols = 0;              // n_u: voxels of a beam that are data (the rest is CFB padding)
  int slices = 0;                   // n_m: slices that are data
  int expected_beams(int prp) const;
  // Perspective (see the head of this file).
  bool perspective = false;
  int col0 = 0, F = 16, W = 8;
  int64_t DU0 = 0, DW0 = 0, KAP = 0;
  std::vector<int> expected;  // data beams of scanline first_prp + i (from the fetch sweep)
};

struct RayBufferStats {
  uint64_t words_written = 0, voxels_written = 0, rays_read = 0;
  uint64_t write_conflicts = 0, read_conflicts = 0;    // module accessed twice in one cycle
  uint64_t read_waits = 0;                             // cycles the reader waited for a PRP to complete
  uint64_t words_discarded = 0, voxels_discarded = 0;  // bus words of beams no PRP of the frame uses (fetch cfb)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RayBufferStats, words_written, voxels_written, rays_read, write_conflicts,
                                   read_conflicts, read_waits, words_discarded, voxels_discarded)

class RayBuffers : public ClockedBlock {
 public:
  sc_core::sc_in<bool> start{"start"};  // pulse: begin a frame with the configured RayBufferFrame
  // From the Fast Bus.
  sc_core::sc_in<bool> bus_valid{"bus_valid"};
  sc_core::sc_in<LaneVec<uint16_t>> bus_data{"bus_data"};
  sc_core::sc_in<BeamTag> bus_tag{"bus_tag"};
  sc_core::sc_in<int> bus_pos{"bus_pos"}, bus_count{"bus_count"};
  sc_core::sc_out<int> wr_limit{"wr_limit"};
  // To the TRILINs.
  sc_core::sc_out<bool> rd_valid{"rd_valid"};
  sc_core::sc_out<int> rd_plane{"rd_plane"}, rd_col{"rd_col"};
  sc_core::sc_out<LaneVec<uint16_t>> rd_top{"rd_top"}, rd_bottom{"rd_bottom"};
  // Perspective: the voxels at the lane's column i + 1 and the lane's fractions.
  sc_core::sc_out<LaneVec<uint16_t>> rd_top2{"rd_top2"}, rd_bottom2{"rd_bottom2"};
  sc_core::sc_out<LaneVec<int32_t>> rd_fu{"rd_fu"}, rd_fw{"rd_fw"};
  sc_core::sc_out<bool> rd_done{"rd_done"};  // every pair of the frame has been read

  RayBuffers(sc_core::sc_module_name name, const RayBufferParams& p);
  void configure(const RayBufferFrame& f);  // before `start`; throws param_error if it does not fit
  const RayBufferStats& stats() const { return stats_; }
  const RayBufferParams& params() const { return p_; }
  void trace(vrw::sc::VcdTrace& tf) const;

  // Storage geometry (tests).
  int module_of(int col, int row) const { return (col + row) & (p_.n - 1); }
  int address_of(int col, int row) const { return (col / p_.n) * p_.n + row; }

 private:
  struct Slot {
    std::vector<std::vector<uint16_t>> mod;  // [module][address]
    std::unique_ptr<bool[]> row_valid;
    int prp = 0, beams = 0;
  };
  void tick();
  void write_word();
  void read_column(const Slot& s, int col, LaneVec<uint16_t>& out);
  void write_word_perspective();
  void read_perspective(int plane, int col);
  const uint16_t* prow(int t, int64_t r) const;  // perspective: slice t's row r, nullptr if not held
  Slot& slot_of(int prp) { return slots_[size_t(((prp - frame_.first_prp) % p_.slots + p_.slots) % p_.slots)]; }
  bool complete(int prp);

  RayBufferParams p_;
  RayBufferFrame frame_;
  std::vector<Slot> slots_;
  RayBufferStats stats_;
  bool running_ = false;
  int rd_prp_ = 0, rd_c_ = 0, limit_ = 0;
  LaneVec<uint16_t> top_, bottom_;
  std::vector<int> expected_;  // beams per PRP of the frame
  std::vector<int> touched_;   // per-cycle module use (conflict counting)
  // Perspective storage: per slice four rows of n voxels, their row tags, the allocation counter.
  std::vector<uint16_t> prow_;
  std::vector<int64_t> ptag_;
  std::vector<int> pcnt_, pbeams_;
  int pq_ = 0;  // slot of the beam on the bus
  LaneVec<uint16_t> top2_, bottom2_;
  LaneVec<int32_t> fu_, fw_;
};

}  // namespace vrw::rtl::cube3
