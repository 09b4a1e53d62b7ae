// Design-space sweeps (issue 13): a spec names a vrw subcommand, base options and axes; every
// point of the expanded grid is one `vrw` child process with its own folder <out>/points/<id>/.
// `vrw sweep` (app/sweep.cpp) runs them, `vrw report` (app/report.cpp) shows a sweep folder.
//
// Spec (JSON):
//   {"command": "cube3",
//    "args": ["gen:ml:16"],                         positionals, passed first
//    "options": {"--size": "16x16", "--check": true},   base options (true = flag, false = omitted)
//    "axes": {"--bus-width": [8, 16, 32], "--clock-mhz": "50/150/50"},   lists or "from/to/step"
//    "zip": [["--a", "--b"]],                      axes that vary together (default: all crossed)
//    "fields": {"fps": "/frame/frame_rate_hz"},    JSON pointers into the stats (or a list)
//    "plots": [...], "paper": [[x, y], ...],       see scripts/plot.py
//    "golden": {"command": "hybrid", "options": {"--bit-accurate": true}},   optional: the golden
//        caster's image of each point, for the report's model / golden / difference triple; it
//        gets the args, the base options and axis values it accepts, and its own options
//    "options": {"--vcd": true}                    a VCD per point (points/<id>/trace.vcd)
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace vrw::sweep {

using ojson = nlohmann::ordered_json;

struct Axis {
  std::string option;  // as given to the child, e.g. "--bus-width"
  std::string column;  // the results column: the option without its leading dashes
  std::vector<ojson> values;
};

struct Point {
  std::string id;                 // 16 hex digits, a hash of the command and all its options
  ojson params;                   // column -> value, one per axis
  std::vector<std::string> args;  // the child's arguments after the subcommand name
};

struct Spec {
  std::string command;
  std::vector<std::string> args;
  std::vector<std::pair<std::string, ojson>> options;
  std::vector<Axis> axes;
  std::vector<std::vector<std::string>> zip;                // groups of options
  std::vector<std::pair<std::string, std::string>> fields;  // column -> JSON pointer
  ojson plots = ojson::array(), paper;
  std::string golden_command;  // "" when the spec has no golden
  std::vector<std::pair<std::string, ojson>> golden_options;
  bool vcd = false;  // "--vcd": true

  // Throws vrw::Error (exit 2) naming the bad key or value.
  static Spec parse(const ojson& j);
  // The points in a fixed order: dimensions (a zip group or a lone axis) nest in the order of
  // their first axis in "axes", the first outermost.
  std::vector<Point> expand() const;
};

// An option name as the child takes it: "bus-width" -> "--bus-width".
std::string option_name(const std::string& key);
// "from/to/step" (inclusive, integers stay integers) -> the values; throws on a bad range.
std::vector<ojson> parse_range(const std::string& option, const std::string& range);
// The arguments one option contributes: {"--x", "3"}, {"--flag"} for true, {} for false.
std::vector<std::string> option_args(const std::string& option, const ojson& value);

}  // namespace vrw::sweep
