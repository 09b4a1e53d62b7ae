// Cube-3 benches: run a scene through the pin-level model (RTL bench), or the
// loosely-timed whole-machine model (TLM timing bench), and check the model's
// images against the golden hybrid caster in bit-accurate mode.
//
// One elaboration per process (SystemC): each run_* function elaborates a
// design and simulates it (testbench/common/simulation.h), so call one of them
// once per process (the CLI does; every test is its own ctest process).
// run_table3 elaborates all the rows' timing models in one design and
// simulates them side by side. Each run also fills the kit's ModelRun (the
// CLI's stats JSON and summary).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/cube3/rtl_models/cube3.h"
#include "models/cube3/testbench/host_setup.h"
#include "models/cube3/tlm/host_interface.h"
#include "models/cube3/tlm/timing_model.h"
#include "reference/hybrid/hybrid.h"
#include "testbench/common/golden_check.h"
#include "testbench/common/model_run.h"

namespace vrw::bench::cube3 {

struct Cube3Options {
  int n = -1;           // CFB edge; -1 = the smallest power of two that holds the volume
  int bus_width = -1;   // voxels per bus cycle; -1 = n/16 (what Table 3 implies), at least 1
  double bus_mhz = -1;  // -1 = the paper's clock for this n (Table 3: 8, 33 or 125 MHz)
  // (0 or other invalid values are rejected with a clear error when the blocks are built.)
  rtl::cube3::CfbMapping mapping = rtl::cube3::CfbMapping::kSkewed;
  int ray_buffer_slots = 3;
  // Whole CFB (the paper's frame: n^2 beams) or only the data's beams; the image is the same.
  rtl::cube3::FetchRegion fetch = rtl::cube3::FetchRegion::kCfb;
  bool fast_bus_at = false;  // the TLM timing model's Fast Bus: loosely (false) or approximately timed
  std::string vcd;           // VCD path without .vcd; empty = none
  int trace_module = 0, trace_lane = 0;
  tlmc::cube3::HostLinkParams host;
  bool with_timing_model = false;  // RTL bench: also run the TLM timing model on the same frame, side by side
  // Fills the defaults for a volume (n, width, clock) and validates.
  void resolve(const Volume& vol);
  nlohmann::json to_json() const;
};
int default_bus_width(int n);
double default_bus_mhz(int n);

struct Cube3RtlResult {
  Cube3Options options;
  Cube3Setup setup;
  std::vector<int64_t> base, image;  // integer pixels read back / warped on the host
  Image base_image, final_image;
  rtl::cube3::Cube3Stats stats;
  tlmc::cube3::HostLinkStats host;
  double wall_seconds = 0, sim_cycles_per_second = 0, load_seconds_modelled = 0;
  uint64_t simulated_cycles = 0;  // every clock of the run (load, frame, read-back)
  std::string vcd_path;
  bool have_timing = false;
  tlmc::cube3::TimingStats timing;  // with_timing_model: the TLM model's frame
  ModelRun run;                     // the kit's result: images, timing, per-block stats
};
Cube3RtlResult run_cube3_rtl(const Volume& vol, const HybridParams& p, Cube3Options opt);

// 4D: a sequence of volumes of one size through one machine: each streamed into the CFB over
// the host link between frames (host.h), rendered and read back. frames[k] is frame k's result
// (blocks' counts in frames[0].run are totals); the run's details.sequence gives each frame's
// host-link load time against its frame time and which one bounds the 4D rate.
struct Cube3SequenceResult {
  std::vector<Cube3RtlResult> frames;
  double host_load_seconds = 0, frame_seconds = 0, rate_hz = 0;  // means per volume; 1/(load + frame)
  ModelRun run;
};
Cube3SequenceResult run_cube3_rtl_sequence(const std::vector<Volume>& vols, const HybridParams& p, Cube3Options opt);

struct Cube3TlmResult {
  Cube3Options options;
  tlmc::cube3::TimingStats stats;
  double wall_seconds = 0;
  ModelRun run;
};
// The volume's data does not change the timing; only its dims are used (the CFB is loaded with it
// when `load` is set, so the beams carry the data).
Cube3TlmResult run_cube3_tlm(const Volume& vol, const HybridParams& p, Cube3Options opt, bool load = true);

// Renders the golden hybrid caster bit-accurately and compares integer pixels: images[0] is the
// base plane, images[1] the final image (both must be bit-exact).
GoldenCheck check_against_golden(const Volume& vol, const HybridParams& p, const Cube3RtlResult& r);

// Table 3 of the paper: bus clock, dataset size, frame rate.
struct Table3Row {
  double bus_mhz = 0;
  int n = 0;
  double paper_hz = 0;
  int bus_width = 0;  // voxels per cycle used for the row
  tlmc::cube3::TimingStats stats;
  double error() const { return stats.frame_rate_hz / paper_hz - 1.0; }
};
std::vector<Table3Row> paper_table3();
// Simulates every row's timing model in one elaboration. `p` gives the view (any: the frame is
// bus bound); bus_width -1 = n/16 per row, any other value is used for every row (and validated).
std::vector<Table3Row> run_table3(std::vector<Table3Row> rows, const HybridParams& p, int bus_width = -1);
std::string format_table3(const std::vector<Table3Row>& rows);

}  // namespace vrw::bench::cube3
