// The Cell bench: one frame of VF-Ray on the Cell model (or the PPE-only baseline), its
// stats, the golden check against the VF-Ray float path, and the paper's Tables II and III
// from simulated time (each point one elaboration in a child process).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/cell/testbench/software.h"
#include "models/cell/tlm/cell.h"
#include "reference/image.h"
#include "reference/render_params.h"
#include "reference/vfray/mesh.h"
#include "reference/vfray/vfray.h"
#include "testbench/common/golden_check.h"
#include "testbench/common/model_run.h"

namespace vrw::bench::cell {

struct CellOptions {
  cellbe::CellParams machine;
  bool ppe_only = false;      // the PPE-only baseline (Table II divides by it)
  Faults faults;              // fault injection (tests)
  bool hazards_fatal = true;  // a local-store hazard is an error (false: counted, stale bytes read)
  std::string vcd;            // VCD path without .vcd
  void validate() const { machine.validate(); }
};

struct CellResult {
  Image image;
  uint64_t frame_cycles = 0;
  double frame_seconds = 0, wall_seconds = 0;
  FrameCounters counters;
  std::vector<cellbe::SpeStats> spes;
  cellbe::PpeStats ppe;
  cellbe::EibStats eib;
  cellbe::MicStats mic;
  std::vector<cellbe::Hazard> hazards;
  std::vector<cellbe::LsAllocation> ls_allocations;
  std::string bottleneck;
  std::string vcd;
  nlohmann::json stats_json() const;
};

CellResult run_cell(const vfray::TetMesh& mesh, const RenderParams& p, const CellOptions& o);
// The golden VF-Ray float path of the same frame, compared bit for bit (float bits), and
// as 16-bit values for the PSNR. mode: the golden's float mode (kSpe: the SPE-order mode
// the SPU's truncating arithmetic is checked against).
GoldenCheck check_against_golden(const vfray::TetMesh& mesh, const RenderParams& p, const Image& img,
                                 vfray::FloatMode mode = vfray::FloatMode::kIeee);
// The golden float mode a run of these options is checked against (the PPE-only baseline
// rounds as the PPE does: IEEE).
vfray::FloatMode golden_float_mode(const CellOptions& o);
ModelRun to_model_run(const CellResult& r, const CellOptions& o, const vfray::TetMesh& mesh, const RenderParams& p);

// Paper figures.
struct Table2Row {
  std::string dataset;
  double baseline_seconds = 0;
  std::vector<double> seconds, speedup, paper;  // 1..6 SPEs
  std::vector<nlohmann::json> bounds;           // per point: what limits it (model stats)
};
struct Table3Row {
  std::string dataset;
  std::vector<int> sizes;
  std::vector<double> seconds, paper;       // simulated, paper (256, 512, 1K, 2K, 4K)
  double slope = 0, intercept = 0, r2 = 0;  // seconds = intercept + slope * pixels
  double extrapolated_2k = 0, extrapolated_4k = 0;
};
// One simulated frame in a child process: {seconds, cycles, stats}.
nlohmann::json run_point(const std::string& mesh_path, const RenderParams& p, const CellOptions& o);
std::vector<Table2Row> run_table2(const std::vector<std::string>& meshes, const RenderParams& p, const CellOptions& o,
                                  int max_spes = 6);
Table3Row run_table3(const std::string& mesh, const RenderParams& p, const CellOptions& o,
                     const std::vector<int>& sizes);
std::string format_table2(const std::vector<Table2Row>& rows);
std::string format_table3(const std::vector<Table3Row>& rows);
const std::vector<double>& paper_table2(const std::string& dataset);  // "bluntfin", "post"
const std::vector<double>& paper_table3(const std::string& dataset);
std::string dataset_key(const std::string& mesh_path);
// The transfer function and view the tables use (the model's choice: the paper gives none).
RenderParams table_params(const vfray::TetMesh& mesh, int size);
vfray::TetMesh load_mesh(const std::string& path);

}  // namespace vrw::bench::cell
