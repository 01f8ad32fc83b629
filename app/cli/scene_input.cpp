#include "app/cli/scene_input.h"

#include <CLI/CLI.hpp>

#include "app/io/scene_import.h"
#include "cagelab/io/read_mesh.h"

namespace cagelab::app {

void add_scene_options(CLI::App* cmd, SceneInput& in) {
  cmd->add_option("--mesh", in.mesh, "Character mesh (OBJ, OFF, PLY)");
  cmd->add_option("--cage", in.cage, "Cage: a closed triangle mesh around the character");
  cmd->add_option("--fbx", in.fbx,
                  "A scene file holding nodes named Character and Cage (FBX, glTF, GLB, Collada), instead of "
                  "--mesh and --cage");
  cmd->add_option("--fbx-character", in.fbx_character,
                  "With --fbx: the mesh to use as the character, by its number in `cagelab info F`")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fbx-cage", in.fbx_cage,
                  "With --fbx: the mesh to use as the cage, by its number in `cagelab info F`")
      ->check(CLI::NonNegativeNumber);
}

Status load_scene(const SceneInput& in, Mesh& character, Mesh& cage) {
  if (!in.fbx.empty()) {
    if (!in.mesh.empty() || !in.cage.empty()) return Status::error("give either --fbx or --mesh and --cage, not both");
    SceneFile scene;
    Status s = read_scene(in.fbx, scene);
    if (!s) return s;
    SceneChoice choice;
    choice.character = in.fbx_character;
    choice.cage = in.fbx_cage;
    long ch = -1, cg = -1;
    Status p = pick_scene_meshes(scene, choice, ch, cg);
    if (!p)
      return Status::error(p.message + " (pick them with --fbx-character N --fbx-cage N, numbered as `cagelab info " +
                           in.fbx + "` lists them)");
    character = std::move(scene.geometry[static_cast<size_t>(ch)]);
    cage = std::move(scene.geometry[static_cast<size_t>(cg)]);
    return s;
  }
  if (in.fbx_character >= 0 || in.fbx_cage >= 0) return Status::error("--fbx-character and --fbx-cage need --fbx");
  if (in.mesh.empty() || in.cage.empty()) return Status::error("give --mesh and --cage (or --fbx)");
  Mesh m, c;
  Status s = read_mesh(in.mesh, m);
  if (!s) return s;
  Status sc = read_mesh(in.cage, c);
  if (!sc) return sc;
  s.warnings.insert(s.warnings.end(), sc.warnings.begin(), sc.warnings.end());
  character = std::move(m);
  cage = std::move(c);
  return s;
}

}  // namespace cagelab::app
