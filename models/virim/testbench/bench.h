// VIRIM benches: render a frame through `modules` pin-level VIRIM modules (each one geometry
// unit and one ray-casting unit, the volume replicated in each, the frame split into bands of
// planes), each driven by its host over TLM; check the image against the golden object-order
// caster's bit-accurate path. One elaboration per process: call run_virim once per process.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "models/virim/rtl_models/virim.h"
#include "models/virim/tlm/host_interface.h"
#include "models/virim/tlm/module_model.h"
#include "reference/object_order/object_order_params.h"
#include "reference/volume.h"
#include "testbench/common/model_run.h"

namespace vrw::bench::virim {

// Which model of a module runs the frame: the pin-level machine (rtl_models/virim.h) or the
// loosely-timed module on the same cores and latencies (tlm/module_model.h; tens of times
// faster, no VCD).
enum class VirimModel { kRtl, kTlm };

struct VirimOptions {
  rtl::virim::VirimParams hw;
  VirimModel model = VirimModel::kRtl;
  int modules = 1;
  // Per-ray entry and exit instead of the whole box (HostSetup; the TLM model implements it).
  bool ray_clip = false;
  tlmc::virim::HostLinkParams host{10, 4, 2};  // open choice: a VME-class host bus, 4 bytes at 10 MHz
  std::string vcd;                             // without .vcd; module 0 is traced
  bool check = false;
  void validate() const;
  nlohmann::json to_json() const;
};

// The model's parameters for the object-order params (bit-accurate widths must match the
// hardware's: voxel, weight, density and gradient widths come from p.fixed).
void apply_widths(rtl::virim::VirimParams& hw, const oo::ObjectOrderParams& p);
// Throws param_error (one line) when the volume does not fit the DRAM.
void check_volume_fits(const rtl::virim::NeighbourMemoryParams& m, const Volume& vol);

// The golden's bit-accurate image as integers (RGBA, accum_bits fraction).
std::vector<int64_t> golden_pixels(const Volume& vol, const oo::ObjectOrderParams& p);

ModelRun run_virim(const Volume& vol, oo::ObjectOrderParams p, VirimOptions o);

// Table 1 (Section 3.4). One rule for every row: a 45-degree rotation about one axis (azimuth
// 45, elevation 0: the view-aligned box of the rotated volume is 2.2-2.5x the data); one ray
// and one slice per voxel spacing (image edge = ceil(volume diagonal), step 1 voxel); ramp TF;
// Heidelberg shading with two lights; the default hardware (40 MHz, 16 DSPs x 15 cycles, 512-word
// FIFOs, brick pages); and the host's per-ray entry and exit (table1_options): Section 3.2 stores
// "the starting point of the ray" per ray, so the host starts each ray where it enters the data
// cube and the geometry unit resamples about one location per voxel, not the whole box. The
// TLM model runs it (the pin-level model gives the same cycles, but a 256^3 frame takes minutes).
struct Table1Row {
  int modules;
  const char* file;  // under the data directory
  const char* dataset;
  double paper_hz;
};
extern const Table1Row kTable1[3];
oo::ObjectOrderParams table1_params(const Volume& vol);
VirimOptions table1_options();  // the TLM model, per-ray entry and exit, default hardware
ModelRun run_table1_row(const Table1Row& row, const std::string& data_dir, VirimOptions base);

// Why the frame takes as long as it does, from the run's stats (ModelRun::details["explain"]).
nlohmann::json explain(const ModelRun& r);

}  // namespace vrw::bench::virim
