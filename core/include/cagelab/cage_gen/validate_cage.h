#pragma once
/// The checks a generated cage must pass before it is handed out: topology (closed, 2-manifold,
/// outward, no degenerate face), no self-intersection, enclosure (every character vertex strictly
/// inside, no character triangle crossing a cage face, clearance > 0), size (within ±25% of the
/// target) and, from 150 vertices up, tightness (mean distance from the cage's vertices to the
/// character at most 6% of its diagonal).
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../cage_check.h"
#include "../coords/parallel_blocks.h"
#include "../mesh.h"
#include "../status.h"
#include "predicates.h"
#include "triangle_bvh.h"

namespace cagelab {

/// What check_generated_cage measured.
struct CageValidity {
  CageReport topology;
  long self_intersections = 0;  ///< pairs of cage faces that meet beyond their shared corners
  long outside = 0;             ///< character vertices not strictly inside
  long crossings = 0;           ///< pairs (character triangle, cage face) that meet
  double clearance = 0;         ///< smallest distance from a character vertex to the cage
  double mean_distance = 0;     ///< mean distance from the cage's vertices to the character
  double diagonal = 0;          ///< the character's bounding box diagonal
};

/// The tightness bound: at `kTightTarget` vertices and above, the mean distance from the cage's
/// vertices to the character is at most kTightRatio of its diagonal.
constexpr double kTightRatio = 0.06;
constexpr long kTightTarget = 150;

/// Checks `cage` (C #C×3, CF #CF×3) against `character` (V #V×3, F #F×3) for a target of `target`
/// vertices (0: no size check). Fails with one line naming the first unmet requirement and what to
/// change; the measurements go to `out` either way.
inline Status check_generated_cage(const Mesh& character, const Mesh& cage, long target, CageValidity& out,
                                   int threads = 0) {
  using namespace cage_gen;
  out = CageValidity();
  out.diagonal = bbox_diagonal(character.V);
  out.topology = check_cage(cage);
  const CageReport& r = out.topology;
  if (cage.V.rows() == 0 || cage.F.rows() == 0) return Status::error("generated cage is empty");
  if (!r.closed) return Status::error("generated cage is not closed: try a finer --resolution");
  if (!r.manifold) return Status::error("generated cage is not 2-manifold: try a finer --resolution");
  if (!r.consistently_oriented || r.orientation != CageOrientation::Outward)
    return Status::error("generated cage is not oriented outward: try a finer --resolution");
  if (r.degenerate_faces > 0)
    return Status::error("generated cage has " + std::to_string(r.degenerate_faces) +
                         " degenerate faces: try more --vertices");
  const int nt = resolve_thread_count(threads);

  // Self-intersection: each face against the faces whose boxes meet it.
  std::vector<Eigen::Vector3d> C(static_cast<size_t>(cage.V.rows()));
  for (long v = 0; v < cage.V.rows(); ++v) C[static_cast<size_t>(v)] = cage.V.row(v).transpose();
  const TriangleBvh cage_bvh(cage.V, cage.F);
  {
    std::atomic<long> pairs{0};
    parallel_blocks(cage.F.rows(), 16, nt, no_progress(), [&](long f0, long f1, int) {
      long local = 0;
      for (long f = f0; f < f1; ++f) {
        const Eigen::Vector3i a = cage.F.row(f).transpose();
        const Eigen::Vector3d A[3] = {C[static_cast<size_t>(a(0))], C[static_cast<size_t>(a(1))],
                                      C[static_cast<size_t>(a(2))]};
        cage_bvh.near_triangle(A[0], A[1], A[2], 0.0, [&](int g) {
          if (g <= f) return true;
          const Eigen::Vector3i b = cage.F.row(g).transpose();
          const Eigen::Vector3d B[3] = {C[static_cast<size_t>(b(0))], C[static_cast<size_t>(b(1))],
                                        C[static_cast<size_t>(b(2))]};
          if (faces_meet(a, A, b, B)) ++local;
          return true;
        });
      }
      pairs += local;
    });
    out.self_intersections = pairs.load();
  }
  if (out.self_intersections > 0)
    return Status::error("generated cage intersects itself (" + std::to_string(out.self_intersections) +
                         " pairs of faces): try a finer --resolution");

  // Enclosure.
  out.outside = count_outside(character.V, cage, nullptr, nt);
  const TriangleBvh char_bvh(character.V, character.F);
  {
    std::atomic<long> hits{0};
    parallel_blocks(cage.F.rows(), 4, nt, no_progress(), [&](long f0, long f1, int) {
      long local = 0;
      for (long f = f0; f < f1; ++f) {
        const Eigen::Vector3d A[3] = {C[static_cast<size_t>(cage.F(f, 0))], C[static_cast<size_t>(cage.F(f, 1))],
                                      C[static_cast<size_t>(cage.F(f, 2))]};
        const double* pa[3] = {A[0].data(), A[1].data(), A[2].data()};
        char_bvh.near_triangle(A[0], A[1], A[2], 0.0, [&](int g) {
          Eigen::Vector3d B[3];
          for (int k = 0; k < 3; ++k) B[k] = character.V.row(character.F(g, k)).transpose();
          const double* pb[3] = {B[0].data(), B[1].data(), B[2].data()};
          if (triangles_intersect(pa, pb)) ++local;
          return true;
        });
      }
      hits += local;
    });
    out.crossings = hits.load();
  }
  {
    std::vector<double> best(static_cast<size_t>(nt), std::numeric_limits<double>::infinity());
    parallel_blocks(character.V.rows(), 1024, nt, no_progress(), [&](long v0, long v1, int w) {
      for (long v = v0; v < v1; ++v)
        best[static_cast<size_t>(w)] =
            std::min(best[static_cast<size_t>(w)],
                     cage_bvh.distance2(character.V.row(v).transpose(), best[static_cast<size_t>(w)]));
    });
    out.clearance = std::sqrt(*std::min_element(best.begin(), best.end()));
  }
  {
    double sum = 0;
    for (long v = 0; v < cage.V.rows(); ++v) sum += std::sqrt(char_bvh.distance2(cage.V.row(v).transpose()));
    out.mean_distance = sum / static_cast<double>(std::max<Eigen::Index>(1, cage.V.rows()));
  }
  if (out.outside > 0)
    return Status::error(std::to_string(out.outside) +
                         " character vertices lie outside the generated cage: "
                         "try a finer --resolution");
  if (out.crossings > 0)
    return Status::error("character triangles cross the generated cage (" + std::to_string(out.crossings) +
                         " pairs): try a finer --resolution");
  if (!(out.clearance > 0)) return Status::error("generated cage touches the character: try a larger --offset");
  if (target > 0) {
    const long n = cage.V.rows();
    if (4 * n > 5 * target)
      return Status::error("generated cage has " + std::to_string(n) + " vertices, more than 25% above the target " +
                           std::to_string(target) + ": try more --vertices or a finer --resolution");
    if (4 * n < 3 * target)
      return Status::error("generated cage has " + std::to_string(n) + " vertices, more than 25% below the target " +
                           std::to_string(target) + ": try a finer --resolution");
    if (target >= kTightTarget && out.mean_distance > kTightRatio * out.diagonal) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * out.mean_distance / out.diagonal);
      return Status::error(std::string("generated cage is loose: its vertices lie ") + buf +
                           " of the diagonal from the character on average (at most 6%): try a smaller --offset or a "
                           "finer --resolution");
    }
  }
  return Status::success();
}

}  // namespace cagelab
