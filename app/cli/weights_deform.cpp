// `cagelab weights` (compute the coordinates and save them) and `cagelab deform` (one posed cage, one
// deformed character).
#include <iostream>
#include <memory>

#include "app/cli/cli.h"
#include "app/cli/options.h"
#include "app/cli/output.h"
#include "cagelab/stream_bind.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/weights_io.h"

namespace cagelab::app {
namespace {

BindOptions options_of(const BindInput& in) {
  BindOptions o;
  o.threads = in.threads;
  o.params = in.params;
  return o;
}

Progress progress_of(CoordKind kind) { return stderr_progress(std::string("binding ") + coord_kind_label(kind)); }

struct WeightsArgs {
  SceneInput scene;
  BindInput bind;
  std::string output;
};

int run_weights(const WeightsArgs& a) {
  Mesh character, cage;
  Status s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  CoordKind kind = CoordKind::None;
  s = parse_coords_option(a.bind.coords, kind);
  if (!s) return fail(s);
  print_warnings(binding_warnings(character, cage, a.scene.cage_name(), true, a.bind.threads));
  // Written while computing: the file's blocks are never all in memory, and no partial file is left.
  s = cagelab::write_weights_streaming(a.output, character, cage, kind, progress_of(kind), options_of(a.bind));
  if (!s) return fail(s);
  print_warnings(s);
  return 0;
}

struct DeformArgs {
  SceneInput scene;
  BindInput bind;
  std::string pose;
  std::string output;
  bool binary = true;
};

int run_deform(const DeformArgs& a) {
  Mesh character, cage, pose;
  Status s = read_mesh(a.pose, pose);
  if (!s) return fail(s);
  s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  s = check_cage_pose(a.pose, pose, cage);
  if (!s) return fail(s);
  print_warnings(s);
  Mesh out;
  if (!a.bind.weights.empty()) {
    Binding b;
    s = bind_for_command(a.bind, character, cage, a.scene.cage_name(), b);
    if (!s) return fail(s);
    print_warnings(s);
    out.V = b.deform(pose.V);
  } else {
    // One pose: the coordinates are computed block by block, used and dropped (stream_bind.h).
    CoordKind kind = CoordKind::None;
    s = parse_coords_option(a.bind.coords, kind);
    if (!s) return fail(s);
    print_warnings(binding_warnings(character, cage, a.scene.cage_name(), true, a.bind.threads));
    s = cagelab::deform_streaming(character, cage, kind, pose.V, out.V, progress_of(kind), options_of(a.bind));
    if (!s) return fail(s);
    print_warnings(s);
  }
  out.F = character.F;
  WriteOptions wo;
  wo.binary_ply = a.binary;
  s = write_mesh(a.output, out, wo);
  if (!s) return fail(s);
  return 0;
}

}  // namespace

void add_weights_deform_commands(CLI::App& cli, CommandRunner& run) {
  auto wa = std::make_shared<WeightsArgs>();
  CLI::App* cw = cli.add_subcommand("weights", "Compute the coordinates of a character in a cage and save them");
  add_scene_options(cw, wa->scene);
  BindOptionsSpec computed;
  computed.coords_required = true;
  computed.weights = false;
  add_bind_options(cw, wa->bind, computed);
  cw->add_option("-o,--output", wa->output, "Weights file (.txt)")->required();
  cw->callback([wa, &run] { run = [wa] { return run_weights(*wa); }; });

  auto da = std::make_shared<DeformArgs>();
  CLI::App* cd = cli.add_subcommand("deform", "Deform a character by a posed cage");
  add_scene_options(cd, da->scene);
  cd->add_option("--pose", da->pose, "The posed cage: same vertex count and faces as --cage")->required();
  add_bind_options(cd, da->bind);
  cd->add_flag("!--ascii", da->binary, "Write PLY as ascii instead of binary");
  cd->add_option("-o,--output", da->output, "Deformed character (.obj, .off, .ply)")->required();
  cd->callback([da, &run] { run = [da] { return run_deform(*da); }; });
}

}  // namespace cagelab::app
