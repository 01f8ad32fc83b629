#pragma once
/// What the Green-like kernels (green.h, triquad_green.h, somigliana.h) share around their lanes of
/// points: the loop over the character in blocks on every thread, the choice of the face through which
/// a point outside the cage (or on it) is continued, and the warning about the points outside the cage.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../closest_point.h"
#include "../progress.h"
#include "parallel_blocks.h"
#include "point_lanes.h"

namespace cagelab {

/// Calls `points(x, y, z, m, row, scratch, outside, boundary)` for every group of m ≤ kPointLanes
/// points of V (#V×3, column-major: x, y, z are the group's coordinate arrays, `row` its first row),
/// in blocks of 32 rows on `threads` threads, each with `scratch_size` doubles of scratch. The points'
/// `outside` and `boundary` counts are summed into `outside`. Returns false when `progress` cancelled.
template <class Points>
bool for_green_like_points(const Eigen::MatrixXd& V, int threads, const Progress& progress, long scratch_size,
                           long& outside, Points&& points) {
  const long nv = V.rows();
  const int nthreads = resolve_thread_count(threads);
  std::vector<std::vector<double>> scratch(static_cast<size_t>(nthreads));
  std::atomic<long> out_total{0};
  const double* X = V.data();
  const bool done = parallel_blocks(
      nv, 32, nthreads, progress,
      [&](long b, long e, int t) {
        auto& buf = scratch[static_cast<size_t>(t)];
        buf.resize(static_cast<size_t>(scratch_size));
        long out_here = 0, bnd_here = 0;
        for (long v = b; v < e; v += kPointLanes)
          points(X + v, X + nv + v, X + 2 * nv + v, std::min<long>(kPointLanes, e - v), v, buf.data(), out_here,
                 bnd_here);
        out_total += out_here;
      },
      kBlocksPerClaim);
  outside = out_total.load();
  return done;
}

/// The face through which a point outside the cage, or on it, is continued (the exterior extension of
/// Green coordinates): one whose outward prism holds the point (the face that sees it), else the
/// nearest; among those of the same kind, the nearest.
struct ExtensionFace {
  long face = -1;  ///< -1 until a face is considered
  double dist = std::numeric_limits<double>::infinity();
  bool prism = false;

  void consider(long f, bool in_prism, double d) {
    if ((in_prism && !prism) || (in_prism == prism && d < dist)) face = f, dist = d, prism = in_prism;
  }

  /// Considers the triangle f with corners a, b, c (outward, unit normal n) for the point x, with the
  /// prism's floor 1e-12 · scale below the face. Triangles without area are passed over.
  void consider_triangle(long f, const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& n, double scale) {
    const Eigen::Vector3d N = (b - a).cross(c - a);
    if (!(N.squaredNorm() > 0)) return;
    const double h = n.dot(x - a);  // ≥ 0 outside the face
    const Eigen::Vector3d foot = x - h * n;
    const bool in = N.dot((b - foot).cross(c - foot)) >= 0 && N.dot((c - foot).cross(a - foot)) >= 0 &&
                    N.dot((a - foot).cross(b - foot)) >= 0;
    const bool in_prism = in && h >= -1e-12 * scale;
    double bary[3];
    consider(f, in_prism, in_prism ? std::abs(h) : std::sqrt(closest_point_on_triangle(x, a, b, c, bary)));
  }
};

/// "12 of 3000 character vertices lie outside the cage; their <what>".
inline std::string outside_warning(long outside, long total, const std::string& what) {
  return std::to_string(outside) + " of " + std::to_string(total) + " character vertices lie outside the cage; their " +
         what;
}

}  // namespace cagelab
