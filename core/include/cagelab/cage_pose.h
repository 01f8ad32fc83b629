#pragma once
/// Whether a mesh read as a cage pose fits a cage. A pose is its vertex positions: only the vertex
/// count must match. Files of the same cage written by other tools often list the same polygons in
/// another order, or start a polygon at another corner; that is the same cage. Polygons that really
/// differ (other corners, or the other orientation) get a warning, since the pose is then applied to
/// the cage's own faces.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "cagelab/mesh.h"
#include "cagelab/status.h"

namespace cagelab {

/// True when a and b hold the same polygons (triangles and quads, as polygon_faces lists them), in
/// any order and each starting at any corner, with the same orientation.
inline bool same_polygons(const Mesh& a, const Mesh& b);

/// Ok when `pose` (read from `path`) has as many vertices as `cage`; a warning when their polygons
/// differ beyond order and starting corner (see same_polygons); an error naming `path` otherwise.
inline Status check_cage_pose(const std::string& path, const Mesh& pose, const Mesh& cage);

// --- implementation ---

namespace detail {

/// Each polygon as its corners rotated to start at the smallest index (orientation kept; a triangle's
/// fourth slot is -1), sorted.
inline std::vector<std::array<int, 4>> canonical_polygons(const Mesh& m) {
  std::vector<std::array<int, 4>> out;
  for (const PolygonFace& p : polygon_faces(m)) {
    const int first = static_cast<int>(std::min_element(p.v, p.v + p.corners) - p.v);
    std::array<int, 4> c = {-1, -1, -1, -1};
    for (int k = 0; k < p.corners; ++k) c[static_cast<size_t>(k)] = p.v[(first + k) % p.corners];
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace detail

inline bool same_polygons(const Mesh& a, const Mesh& b) {
  if (a.F.rows() != b.F.rows() || a.Q.rows() != b.Q.rows()) return false;
  if (a.F == b.F && a.Q == b.Q) return true;  // the common case, without sorting
  return detail::canonical_polygons(a) == detail::canonical_polygons(b);
}

inline Status check_cage_pose(const std::string& path, const Mesh& pose, const Mesh& cage) {
  if (pose.vertex_count() != cage.vertex_count())
    return Status::error(path + ": the pose has " + std::to_string(pose.vertex_count()) +
                         " vertices but the cage has " + std::to_string(cage.vertex_count()));
  Status s;
  if (!same_polygons(pose, cage))
    s.warnings.push_back(path +
                         ": the pose's polygons differ from the cage's; its vertex positions are used on the "
                         "cage's polygons");
  return s;
}

}  // namespace cagelab
