#pragma once
/// A triangle mesh as libigl stores it: V (#V×3 double) vertex positions, F (#F×3 int) triangles,
/// zero-based, counter-clockwise seen from outside.
#include <Eigen/Core>
#include <limits>
#include <string>

namespace cagelab {

struct Mesh {
  Eigen::MatrixXd V;  ///< #V×3 positions
  Eigen::MatrixXi F;  ///< #F×3 triangle vertex indices
  /// True when the file held polygons with more than three corners that were split into triangles
  /// at load (fan split from each polygon's first corner, in file order).
  bool triangulated = false;
  /// Number of polygons in the file before splitting (== F.rows() when nothing was split).
  long polygon_count = 0;

  long vertex_count() const { return static_cast<long>(V.rows()); }
  long face_count() const { return static_cast<long>(F.rows()); }
  bool empty() const { return V.rows() == 0 || F.rows() == 0; }
};

/// Axis-aligned bounding box of point sets (#V×3 each), by its corners. Empty (min above max) until
/// it holds a point.
struct BoundingBox {
  Eigen::RowVector3d min = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d max = Eigen::RowVector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(min.array() <= max.array()).all(); }
  /// Grows the box to hold the rows of P (#P×3); an empty P changes nothing.
  void extend(const Eigen::MatrixXd& P) {
    if (P.rows() == 0) return;
    min = min.cwiseMin(P.colwise().minCoeff());
    max = max.cwiseMax(P.colwise().maxCoeff());
  }
  Eigen::RowVector3d centre() const { return 0.5 * (min + max); }
  /// Length of the diagonal; 0 when empty.
  double diagonal() const { return empty() ? 0.0 : (max - min).norm(); }
};

/// The bounding box of V (#V×3).
inline BoundingBox bounding_box(const Eigen::MatrixXd& V) {
  BoundingBox b;
  b.extend(V);
  return b;
}

/// The bounding box of A and B together (#A×3, #B×3), e.g. a character and its cage's pose.
inline BoundingBox bounding_box(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  BoundingBox b = bounding_box(A);
  b.extend(B);
  return b;
}

/// Axis-aligned bounding box diagonal length of a point set (#V×3); 0 for an empty set.
inline double bbox_diagonal(const Eigen::MatrixXd& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace cagelab
