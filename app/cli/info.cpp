// `cagelab info FILE… [--cage C]`: counts, bounding box, closed / manifold / orientation of meshes; with
// --cage, the vertices outside it; for scene files, their nodes and meshes.
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/cli.h"
#include "app/cli/options.h"
#include "app/cli/output.h"
#include "app/io/scene_import.h"
#include "cagelab/cage_check.h"
#include "cagelab/io/read_mesh.h"

namespace cagelab::app {
namespace {

std::string describe(const std::string& path, const Mesh& m, int threads) {
  std::ostringstream o;
  o.precision(6);
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  o << path << ": " << m.vertex_count() << " vertices, " << m.face_count() << " triangles";
  if (m.triangulated) {
    o << " (split from " << m.polygon_count << " polygons";
    if (m.has_quads()) o << ", " << m.quad_count() << " of them quads, kept as quads";
    o << ")";
  }
  o << "\n  bbox [" << lo(0) << ", " << lo(1) << ", " << lo(2) << "] - [" << hi(0) << ", " << hi(1) << ", " << hi(2)
    << "], diagonal " << bbox_diagonal(m.V) << "\n";
  o << "  " << cage_report_summary(check_cage(m, threads)) << "\n";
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
    std::cout << describe(f, m, a.threads);
    if (!a.cage.empty()) {
      const long out = count_outside(m.V, cage, nullptr, a.threads);
      std::cout << "  " << out << " of " << m.vertex_count() << " vertices outside " << a.cage << "\n";
    }
  }
  return 0;
}

}  // namespace

void add_info_command(CLI::App& cli, CommandRunner& run) {
  auto info = std::make_shared<InfoArgs>();
  CLI::App* ci = cli.add_subcommand("info", "Counts, bounding box, closedness and orientation of meshes");
  ci->add_option("files", info->files, "Mesh files (OBJ, OFF, PLY) or scene files (FBX, glTF, GLB, Collada)")
      ->required();
  ci->add_option("--cage", info->cage, "Also count the vertices of each file outside this cage");
  add_threads_option(ci, info->threads);
  ci->callback([info, &run] { run = [info] { return run_info(*info); }; });
}

}  // namespace cagelab::app
