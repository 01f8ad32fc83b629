// `cagelab cage (--mesh M | --fbx F [--fbx-character N]) [--vertices N] [--offset F] [--resolution G]
// -o C.obj|off|ply`: generates a cage around a character (cage_gen/generate_cage.h), checks it and
// writes it atomically; a cage that fails a check is never written.
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli/cli.h"
#include "app/cli/options.h"
#include "app/cli/output.h"
#include "app/io/scene_import.h"
#include "cagelab/cage_gen/generate_cage.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"

namespace cagelab::app {
namespace {

struct CageArgs {
  std::string mesh, fbx, output;
  long fbx_character = -1;
  CageGenOptions options;
  double offset = -1;
};

/// The character of a scene file: the entry given, else the one the scene's names pick, else the
/// entry with the most vertices.
Status read_scene_character(const std::string& path, long entry, Mesh& character) {
  SceneFile scene;
  Status s = read_scene(path, scene);
  if (!s) return s;
  if (entry >= static_cast<long>(scene.geometry.size()))
    return Status::error(path + ": no mesh " + std::to_string(entry) + " (it has " +
                         std::to_string(scene.geometry.size()) + "; `cagelab info " + path + "` lists them)");
  if (entry < 0) {
    long cage = -1;
    if (!pick_scene_meshes(scene, SceneChoice{}, entry, cage)) {
      entry = 0;
      for (size_t i = 1; i < scene.meshes.size(); ++i)
        if (scene.meshes[i].vertices > scene.meshes[static_cast<size_t>(entry)].vertices) entry = static_cast<long>(i);
    }
  }
  character = scene.geometry[static_cast<size_t>(entry)];
  return s;
}

int run_cage(const CageArgs& a) {
  if (a.mesh.empty() == a.fbx.empty()) return fail(Status::error("give either --mesh or --fbx"));
  if (a.fbx_character >= 0 && a.fbx.empty()) return fail(Status::error("--fbx-character needs --fbx"));
  MeshFormat format;
  if (!mesh_format_for(a.output, {}, format))
    return fail(Status::error(a.output + ": unknown mesh format (expected .obj, .off or .ply)"));
  Mesh character;
  Status s = a.fbx.empty() ? read_mesh(a.mesh, character) : read_scene_character(a.fbx, a.fbx_character, character);
  if (!s) return fail(s);
  print_warnings(s);
  CageGenOptions opt = a.options;
  opt.offset = a.offset;
  Mesh cage;
  CageGenStats st;
  s = cagelab::generate_cage(character, opt, cage, &st, stderr_progress("generating the cage"));
  if (!s) return fail(s);
  s = write_mesh(a.output, cage);
  if (!s) return fail(s);
  const CageValidity& v = st.validity;
  std::fprintf(stderr,
               "cagelab: %s: %ld vertices, %ld faces; clearance %.2f%%, mean distance %.2f%% of the diagonal; "
               "%d voxels across, closing radius %.1f voxels; %.2f s (voxelise %.2f, close %.2f, simplify %.2f, "
               "fit %.2f, check %.2f)\n",
               a.output.c_str(), static_cast<long>(cage.V.rows()), static_cast<long>(cage.F.rows()),
               100.0 * v.clearance / v.diagonal, 100.0 * v.mean_distance / v.diagonal, st.resolution, st.closing_radius,
               st.voxelise_seconds + st.close_seconds + st.extract_seconds + st.simplify_seconds + st.fit_seconds +
                   st.check_seconds,
               st.voxelise_seconds, st.close_seconds + st.extract_seconds, st.simplify_seconds, st.fit_seconds,
               st.check_seconds);
  return 0;
}

}  // namespace

void add_cage_command(CLI::App& cli, CommandRunner& run) {
  auto a = std::make_shared<CageArgs>();
  CLI::App* c = cli.add_subcommand("cage", "Generate a cage around a character (closed, enclosing, checked)");
  c->add_option("--mesh", a->mesh, "Character mesh (OBJ, OFF, PLY)");
  c->add_option("--fbx", a->fbx, "A scene file (FBX, glTF, GLB, Collada) holding the character");
  c->add_option("--fbx-character", a->fbx_character,
                "With --fbx: the mesh to cage, by its number in `cagelab info F` (default: the node named "
                "Character, else the largest mesh)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--vertices", a->options.vertices, "Target vertex count (default 150; the cage lands within 25%)");
  c->add_option("--offset", a->offset,
                "Smallest distance from the cage to the character, as a fraction of its diagonal (default 0.005)")
      ->check(CLI::Range(0.0, 0.25));
  c->add_option("--resolution", a->options.resolution,
                "Voxels along the character's longest side (default from the target count)")
      ->check(CLI::Range(16, 1024));
  c->add_option("-o,--output", a->output, "Output cage (.obj .off .ply)")->required();
  add_threads_option(c, a->options.threads);
  c->callback([a, &run] { run = [a] { return run_cage(*a); }; });
}

}  // namespace cagelab::app
