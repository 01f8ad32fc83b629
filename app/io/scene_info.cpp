// The `info` report of a scene: its nodes, its meshes with their counts and bounding boxes, and which
// entries would be the character and the cage.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <string>

#include "app/io/scene_detail.h"
#include "app/io/scene_import.h"

namespace cagelab::app {

void print_scene_info(const std::string& path, const SceneFile& scene, std::ostream& out) {
  out << path << ": " << scene.format << " scene, " << scene.nodes.size() << " nodes, " << scene.assimp_mesh_count
      << " meshes\n";
  out << "  nodes:\n";
  for (const SceneNodeInfo& n : scene.nodes) {
    out << "    " << std::string(static_cast<size_t>(2 * n.depth), ' ') << (n.name.empty() ? "(unnamed)" : n.name);
    if (n.mesh_count > 0) out << "  (" << n.mesh_count << (n.mesh_count == 1 ? " mesh" : " meshes") << ")";
    if (n.entry >= 0) out << "  [" << n.entry << "]";
    out << "\n";
  }
  out << "  meshes:\n";
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMeshInfo& m = scene.meshes[i];
    const Mesh& g = scene.geometry[i];
    out << "    [" << i << "] " << (m.node_path.empty() ? "(unnamed)" : m.node_path) << " (mesh "
        << (m.mesh_name.empty() ? "(unnamed)" : "'" + m.mesh_name + "'") << "): " << m.vertices << " vertices, "
        << m.faces << " faces, " << m.triangles << " triangles";
    if (!m.stored_order) out << ", vertices re-welded";
    out << "\n";
    std::ostringstream bb;
    bb.precision(6);
    // A plain loop: Eigen's vectorised colwise min/max trips a false -Wmaybe-uninitialized in GCC 12.
    double lo[3] = {g.V(0, 0), g.V(0, 1), g.V(0, 2)}, hi[3] = {lo[0], lo[1], lo[2]};
    for (long r = 1; r < g.V.rows(); ++r)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], g.V(r, a));
        hi[a] = std::max(hi[a], g.V(r, a));
      }
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    bb << "        bbox [" << lo[0] << ", " << lo[1] << ", " << lo[2] << "] - [" << hi[0] << ", " << hi[1] << ", "
       << hi[2] << "], diagonal " << diag;
    out << bb.str() << "\n";
  }
  long ch = -1, cg = -1;
  std::string ch_why, cg_why;
  Status p = scene_detail::pick_with_reasons(scene, {}, ch, cg, ch_why, cg_why);
  if (p) {
    out << "  character: [" << ch << "] " << scene.meshes[static_cast<size_t>(ch)].node_name << " (" << ch_why << ")\n";
    out << "  cage: [" << cg << "] " << scene.meshes[static_cast<size_t>(cg)].node_name << " (" << cg_why << ")\n";
  } else {
    out << "  character and cage: not found by name (" << p.message << ")\n";
  }
}

}  // namespace cagelab::app
