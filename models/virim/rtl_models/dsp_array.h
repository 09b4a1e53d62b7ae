// VIRIM's ray-casting unit (Section 3.3): n DSPs (16), each reading its own FIFO
// asynchronously, "within 15 clock cycles the DSPs compute the interaction of light and
// material for each volume element", one or more scanlines per DSP, results in DSP-local
// memory. The n DSPs are one clocked process over their states.
// Simulation speed: at an edge the process reads the valid lines of the DSPs whose ready is high
// into a bit mask and visits only the DSPs that take a word or whose element ends by the next
// edge (a ring of wake-up masks); busy cycles are counted per element, starved and idle
// cycles from the edges at the end. The counts and lines are those of a visit to every DSP at
// every edge.
//
// Each DSP holds ready high while it is idle; at an edge where its FIFO's valid and its ready
// are high it takes the word and is busy for cycles_per_element clocks. It knows from the frame
// registers which words come next (slice k, its planes in order, columns 0..W-1), so the word
// itself carries no address (a dropped word shifts everything after it). When the last word of
// slice k+1 of a plane has arrived, it shades slice k of that plane (HeidelbergProgram); the
// light-1 pass over the plane's columns that follows costs light_pass_cycles per column more
// (open choice: the paper's 15 cycles are per element; moving the oblique light's buffer is a
// second loop over the plane, one interpolation per column).
// Per-ray entry and exit: the host loads each DSP's local memory with the slices whose word of
// (plane, column) comes over the FIFO (the ray table's word ranges); the DSP stores the outside
// density for the others when its walk reaches them, at no DSP time, and ends a row (shading,
// light pass) after its last word, or right after the previous word when no word of the row
// comes. Open choice: the table in DSP memory instead of a column field on the bus, which
// keeps the word at the paper's 6 bytes (240 MB/s) and needs no end-of-row mark.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <systemc>
#include <vector>

#include "models/virim/rtl_models/clock_group.h"
#include "models/virim/rtl_models/dsp_program.h"
#include "models/virim/rtl_models/types.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::virim {

// DSP timing constants shared by the pin-level DSPs and any timing model.
namespace dsp {
constexpr unsigned kCyclesPerElement = 15;         // Section 3.3
constexpr unsigned kLightPassCyclesPerColumn = 1;  // one multiply-accumulate per column
}  // namespace dsp

// Slices (from -1) whose word of one (plane, column) comes over the FIFO, inclusive.
struct WordRange {
  int32_t lo = -1, hi = -2;
};

struct DspArrayParams {
  int dsps = 16;
  unsigned cycles_per_element = dsp::kCyclesPerElement;
  unsigned light_pass_cycles = dsp::kLightPassCyclesPerColumn;
  void validate(const std::string& who) const;
};

struct DspStats {
  uint64_t elements = 0, busy_cycles = 0, idle_cycles = 0, starved_cycles = 0, light_pass_cycles = 0;
  long long shaded = 0, early_terminated = 0;
  int planes = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DspStats, elements, busy_cycles, idle_cycles, starved_cycles, light_pass_cycles,
                                   shaded, early_terminated, planes)

struct DspArrayStats {
  uint64_t cycles = 0, elements = 0, busy_cycles = 0, idle_cycles = 0, starved_cycles = 0;
  double busy_fraction = 0;
  std::vector<DspStats> dsp;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DspArrayStats, cycles, elements, busy_cycles, idle_cycles, starved_cycles,
                                   busy_fraction, dsp)

class DspArray : public ClockedBlock {
 public:
  sc_core::sc_vector<sc_core::sc_in<bool>> in_valid;
  sc_core::sc_vector<sc_core::sc_in<BusWord>> in_data;
  sc_core::sc_vector<sc_core::sc_out<bool>> in_ready;
  sc_core::sc_out<bool> done{"done"};

  DspArray(sc_core::sc_module_name name, const DspArrayParams& p);
  // Host side: the program (tables) every DSP runs; the frame's width, slices and planes.
  DspProgram& program() { return prog_; }
  // `words`: per-ray entry and exit, plane p's column u at p*width + u, the outside density
  // `outside`; empty: every word comes.
  void configure(int width, int slices, int planes, std::vector<WordRange> words = {}, uint16_t outside = 0);
  // DSP-local memory: plane p's W pixels (RGBA, accum_bits fraction).
  const int64_t* plane_pixels(int p) const { return &pixels_[size_t(p) * size_t(W_) * 4]; }
  DspArrayStats stats() const;
  const DspArrayParams& params() const { return p_; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  struct Dsp {
    std::vector<int> planes;  // module planes this DSP owns, in order
    std::vector<PlaneState> state;
    int k = -1, pi = 0, u = 0;  // next word: slice k (from -1), plane index, column
    uint64_t busy_until = 0;
    uint64_t finished_at = 0;  // the edge the last word arrived (0: before the frame)
    bool finished = false;
    DspStats st;
  };
  void tick();
  void receive(Dsp& d, const BusWord& w);
  void advance(Dsp& d);  // over skipped elements and ended rows to the next word expected
  void row_end(Dsp& d);
  void schedule(size_t i);  // after DSP i took a word (or at configure): ready, wake-up or finished
  DspArrayParams p_;
  DspProgram prog_;
  std::unique_ptr<HeidelbergProgram> run_;
  int W_ = 1, K_ = 1, P_ = 1;
  std::vector<WordRange> words_;
  uint16_t outside_ = 0;
  std::vector<Dsp> dsp_;
  std::vector<int64_t> pixels_;
  uint64_t cycle_ = 0;
  bool running_ = false;
  // Per DSP: what its in_ready holds, its valid line, the edge at which its ready goes high
  // when that is kRing or more edges ahead (kNever: none). Bit masks of 64 DSPs per word: the
  // ready ones, those with a far wake-up, and a ring of kRing slots of near wake-ups (DSPs to
  // wake at an edge e in slot e mod kRing).
  static constexpr uint64_t kNever = ~uint64_t(0);
  static constexpr size_t kRing = 64;
  std::vector<uint8_t> ready_;
  std::vector<const bool*> valid_pins_;
  std::vector<const BusWord*> data_pins_;
  std::vector<uint64_t> wake_, ready_mask_, far_mask_, ring_;
  size_t words_n_ = 1;
  int finished_ = 0;
  uint64_t last_free_ = 0;             // the latest busy_until of the finished DSPs
  Pin<bool> rst_;                      // read without the port call
  bool done_ = false, busy0_ = false;  // what done holds; DSP 0 computing (a traced register)
};

}  // namespace vrw::rtl::virim
