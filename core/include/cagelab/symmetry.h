#pragma once
/// Mirror symmetry of a character and its cage: the plane a shape is symmetric about, each cage
/// vertex's mirror partner, and a pose mirrored left ↔ right.
///
///   SymmetryReport r;
///   Status s = detect_mirror_plane(character.V, r);          // fails: "not symmetric (...)"
///   std::vector<int> partner;
///   s = mirror_partners(cage.V, r.plane, 0.025, partner);     // fails naming a vertex without one
///   Eigen::MatrixXd mirrored = mirror_pose(pose, r.plane, partner);
///
/// Detection tries the planes normal to the coordinate axes and to the principal axes, through the
/// bounding-box centre and through the centroid, and keeps the one whose reflection of a sample of
/// the points lands nearest to the points (mean distance to the nearest point, as a fraction of the
/// bounding-box diagonal). A character is symmetric when that mean is at most `mean_tolerance` and
/// the largest at most `max_tolerance`: a surface sampled differently on its two sides still is
/// (its mirrored vertices land between vertices), a character posed or sculpted asymmetrically is not.
/// Of planes that fit equally well (a box), the one normal to x (left ↔ right for a character facing
/// +z) comes first, then z, then y.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "status.h"

namespace cagelab {

/// The plane of points x with normal · x = offset (normal of unit length).
struct MirrorPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double offset = 0.0;

  Eigen::RowVector3d reflect(const Eigen::RowVector3d& p) const {
    return p - 2.0 * (p.dot(normal.transpose()) - offset) * normal.transpose();
  }
  /// The linear part of the reflection (I − 2 n nᵀ).
  Eigen::Matrix3d reflection() const { return Eigen::Matrix3d::Identity() - 2.0 * normal * normal.transpose(); }
};

struct SymmetryOptions {
  double mean_tolerance = 0.005;  ///< largest mean mirror distance accepted (fraction of the diagonal)
  double max_tolerance = 0.02;    ///< largest single mirror distance accepted (fraction of the diagonal)
  long sample = 4000;             ///< points reflected per candidate plane (evenly spread over the rows)
};

struct SymmetryReport {
  MirrorPlane plane;
  double mean_error = 0.0;  ///< mean distance of a reflected point to the nearest point, / diagonal
  double max_error = 0.0;   ///< largest such distance, / diagonal
};

/// The plane `V` (#V×3) is most nearly symmetric about, into `out`. Fails (with the best plane's
/// figures in the message, `out` untouched) when no plane is within the options' tolerances, and on
/// fewer than two points or non-finite coordinates.
Status detect_mirror_plane(const Eigen::MatrixXd& V, SymmetryReport& out, const SymmetryOptions& options = {});

/// Each row's mirror partner under `plane` (the row itself for a point on the plane), into
/// `partner`. Fails naming the first row whose reflection has no point within tolerance × the
/// bounding-box diagonal, or two rows that would share a partner; `partner` is then untouched.
Status mirror_partners(const Eigen::MatrixXd& V, const MirrorPlane& plane, double tolerance, std::vector<int>& partner);

/// The pose mirrored left ↔ right: row i becomes the reflection of row partner[i].
Eigen::MatrixXd mirror_pose(const Eigen::MatrixXd& P, const MirrorPlane& plane, const std::vector<int>& partner);

/// The plane's name for messages: "x = 0.12" for an axis plane, else "n·p = d".
std::string plane_text(const MirrorPlane& plane);

// --- implementation ---

namespace symmetry_detail {

/// Nearest-point queries within a fixed radius on a uniform grid of cells of that size.
class PointGrid {
 public:
  PointGrid(const Eigen::MatrixXd& V, double cell) : V_(V), cell_(std::max(cell, 1e-300)) {
    lo_ = V.colwise().minCoeff().transpose();
    for (long i = 0; i < V.rows(); ++i) cells_[key(cell_of(V.row(i)))].push_back(static_cast<int>(i));
  }
  /// The nearest point within one cell size of p and its distance; (-1, cell size) when there is none.
  std::pair<int, double> nearest(const Eigen::RowVector3d& p) const {
    const std::array<long, 3> c = cell_of(p);
    int best = -1;
    double best_d2 = cell_ * cell_;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const double d2 = (V_.row(i) - p).squaredNorm();
            if (d2 <= best_d2) best_d2 = d2, best = i;
          }
        }
    return {best, std::sqrt(best_d2)};
  }

 private:
  std::array<long, 3> cell_of(const Eigen::RowVector3d& p) const {
    std::array<long, 3> c{};
    for (int k = 0; k < 3; ++k) c[static_cast<size_t>(k)] = static_cast<long>(std::floor((p[k] - lo_[k]) / cell_));
    return c;
  }
  static long long key(const std::array<long, 3>& c) {
    return ((static_cast<long long>(c[0]) & 0x1fffff) << 42) | ((static_cast<long long>(c[1]) & 0x1fffff) << 21) |
           (static_cast<long long>(c[2]) & 0x1fffff);
  }
  const Eigen::MatrixXd& V_;
  double cell_;
  Eigen::Vector3d lo_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

inline double diagonal(const Eigen::MatrixXd& V) {
  return V.rows() == 0 ? 0.0 : (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace symmetry_detail

inline Status detect_mirror_plane(const Eigen::MatrixXd& V, SymmetryReport& out, const SymmetryOptions& options) {
  if (V.rows() < 2 || V.cols() != 3) return Status::error("symmetry: need at least two points");
  if (!V.allFinite()) return Status::error("symmetry: the points are not finite");
  const double diag = symmetry_detail::diagonal(V);
  if (!(diag > 0.0)) return Status::error("symmetry: the points all coincide");
  // Distances beyond the largest accepted one count as that one (the grid looks no further).
  const double reach = std::max(options.max_tolerance, options.mean_tolerance) * diag;
  const symmetry_detail::PointGrid grid(V, reach);

  const Eigen::RowVector3d centroid = V.colwise().mean();
  const Eigen::RowVector3d centre = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  std::vector<Eigen::Vector3d> normals = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
  const Eigen::MatrixXd X = V.rowwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(X.transpose() * X);
  if (pca.info() == Eigen::Success)
    for (int k = 2; k >= 0; --k) normals.push_back(pca.eigenvectors().col(k).normalized());

  const long n = V.rows(), m = std::min(n, std::max(1L, options.sample));
  SymmetryReport best;
  best.mean_error = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& normal : normals)
    for (const Eigen::RowVector3d& through : {centre, centroid}) {
      MirrorPlane plane{normal, through.dot(normal.transpose())};
      double sum = 0.0, worst = 0.0;
      for (long k = 0; k < m; ++k) {
        const long i = k * n / m;
        const double d = grid.nearest(plane.reflect(V.row(i))).second;
        sum += d;
        worst = std::max(worst, d);
      }
      const double mean = sum / static_cast<double>(m) / diag;
      // Strictly better by a margin, so that equal fits keep the earlier (x, z, y) plane.
      if (mean < best.mean_error - 1e-9) {
        best.plane = plane;
        best.mean_error = mean;
        best.max_error = worst / diag;
      }
    }
  if (best.mean_error > options.mean_tolerance || best.max_error > options.max_tolerance) {
    char figures[200];
    std::snprintf(figures, sizeof figures,
                  "not symmetric: about the best plane (%s) mirrored points land %.2g%% of the diagonal from the "
                  "shape on average, %.2g%% at most (accepted: %.2g%% and %.2g%%)",
                  plane_text(best.plane).c_str(), 100.0 * best.mean_error, 100.0 * best.max_error,
                  100.0 * options.mean_tolerance, 100.0 * options.max_tolerance);
    return Status::error(figures);
  }
  out = best;
  return Status::success();
}

inline Status mirror_partners(const Eigen::MatrixXd& V, const MirrorPlane& plane, double tolerance,
                              std::vector<int>& partner) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("symmetry: no points");
  if (!V.allFinite()) return Status::error("symmetry: the points are not finite");
  const double reach = std::max(tolerance, 1e-12) * std::max(symmetry_detail::diagonal(V), 1e-300);
  const symmetry_detail::PointGrid grid(V, reach);
  std::vector<int> p(static_cast<size_t>(V.rows()), -1);
  for (long i = 0; i < V.rows(); ++i) {
    const int j = grid.nearest(plane.reflect(V.row(i))).first;
    if (j < 0) {
      char text[160];
      std::snprintf(text, sizeof text, "vertex %ld has no mirror partner about %s within %.2g%% of the diagonal", i,
                    plane_text(plane).c_str(), 100.0 * tolerance);
      return Status::error(text);
    }
    p[static_cast<size_t>(i)] = j;
  }
  for (long i = 0; i < V.rows(); ++i)
    if (p[static_cast<size_t>(p[static_cast<size_t>(i)])] != i)
      return Status::error("vertices " + std::to_string(i) + " and " +
                           std::to_string(p[static_cast<size_t>(p[static_cast<size_t>(i)])]) +
                           " have the same mirror partner " + std::to_string(p[static_cast<size_t>(i)]));
  partner = std::move(p);
  return Status::success();
}

inline Eigen::MatrixXd mirror_pose(const Eigen::MatrixXd& P, const MirrorPlane& plane,
                                   const std::vector<int>& partner) {
  Eigen::MatrixXd out(P.rows(), P.cols());
  for (long i = 0; i < P.rows(); ++i) out.row(i) = plane.reflect(P.row(partner[static_cast<size_t>(i)]));
  return out;
}

inline std::string plane_text(const MirrorPlane& plane) {
  char text[96];
  static const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(plane.normal[k]) - 1.0) < 1e-12) {
      std::snprintf(text, sizeof text, "%s = %.4g", names[k], plane.offset * plane.normal[k]);
      return text;
    }
  std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)·p = %.4g", plane.normal[0], plane.normal[1], plane.normal[2],
                plane.offset);
  return text;
}

}  // namespace cagelab
