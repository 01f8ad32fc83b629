#pragma once
// Scene export commands: `cagelab export-gltf` (an animation as glTF morph targets) and
// `cagelab export-scene` (the character and cage as one FBX / GLB / Collada scene).
#include <CLI/CLI.hpp>

#include "app/cli/cli.h"

namespace cagelab::app {

/// Adds the `export-gltf` and `export-scene` subcommands.
void add_gltf_command(CLI::App& cli, CommandRunner& run);

}  // namespace cagelab::app
