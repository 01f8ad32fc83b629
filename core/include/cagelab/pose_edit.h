#pragma once
/// Edits of a cage pose as the posing tools make them: an affine map about a pivot, a soft
/// selection's falloff, and an edit mirrored to the other side of a symmetry plane (symmetry.h).
///
///   PoseMap map = PoseMap::rotation(R, pivot);                  // or ::translation(d), ::scaling(...)
///   Eigen::VectorXd w = falloff_weights(P, selected, radius);   // 1 on the selection, 0 beyond radius
///   P = apply_weighted(P, w, map);                              // p + w (map(p) − p)
///   P = apply_mirrored(P, w, map, plane, partner);              // the edit and its mirror image
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "symmetry.h"

namespace cagelab {

/// p ↦ pivot + M (p − pivot) + shift.
struct PoseMap {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::RowVector3d pivot = Eigen::RowVector3d::Zero();
  Eigen::RowVector3d shift = Eigen::RowVector3d::Zero();

  static PoseMap translation(const Eigen::RowVector3d& d) {
    PoseMap m;
    m.shift = d;
    return m;
  }
  /// A rotation, scaling or any linear map M about `pivot`.
  static PoseMap about(const Eigen::Matrix3d& M, const Eigen::RowVector3d& pivot) {
    PoseMap m;
    m.M = M;
    m.pivot = pivot;
    return m;
  }
  Eigen::RowVector3d operator()(const Eigen::RowVector3d& p) const {
    return pivot + (p - pivot) * M.transpose() + shift;
  }
  /// The same map seen in the mirror: S M S about the reflected pivot, the shift reflected.
  PoseMap mirrored(const MirrorPlane& plane) const {
    const Eigen::Matrix3d S = plane.reflection();
    PoseMap m;
    m.M = S * M * S;
    m.pivot = plane.reflect(pivot);
    m.shift = shift * S;
    return m;
  }
};

/// Every row of P (#P×3) through the map.
inline Eigen::MatrixXd apply_map(const Eigen::MatrixXd& P, const PoseMap& map) {
  return (((P.rowwise() - map.pivot) * map.M.transpose()).rowwise() + map.pivot).rowwise() + map.shift;
}

/// Soft selection: per row of P, 1 for the selected rows, (1 − (d/r)²)² for a row at distance d < r
/// from the nearest selected row, 0 beyond (and everywhere but the selection when r ≤ 0).
inline Eigen::VectorXd falloff_weights(const Eigen::MatrixXd& P, const std::vector<int>& selected, double radius) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(P.rows());
  for (int i : selected)
    if (i >= 0 && i < P.rows()) w[i] = 1.0;
  if (!(radius > 0.0) || selected.empty()) return w;
  for (long i = 0; i < P.rows(); ++i) {
    if (w[i] == 1.0) continue;
    double d2 = std::numeric_limits<double>::infinity();
    for (int j : selected)
      if (j >= 0 && j < P.rows()) d2 = std::min(d2, (P.row(i) - P.row(j)).squaredNorm());
    const double t = d2 / (radius * radius);
    if (t < 1.0) w[i] = (1.0 - t) * (1.0 - t);
  }
  return w;
}

/// Each row moved by its weight's share of the map: p + w (map(p) − p).
inline Eigen::MatrixXd apply_weighted(const Eigen::MatrixXd& P, const Eigen::VectorXd& w, const PoseMap& map) {
  return P + w.asDiagonal() * (apply_map(P, map) - P);
}

/// The edit and its mirror image: rows with a weight take their share of the map; rows without one
/// whose partner has one take the partner's share of the mirrored map. `partner` from mirror_partners.
inline Eigen::MatrixXd apply_mirrored(const Eigen::MatrixXd& P, const Eigen::VectorXd& w, const PoseMap& map,
                                      const MirrorPlane& plane, const std::vector<int>& partner) {
  Eigen::VectorXd wm(P.rows());
  for (long i = 0; i < P.rows(); ++i) wm[i] = w[i] == 0.0 ? w[partner[static_cast<size_t>(i)]] : 0.0;
  const Eigen::MatrixXd own = apply_weighted(P, w, map);
  const Eigen::MatrixXd mirrored = apply_weighted(P, wm, map.mirrored(plane));
  Eigen::MatrixXd out = own;
  for (long i = 0; i < P.rows(); ++i)
    if (wm[i] > 0.0) out.row(i) = mirrored.row(i);
  return out;
}

}  // namespace cagelab
