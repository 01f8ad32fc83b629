#pragma once
// The option groups the commands share, each declared once, and the one function through which every
// command that binds gets its binding:
//   - the scene: `--mesh M --cage C` (or `--fbx F` with `--fbx-character/--fbx-cage`);
//   - the coordinates: `--coords TOKEN` (a type of the table, coord_types.h), `--weights W.txt`, one
//     option per parameter of the table (`--grid N`), `--threads N`;
//   - the time step: `--fps`.
#include <string>

#include "cagelab/binding.h"
#include "cagelab/cage_pose.h"  // check_cage_pose, for every command that takes --pose
#include "cagelab/coord_types.h"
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

  /// How messages and sessions name the two: the file, or the scene file and its node.
  std::string character_name() const { return fbx.empty() ? mesh : fbx + "#Character"; }
  std::string cage_name() const { return fbx.empty() ? cage : fbx + "#Cage"; }
};

/// Adds --mesh, --cage, --fbx, --fbx-character and --fbx-cage to a subcommand.
void add_scene_options(CLI::App* cmd, SceneInput& in);

/// Reads the pair: from --mesh and --cage, or from the scene file --fbx (see scene_import.h). Fails
/// with a message naming the file (and line) when either cannot be read, when neither --mesh/--cage
/// nor --fbx was given, or when both were.
Status read_scene_input(const SceneInput& in, Mesh& character, Mesh& cage);

/// How a command binds.
struct BindInput {
  std::string coords;   ///< --coords: a token of the table (or "none" where allowed); empty: the default
  std::string weights;  ///< --weights W.txt: read instead of computed
  CoordParams params;   ///< --grid and the other parameters of the table
  int threads = 0;      ///< --threads (0 = all cores)
};

/// What a command's coordinate options accept.
struct BindOptionsSpec {
  bool coords_required = false;  ///< --coords must be given (`weights`)
  bool weights = true;           ///< offers --weights
  bool allow_none = false;       ///< accepts --coords none (draw without binding)
  bool threads = true;           ///< offers --threads (the viewer binds on all cores)
  const char* default_token = "mvc";
};

/// Adds --coords, --weights (unless spec.weights is false), one option per parameter of the table,
/// and --threads (unless spec.threads is false).
void add_bind_options(CLI::App* cmd, BindInput& in, const BindOptionsSpec& spec = {});

/// Adds --nu, --gamma, --prior, ...: every parameter of the table of coordinate types, into `params`.
void add_coord_param_options(CLI::App* cmd, CoordParams& params);

/// Adds --threads alone (commands that do not bind).
void add_threads_option(CLI::App* cmd, int& threads, const char* help = "Worker threads (0 = all cores)");

/// Adds --fps (positive).
void add_fps_option(CLI::App* cmd, double& fps, const std::string& help);

/// The kind --coords names: the default when it is empty, None only when allowed. Fails with a
/// message listing the table's tokens.
Status parse_coords_option(const std::string& token, CoordKind& kind, bool allow_none = false,
                           const char* default_token = "mvc");

/// Parses a comma-separated list of the table's tokens ("mvc,green" or "all"); fails on an unknown or
/// repeated type.
Status parse_coords_list(const std::string& list, std::vector<CoordKind>& kinds);

/// Warnings about a pair before binding it: an open cage and, with `outside`, character vertices
/// outside the cage (named by `cage_name`).
Status binding_warnings(const Mesh& character, const Mesh& cage, const std::string& cage_name, bool outside,
                        int threads);

/// Computes the coordinates of `kind` with `in.params` on `in.threads` threads, with progress on stderr
/// (no warnings about the pair: see binding_warnings).
Status compute_for_command(const BindInput& in, CoordKind kind, const Mesh& character, const Mesh& cage, Binding& out);

/// Binds the character to the cage for a command: reads `in.weights` (whose shape must fit the cage;
/// --coords, when given, names its type), or computes the coordinates of `kind` with `in.params` on
/// `in.threads` threads, with progress on stderr. Warnings (an open cage, vertices outside it) come
/// back in the Status. `cage_name` names the cage in them.
Status bind_for_command(const BindInput& in, CoordKind kind, const Mesh& character, const Mesh& cage,
                        const std::string& cage_name, Binding& out);

/// The same for commands that already parsed --coords: parses it (default mvc) and binds.
Status bind_for_command(const BindInput& in, const Mesh& character, const Mesh& cage, const std::string& cage_name,
                        Binding& out);

}  // namespace cagelab::app
