// `cagelab fit-pose`: the cage pose that moves pinned character vertices to targets (fit_pose.h).
#include "cagelab/fit_pose.h"

#include <memory>

#include "app/cli/cli.h"
#include "app/cli/options.h"
#include "app/cli/output.h"
#include "cagelab/io/read_pose_pins.h"
#include "cagelab/io/write_mesh.h"

namespace cagelab::app {
namespace {

struct FitPoseArgs {
  SceneInput scene;
  BindInput bind;
  std::string targets;
  std::vector<int> locks;
  std::string prior = "arap";
  FitPoseOptions options;
  std::string output;
};

int run_fit_pose(const FitPoseArgs& a) {
  Mesh character, cage;
  Status s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  // Every input is checked before the (possibly long) binding.
  std::vector<PosePin> pins;
  s = read_pose_pins(a.targets, character.vertex_count(), pins);
  if (!s) return fail(s);
  for (size_t k = 0; k < a.locks.size(); ++k)
    if (a.locks[k] < 0 || a.locks[k] >= cage.vertex_count())
      return fail(Status::error("--lock: cage vertex " + std::to_string(a.locks[k]) + " out of range (" +
                                std::to_string(cage.vertex_count()) + " cage vertices in " + a.scene.cage_name() +
                                ")"));
  FitPoseOptions options = a.options;
  options.prior = a.prior == "laplacian" ? PosePrior::Laplacian : PosePrior::Arap;
  Binding b;
  s = bind_for_command(a.bind, character, cage, a.scene.cage_name(), b);
  if (!s) return fail(s);
  print_warnings(s);
  Eigen::MatrixXd P;
  s = fit_pose(b, pins, a.locks, options, P);
  if (!s) return fail(Status::error(a.targets + ": " + s.message));
  s = write_mesh(a.output, with_positions(cage, P));
  if (!s) return fail(s);
  return 0;
}

}  // namespace

void add_fit_pose_command(CLI::App& cli, CommandRunner& run) {
  auto fa = std::make_shared<FitPoseArgs>();
  CLI::App* c = cli.add_subcommand(
      "fit-pose", "Pose the cage so that pinned character vertices reach their targets, the cage as rigid as it can");
  add_scene_options(c, fa->scene);
  c->add_option("--targets", fa->targets,
                "Pins: one line per character vertex, its 0-based index then target x y z ('#' comments)")
      ->required();
  add_bind_options(c, fa->bind);
  c->add_option("--lock", fa->locks, "Cage vertices that stay put (0-based, comma-separated)")->delimiter(',');
  c->add_option("--pose-prior", fa->prior, "arap (as rigid as possible, default) or laplacian")
      ->check(CLI::IsMember({"arap", "laplacian"}));
  c->add_option("--stiffness", fa->options.stiffness, "Weight of the prior against the pins (default 0.001)")
      ->check(CLI::PositiveNumber);
  c->add_option("--iterations", fa->options.iterations, "Local-global iterations at most (default 200)")
      ->check(CLI::Range(1, 100000));
  c->add_option("-o,--output", fa->output, "The posed cage (.obj, .off, .ply): the cage's faces, new positions")
      ->required();
  c->callback([fa, &run] { run = [fa] { return run_fit_pose(*fa); }; });
}

}  // namespace cagelab::app
