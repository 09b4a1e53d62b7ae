// What every model's subcommand shares: the output options (-o, --stats, --vcd, --check,
// --repeat, --quiet), writing a ModelRun's images and stats JSON, and one result printer.
// A model's cmd.cpp maps its own flags onto its config and hands the ModelRun to finish().
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "testbench/common/model_run.h"

namespace vrw::cli {

struct ModelOutputOptions {
  std::string out, stats, vcd;
  bool check = false, quiet = false, fst = false;
  int repeat = 1;
  int64_t trace_from = -1, trace_cycles = -1;  // the VCD's cycle window (-1: not given)
  // `golden` names what --check compares with; `gtkw` the waveform save file for --vcd's help.
  void add(CLI::App& app, const std::string& default_out, const std::string& golden, const std::string& gtkw);
  std::string stats_path() const;                         // --stats, or <output stem>.json
  std::string image_path(const std::string& role) const;  // "image": -o; else <stem>_<role>.png
  std::string vcd_stem() const;                           // --vcd without .vcd ("" without --vcd)
  // Refuses unwritable outputs before anything is simulated (and validates --repeat).
  void check_writable_outputs(const std::vector<std::string>& roles) const;
};

// With --repeat N, runs `frame` N-1 more times, each in a child process (one elaboration per
// process), and sets the run's wall time to the median of all N.
void repeat_frames(bench::ModelRun& r, int repeat, const std::function<double()>& frame_wall_seconds);

// Writes the images (every role) and the stats JSON, turns the VCD into FST with --fst, prints
// the summary unless --quiet, and returns the exit code: 1 when --check found a difference.
int finish(const bench::ModelRun& r, const ModelOutputOptions& o);

// The summary: frame cycles, time and rate at the clock; bottleneck; each block's scalar stats;
// simulation speed; the golden check; files written.
void print_model_run(const bench::ModelRun& r, std::FILE* f);

}  // namespace vrw::cli
