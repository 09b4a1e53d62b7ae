// The vrw command registry. Every subcommand's file registers itself at static-initialisation
// time; main() builds the CLI from whatever is linked in, so a model adds its commands from
// its own folder (models/<arch>/cmd.cpp) and no list names it.
//
//   void register_cube3(CLI::App& root, std::vector<Command>& out) { ... }
//   VRW_REGISTER_COMMANDS(50, register_cube3)   // in namespace vrw::cli; order in `vrw --help`
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace vrw::cli {

struct Command {
  CLI::App* app;             // the parsed subcommand
  std::function<int()> run;  // runs it; returns an exit code, throws vrw::Error
};
using Registrar = void (*)(CLI::App& root, std::vector<Command>& out);

// Order: built-ins 0-9, golden casters 10-49, models 50 and up.
bool register_commands(int order, const char* name, Registrar r);
// Calls every registrar in order.
void add_registered_commands(CLI::App& root, std::vector<Command>& out);

}  // namespace vrw::cli

#define VRW_REGISTER_COMMANDS(order, fn)                                          \
  namespace {                                                                     \
  const bool vrw_registered_##fn = ::vrw::cli::register_commands(order, #fn, fn); \
  }
