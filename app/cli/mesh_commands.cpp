// The batch commands on meshes and weights: info, weights, deform.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/cli/cli.h"
#include "app/cli/output.h"
#include "app/state/coords_compute.h"
#include "app/io/scene_import.h"
#include "app/cli/scene_input.h"
#include "cagelab/cage_check.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/weights_io.h"

namespace cagelab::app {
namespace {

CoordKind require_kind(const std::string& name) {
  CoordKind k = CoordKind::None;
  if (!parse_coord_kind(name, k) || k == CoordKind::None)
    throw std::runtime_error("unknown coordinates '" + name + "' (use mvc, green or harmonic)");
  return k;
}

std::string describe(const std::string& path, const Mesh& m) {
  std::ostringstream o;
  o.precision(6);
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  o << path << ": " << m.vertex_count() << " vertices, " << m.face_count() << " triangles";
  if (m.triangulated) o << " (split from " << m.polygon_count << " polygons)";
  o << "\n  bbox [" << lo(0) << ", " << lo(1) << ", " << lo(2) << "] - [" << hi(0) << ", " << hi(1) << ", " << hi(2)
    << "], diagonal " << bbox_diagonal(m.V) << "\n";
  o << "  " << cage_report_summary(check_cage(m)) << "\n";
  return o.str();
}

struct InfoArgs {
  std::vector<std::string> files;
  std::string cage;
  int threads = 0;
};

int run_info(const InfoArgs& a) {
  Mesh cage;
  if (!a.cage.empty()) {
    Status s = read_mesh(a.cage, cage);
    if (!s) return fail(s);
  }
  for (const std::string& f : a.files) {
    if (is_scene_file(f)) {
      SceneFile scene;
      Status s = read_scene(f, scene);
      if (!s) return fail(s);
      print_warnings(s);
      print_scene_info(f, scene, std::cout);
      continue;
    }
    Mesh m;
    Status s = read_mesh(f, m);
    if (!s) return fail(s);
    print_warnings(s);
    std::cout << describe(f, m);
    if (!a.cage.empty()) {
      const long out = count_outside(m.V, cage, nullptr, a.threads);
      std::cout << "  " << out << " of " << m.vertex_count() << " vertices outside " << a.cage << "\n";
    }
  }
  return 0;
}

struct BindArgs {
  SceneInput scene;
  std::string coords;
  std::string weights;
  std::string pose;
  std::string output;
  int threads = 0;
  int grid = 64;
  bool binary = true;
};

/// Binds a loaded scene (computing the coordinates, or from a weights file).
Status bind_scene(const BindArgs& a, const Mesh& character, const Mesh& cage, Binding& b) {
  Status s;
  const CageReport report = check_cage(cage);
  const std::string cage_name = a.scene.fbx.empty() ? a.scene.cage : a.scene.fbx + " (its cage)";
  if (!report.closed) s.warnings.push_back(cage_name + ": the cage is not closed; coordinates may be wrong");
  if (!a.weights.empty()) {
    WeightsFile wf;
    const CoordKind vertex_kind = a.coords.empty() ? CoordKind::MeanValue : require_kind(a.coords);
    Status r = read_weights(a.weights, character.vertex_count(), cage.vertex_count(), cage.face_count(), wf,
                            vertex_kind, a.threads);
    if (!r) return r;
    r = Binding::from_weights(cage, wf.kind, std::move(wf.W), std::move(wf.Psi), b);
    if (!r) return Status::error(a.weights + ": " + r.message);
    return s;
  }
  if (a.coords.empty()) return Status::error("give --coords mvc|green|harmonic or --weights W.txt");
  BindOptions opt;
  opt.threads = a.threads;
  opt.harmonic_grid = a.grid;
  const CoordKind kind = require_kind(a.coords);
  Status r = compute_binding(character, cage, kind, b, stderr_progress(std::string("binding ") + coord_kind_label(kind)), opt);
  if (!r) return r;
  for (auto& w : r.warnings) s.warnings.push_back(w);
  return s;
}

int run_weights(const BindArgs& a) {
  Mesh character, cage;
  Status s = load_scene(a.scene, character, cage);
  if (!s) return fail(s);
  Binding b;
  s = bind_scene(a, character, cage, b);
  if (!s) return fail(s);
  print_warnings(s);
  s = write_weights(a.output, b.W(), b.Psi(), a.threads);
  if (!s) return fail(s);
  return 0;
}

int run_deform(const BindArgs& a) {
  Mesh character, cage, pose;
  Status s = read_mesh(a.pose, pose);
  if (!s) return fail(s);
  s = load_scene(a.scene, character, cage);
  if (!s) return fail(s);
  if (pose.vertex_count() != cage.vertex_count())
    return fail(Status::error(a.pose + ": the pose has " + std::to_string(pose.vertex_count()) +
                              " vertices but the cage has " + std::to_string(cage.vertex_count())));
  if (pose.F.rows() != cage.F.rows() || pose.F != cage.F)
    return fail(Status::error(a.pose + ": the pose's faces differ from the cage's faces"));
  Binding b;
  s = bind_scene(a, character, cage, b);
  if (!s) return fail(s);
  print_warnings(s);
  Mesh out;
  out.V = b.deform(pose.V);
  out.F = character.F;
  WriteOptions wo;
  wo.binary_ply = a.binary;
  s = write_mesh(a.output, out, wo);
  if (!s) return fail(s);
  return 0;
}

}  // namespace

void add_core_commands(CLI::App& cli, CommandRunner& run) {
  auto info = std::make_shared<InfoArgs>();
  CLI::App* ci = cli.add_subcommand("info", "Counts, bounding box, closedness and orientation of meshes");
  ci->add_option("files", info->files, "Mesh files (OBJ, OFF, PLY)")->required();
  ci->add_option("--cage", info->cage, "Also count the vertices of each file outside this cage");
  ci->add_option("--threads", info->threads, "Worker threads (0 = all cores)");
  ci->callback([info, &run] { run = [info] { return run_info(*info); }; });

  auto wa = std::make_shared<BindArgs>();
  CLI::App* cw = cli.add_subcommand("weights", "Compute the coordinates of a character in a cage and save them");
  add_scene_options(cw, wa->scene);
  cw->add_option("--coords", wa->coords, "mvc, green or harmonic")->required();
  cw->add_option("--threads", wa->threads, "Worker threads (0 = all cores)");
  cw->add_option("--grid", wa->grid, "Harmonic grid cells on the longest side (32-128)")->check(CLI::Range(8, 256));
  cw->add_option("-o,--output", wa->output, "Weights file (.txt)")->required();
  cw->callback([wa, &run] { run = [wa] { return run_weights(*wa); }; });

  auto da = std::make_shared<BindArgs>();
  CLI::App* cd = cli.add_subcommand("deform", "Deform a character by a posed cage");
  add_scene_options(cd, da->scene);
  cd->add_option("--pose", da->pose, "The posed cage: same vertex count and faces as --cage")->required();
  cd->add_option("--coords", da->coords, "mvc, green or harmonic (computed now)");
  cd->add_option("--weights", da->weights, "Weights file saved by `cagelab weights` (instead of computing)");
  cd->add_option("--threads", da->threads, "Worker threads (0 = all cores)");
  cd->add_option("--grid", da->grid, "Harmonic grid cells on the longest side (32-128)")->check(CLI::Range(8, 256));
  cd->add_flag("!--ascii", da->binary, "Write PLY as ascii instead of binary");
  cd->add_option("-o,--output", da->output, "Deformed character (.obj, .off, .ply)")->required();
  cd->callback([da, &run] { run = [da] { return run_deform(*da); }; });
}

}  // namespace cagelab::app
