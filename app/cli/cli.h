#pragma once
// The command line: `cagelab [SUBCOMMAND] [OPTIONS]`. Each file of app/cli/ adds its subcommands; the
// one the user chose sets `run`, which the entry point calls after parsing. The options they share
// and the one binding function are in options.h.
#include <CLI/CLI.hpp>
#include <functional>

namespace cagelab::app {

/// What the chosen subcommand does; returns the process exit code.
using CommandRunner = std::function<int()>;

void add_coords_command(CLI::App& cli, CommandRunner& run);           // coords           (coords.cpp)
void add_info_command(CLI::App& cli, CommandRunner& run);             // info             (info.cpp)
void add_weights_deform_commands(CLI::App& cli, CommandRunner& run);  // weights, deform  (weights_deform.cpp)
void add_fit_pose_command(CLI::App& cli, CommandRunner& run);         // fit-pose          (fit_pose.cpp)
void add_viewer_commands(CLI::App& cli, CommandRunner& run);          // view, no subcommand (view.cpp)
void add_snapshot_command(CLI::App& cli, CommandRunner& run);         // snapshot           (snapshot.cpp)
void add_export_frames_command(CLI::App& cli, CommandRunner& run);    // export-frames     (export_frames.cpp)
void add_gltf_commands(CLI::App& cli, CommandRunner& run);            // export-gltf, export-scene   (export_gltf.cpp)
void add_render_command(CLI::App& cli, CommandRunner& run);           // render            (render.cpp)
void add_compare_command(CLI::App& cli, CommandRunner& run);          // compare           (compare.cpp)
void add_cage_command(CLI::App& cli, CommandRunner& run);             // cage              (cage.cpp)

/// Parses argv and runs the chosen subcommand; returns the exit code. Never throws.
int run_cli(int argc, char** argv);

}  // namespace cagelab::app
