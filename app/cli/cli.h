#pragma once
// The command line: `cagelab [SUBCOMMAND] [OPTIONS]`. Each module adds its subcommands; the one the
// user chose sets `run`, which the entry point calls after parsing.
#include <CLI/CLI.hpp>
#include <functional>

namespace cagelab::app {

/// What the chosen subcommand does; returns the process exit code.
using CommandRunner = std::function<int()>;

void add_core_commands(CLI::App& cli, CommandRunner& run);    // info, weights, deform      (cli_core.cpp)
void add_viewer_commands(CLI::App& cli, CommandRunner& run);  // view, snapshot (and no subcommand)
void add_anim_commands(CLI::App& cli, CommandRunner& run);    // render, export-frames, export-gltf

/// Parses argv and runs the chosen subcommand; returns the exit code. Never throws.
int run_cli(int argc, char** argv);

}  // namespace cagelab::app
