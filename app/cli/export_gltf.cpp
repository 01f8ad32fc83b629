// export-gltf: an animation as glTF 2 morph targets; export-scene: the pair as one scene file.
#include "app/cli/cli.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli/output.h"
#include "app/io/gltf_export.h"
#include "app/io/scene_import.h"
#include "app/cli/options.h"
#include "cagelab/animation_io.h"

namespace cagelab::app {
namespace {

struct GltfArgs {
  SceneInput scene;
  BindInput bind;
  std::string anim;
  std::string output;
  double fps = 0;
  bool with_cage = false;
  bool step = false;
  bool smooth = false;
  bool no_normals = false;
};

int run_export_gltf(const GltfArgs& a) {
  Mesh character, cage;
  Status s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  KeyframeTrack track;
  track.set_interpolation(a.smooth ? Interpolation::Smooth : Interpolation::Linear);
  s = read_animation(a.anim, cage.V, track);
  if (!s) return fail(s);
  Binding b;
  s = bind_for_command(a.bind, character, cage, a.scene.cage_name(), b);
  if (!s) return fail(s);
  print_warnings(s);
  GltfExportOptions o;
  o.fps = a.fps;
  o.with_cage = a.with_cage;
  o.normals = !a.no_normals;
  o.interpolation = a.step ? GltfInterpolation::Step : GltfInterpolation::Linear;
  s = export_animation_gltf(character, b, track, o, a.output, stderr_progress("exporting", true));
  if (!s) return fail(s);
  const size_t samples = gltf_sample_times(track, o).size();
  std::cerr << "cagelab: wrote " << a.output << " (" << samples << " morph targets, " << character.vertex_count()
            << " vertices)\n";
  return 0;
}

struct SceneArgs {
  SceneInput scene;
  std::string output;
};

int run_export_scene(const SceneArgs& a) {
  Mesh character, cage;
  Status s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  s = write_scene_file(a.output, character, cage);
  if (!s) return fail(s);
  return 0;
}

}  // namespace

void add_gltf_commands(CLI::App& cli, CommandRunner& run) {
  auto ga = std::make_shared<GltfArgs>();
  CLI::App* g = cli.add_subcommand("export-gltf", "Write an animation as a glTF file of morph targets (.glb, .gltf)");
  add_scene_options(g, ga->scene);
  g->add_option("--anim", ga->anim, "Animation file (keyframes of cage displacements)")->required();
  add_bind_options(g, ga->bind);
  add_fps_option(g, ga->fps, "Sample at this many frames per second (default: at the keyframes)");
  g->add_flag("--with-cage", ga->with_cage, "Also write the cage, animated, as a second mesh");
  g->add_flag("--step", ga->step, "Hold each sample until the next (STEP) instead of blending (LINEAR)");
  g->add_flag("--smooth", ga->smooth, "Interpolate the keyframes smoothly (with --fps) instead of linearly");
  g->add_flag("--no-normals", ga->no_normals, "Leave out vertex normals and their morph deltas");
  g->add_option("-o,--output", ga->output, "Output file (.glb or .gltf)")->required();
  g->callback([ga, &run] { run = [ga] { return run_export_gltf(*ga); }; });

  auto sa = std::make_shared<SceneArgs>();
  CLI::App* e = cli.add_subcommand("export-scene",
                                   "Write the character and the cage as one scene file with nodes Character and Cage "
                                   "(.fbx as ASCII FBX, .glb, .dae)");
  add_scene_options(e, sa->scene);
  e->add_option("-o,--output", sa->output, "Output file (.fbx, .glb or .dae)")->required();
  e->callback([sa, &run] { run = [sa] { return run_export_scene(*sa); }; });
}

}  // namespace cagelab::app
