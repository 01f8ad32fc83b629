#pragma once
/// Closest points on segments and triangles, with the barycentric coordinates of the closest point.
#include <Eigen/Core>
#include <algorithm>

namespace cagelab {

/// Closest point to p on segment [a, b]; t is the parameter (0 at a).
inline double closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 double& t) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

/// Squared distance from p to triangle (a, b, c) and the barycentric coordinates (u, v, w) of the
/// closest point (u + v + w = 1, all in [0, 1]). Region tests as in Ericson, "Real-Time Collision
/// Detection" §5.1.5; degenerate triangles fall back to their edges.
inline double closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& c, double bary[3]) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  const double area2 = ab.cross(ac).squaredNorm();
  const double scale = std::max(ab.squaredNorm(), ac.squaredNorm());
  if (area2 > 1e-24 * scale * scale) {
    auto set = [&](double u, double v, double w) {
      bary[0] = u, bary[1] = v, bary[2] = w;
      return (u * a + v * b + w * c - p).squaredNorm();
    };
    if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
      const double v = d1 / (d1 - d3);
      return set(1 - v, v, 0);
    }
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
      const double w = d2 / (d2 - d6);
      return set(1 - w, 0, w);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
      const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return set(0, 1 - w, w);
    }
    const double den = va + vb + vc;
    if (den > 0) {
      const double v = vb / den, w = vc / den;
      return set(1 - v - w, v, w);
    }
  }
  // Degenerate (or numerically ambiguous) triangle: the closest of its three edges.
  double t, best = closest_on_segment(p, a, b, t);
  bary[0] = 1 - t, bary[1] = t, bary[2] = 0;
  double d = closest_on_segment(p, b, c, t);
  if (d < best) best = d, bary[0] = 0, bary[1] = 1 - t, bary[2] = t;
  d = closest_on_segment(p, c, a, t);
  if (d < best) best = d, bary[0] = t, bary[1] = 0, bary[2] = 1 - t;
  return best;
}

}  // namespace cagelab
