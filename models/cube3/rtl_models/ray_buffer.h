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
};

}  // namespace vrw::rtl::cube3
