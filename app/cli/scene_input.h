#pragma once
// The character + cage pair every command loads: `--mesh M --cage C` (or `--fbx F`).
#include <string>

#include "cagelab/mesh.h"
#include "cagelab/status.h"

namespace CLI {
class App;  // CLI11 (included where the options are added: it is a heavy header)
}

namespace cagelab::app {

struct SceneInput {
  std::string mesh;  ///< character file (OBJ, OFF, PLY)
  std::string cage;  ///< cage file
  std::string fbx;   ///< a scene file holding both (FBX, glTF, GLB, Collada), instead of mesh + cage
  /// Entries of the scene file (as numbered by `cagelab info F`) to use instead of the nodes named
  /// Character and Cage; -1 = by name.
  long fbx_character = -1;
  long fbx_cage = -1;
};

/// Adds --mesh, --cage, --fbx, --fbx-character and --fbx-cage to a subcommand.
void add_scene_options(CLI::App* cmd, SceneInput& in);

/// Loads the pair: from --mesh and --cage, or from the scene file --fbx (see scene_import.h). Fails
/// with a message naming the file (and line) when either cannot be read, when neither --mesh/--cage
/// nor --fbx was given, or when both were.
Status load_scene(const SceneInput& in, Mesh& character, Mesh& cage);

}  // namespace cagelab::app
