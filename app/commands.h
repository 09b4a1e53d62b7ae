// Subcommand registration: each caster or model adds its subcommand from a
// file of its own, so the CLI grows without one file owning every command.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace vrw::cli {

struct Command {
  CLI::App* app;            // the parsed subcommand
  std::function<int()> run; // runs it; returns an exit code, throws vrw::Error
};
using Registrar = void (*)(CLI::App& root, std::vector<Command>& out);

// Every registrar listed here is called by main (declared in their own files).
void register_vfray(CLI::App& root, std::vector<Command>& out);
void register_object_order(CLI::App& root, std::vector<Command>& out);
void register_hybrid(CLI::App& root, std::vector<Command>& out);
void register_cube3(CLI::App& root, std::vector<Command>& out);
inline void register_none(CLI::App&, std::vector<Command>&) {}

}  // namespace vrw::cli
