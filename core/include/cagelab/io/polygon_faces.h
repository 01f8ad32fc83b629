#pragma once
/// What the mesh readers (OBJ, OFF, PLY) share once a file is parsed: the faces collected polygon after
/// polygon, fan-split into triangles from each polygon's first corner, and the one function that turns
/// them and the vertices into the Mesh (checks, then `out`, untouched on failure).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "../mesh.h"
#include "../status.h"
#include "../value_limits.h"

namespace cagelab::io_detail {

/// The faces of a file in file order, as triangles; quads are kept as well (mesh.h).
struct PolygonFaces {
  std::vector<int> triangles;  ///< 3 vertex indices per triangle, zero-based
  std::vector<int> quads;      ///< 4 corners per quad, then the row of its first triangle
  long polygons = 0;           ///< polygons added
  long large = 0;              ///< of which more than four corners
  bool split = false;          ///< a polygon had more than three corners

  /// Adds one polygon of three corners or more (zero-based indices; the reader checks them, with their
  /// line, as it parses).
  template <class Corners>
  void add(const Corners& corners) {
    ++polygons;
    if (corners.size() > 3) split = true;
    if (corners.size() > 4) ++large;
    if (corners.size() == 4) {
      for (size_t k = 0; k < 4; ++k) quads.push_back(static_cast<int>(corners[k]));
      quads.push_back(static_cast<int>(triangles.size() / 3));
    }
    for (size_t k = 1; k + 1 < corners.size(); ++k) {
      triangles.push_back(static_cast<int>(corners[0]));
      triangles.push_back(static_cast<int>(corners[k]));
      triangles.push_back(static_cast<int>(corners[k + 1]));
    }
  }

  /// Adds the polygons of `more` after these (as if added here one by one).
  void append(const PolygonFaces& more) {
    const int rows = static_cast<int>(triangles.size() / 3);
    triangles.insert(triangles.end(), more.triangles.begin(), more.triangles.end());
    for (size_t q = 0; q < more.quads.size(); ++q) quads.push_back(more.quads[q] + (q % 5 == 4 ? rows : 0));
    polygons += more.polygons;
    large += more.large;
    split = split || more.split;
  }
};

/// The readers' common tail: the mesh of V (#V×3) and `faces`, moved into `out`. Fails, naming the
/// file and leaving `out` unchanged, when there are no vertices or no faces, when a coordinate is not
/// finite or beyond ±kMaxCoordinate (vertices numbered from 1), or when an index is out of range (the
/// readers report that one on its line already; this is the last guard).
inline Status finish_mesh(const std::string& name, Eigen::MatrixXd V, const PolygonFaces& faces, Mesh& out) {
  const long nv = static_cast<long>(V.rows());
  if (nv == 0) return Status::error(name + ": no vertices");
  if (faces.triangles.empty()) return Status::error(name + ": no faces");
  if (!V.allFinite()) return Status::error(name + ": vertex coordinate is not finite");
  int column = 0;  // finite but too large to compute with (value_limits.h)
  const long big = first_row_beyond(V, kMaxCoordinate, &column);
  if (big >= 0)
    return Status::error(
        name + ": " +
        too_large_text("vertex " + std::to_string(big + 1) + " coordinate", V(big, column), kMaxCoordinate));
  for (int i : faces.triangles)
    if (i < 0 || i >= nv) return Status::error(name + ": face index out of range");
  Mesh m;
  m.V = std::move(V);
  const long nf = static_cast<long>(faces.triangles.size() / 3);
  m.F.resize(nf, 3);
  for (long f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = faces.triangles[static_cast<size_t>(3 * f + c)];
  const long nq = static_cast<long>(faces.quads.size() / 5);
  m.Q.resize(nq, 4);
  m.QF.resize(nq);
  for (long q = 0; q < nq; ++q) {
    for (int c = 0; c < 4; ++c) m.Q(q, c) = faces.quads[static_cast<size_t>(5 * q + c)];
    m.QF(q) = faces.quads[static_cast<size_t>(5 * q + 4)];
  }
  m.triangulated = faces.split;
  m.polygon_count = faces.polygons;
  m.large_polygons = faces.large;
  out = std::move(m);
  return Status::success();
}

}  // namespace cagelab::io_detail
