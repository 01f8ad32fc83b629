#pragma once
/// Automatic cage generation in the family of Bounding Proxies (Calderon & Boubekeur, SIGGRAPH 2017)
/// and gptoolbox's lazy_cage:
///   1. voxelise the character's inside (generalized winding numbers, so open and non-manifold
///      characters work too) and the band of voxels closer than the offset;
///   2. close that volume morphologically at a radius chosen from the target vertex count, so that
///      gaps the cage could not represent are filled and wider ones (between the legs) stay open;
///   3. take the boundary of the closed volume as a closed 2-manifold surface;
///   4. simplify it by quadric error to the target count, rejecting every collapse that would cross
///      the character, intersect the cage, or flip a face (constrained_simplify.h);
///   5. fit: pull the vertices towards the character, keeping the clearance;
///   6. check the result (validate_cage.h) and fail with one line when a requirement is not met.
///
///   Mesh cage;
///   CageGenStats stats;
///   Status s = generate_cage(character, CageGenOptions{}, cage, &stats, progress);
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "../precompiled.h"
#include "../cage_check.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "validate_cage.h"

namespace cagelab {

/// The smallest target vertex count the generator accepts.
constexpr long kMinCageVertices = 8;

struct CageGenOptions {
  long vertices = 150;  ///< target vertex count (at least kMinCageVertices)
  /// Smallest distance from the cage to the character, as a fraction of its bounding box diagonal;
  /// negative: the default (0.5%).
  double offset = -1;
  /// Voxels along the longest side of the character's box; 0: chosen from the target count.
  int resolution = 0;
  int threads = 0;  ///< 0 = every hardware thread
};

/// What generate_cage did, stage by stage (seconds), and what it measured on the result.
struct CageGenStats {
  int resolution = 0;         ///< voxels along the longest side
  double voxel_size = 0;      ///< in world units
  double closing_radius = 0;  ///< in voxels
  double offset = 0;          ///< in world units
  long surface_vertices = 0;  ///< vertices of the voxel boundary before simplification
  double voxelise_seconds = 0, close_seconds = 0, extract_seconds = 0, simplify_seconds = 0, fit_seconds = 0,
         check_seconds = 0;
  CageValidity validity;
};

/// The default voxel resolution for a target count: finer for more vertices.
inline int default_cage_resolution(long vertices) {
  return static_cast<int>(std::clamp(std::lround(9.0 * std::sqrt(static_cast<double>(vertices))), 64L, 192L));
}

namespace cage_gen_detail {

inline Status check_input(const Mesh& character, const CageGenOptions& opt) {
  if (character.V.rows() == 0 || character.F.rows() == 0)
    return Status::error("the character is empty: nothing to cage");
  if (character.V.cols() != 3 || character.F.cols() != 3) return Status::error("the character is not a triangle mesh");
  if (!character.V.allFinite()) return Status::error("the character has non-finite (NaN or infinite) coordinates");
  for (Eigen::Index f = 0; f < character.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (character.F(f, k) < 0 || character.F(f, k) >= character.V.rows())
        return Status::error("the character's face " + std::to_string(f) + " has a vertex index out of range");
  if (opt.vertices < kMinCageVertices)
    return Status::error("a cage needs at least " + std::to_string(kMinCageVertices) + " vertices (asked for " +
                         std::to_string(opt.vertices) + "): use more --vertices");
  if (opt.resolution != 0 && (opt.resolution < 16 || opt.resolution > 1024))
    return Status::error("the voxel resolution must lie in [16, 1024] (got " + std::to_string(opt.resolution) + ")");
  if (opt.offset >= 0.25) return Status::error("the offset must be below 0.25 of the diagonal");
  if (bbox_diagonal(character.V) <= 0) return Status::error("the character has no extent: all its vertices coincide");
  return Status::success();
}

/// Area of the triangles of (V, F).
inline double surface_area(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double a = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d u = V.row(F(f, 1)) - V.row(F(f, 0)), w = V.row(F(f, 2)) - V.row(F(f, 0));
    a += 0.5 * u.cross(w).norm();
  }
  return a;
}

}  // namespace cage_gen_detail

namespace cage_gen_detail {

/// One run of the pipeline at voxel resolution `res` (input already checked).
CAGELAB_INLINE Status generate_cage_at(const Mesh& character, const CageGenOptions& opt, int res, Mesh& cage,
                                       CageGenStats* stats, const Progress& progress);

}  // namespace cage_gen_detail

/// Generates a cage of about `opt.vertices` vertices around `character` (V #V×3, F #F×3): closed,
/// 2-manifold, outward, without self-intersection, enclosing every character vertex strictly with
/// clearance, as check_generated_cage verifies. With the default resolution, a run that fails a
/// requirement is tried once more on a grid 1.5 times finer (the progress then starts over). On
/// failure `cage` is left untouched and the message says which requirement failed and what to
/// change; "cancelled" when `progress` cancelled.
CAGELAB_INLINE Status generate_cage(const Mesh& character, const CageGenOptions& opt, Mesh& cage,
                                    CageGenStats* stats = nullptr, const Progress& progress = no_progress());

}  // namespace cagelab

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h), with the kernels they call.
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_GENERATE_CAGE)
#include "constrained_simplify.h"
#include "voxel_solid.h"

namespace cagelab {

CAGELAB_INLINE Status cage_gen_detail::generate_cage_at(const Mesh& character, const CageGenOptions& opt, int res,
                                                        Mesh& cage, CageGenStats* stats, const Progress& progress) {
  using namespace cage_gen;
  using clock = std::chrono::steady_clock;
  CageGenStats st;
  Status s;
  const int threads = resolve_thread_count(opt.threads);
  const Eigen::MatrixXd& V = character.V;
  const Eigen::MatrixXi& F = character.F;
  const BoundingBox box = bounding_box(V);
  const double diag = box.diagonal();
  const double offset = (opt.offset >= 0 ? opt.offset : 0.005) * diag;
  // Closing radius: about a third of the edge length a cage of this many vertices can afford, with
  // the character's area standing in for the cage's (capped by the box's for crumpled surfaces).
  const Eigen::RowVector3d ext = box.max - box.min;
  const double box_area = 2.0 * (ext(0) * ext(1) + ext(1) * ext(2) + ext(2) * ext(0));
  const double area = std::min(cage_gen_detail::surface_area(V, F), box_area);
  const double longest = ext.maxCoeff();
  const double h = longest / res;
  const double radius = std::clamp(0.3 * std::sqrt(area / static_cast<double>(opt.vertices)) / h, 1.0, 16.0);
  const double band = offset / h + std::sqrt(3.0);  // forbidden within this many voxels of a touched one
  const double margin = 2.0;                        // start the surface this far from the forbidden voxels
  const int pad = static_cast<int>(std::ceil(band + margin + radius)) + 3;
  const VoxelGrid g = make_voxel_grid(box.min.transpose(), box.max.transpose(), res, pad);
  st.resolution = res;
  st.voxel_size = g.h;
  st.closing_radius = radius;
  st.offset = offset;
  auto cancelled = [] { return Status::error("cancelled"); };
  auto stage = [&](double from, double to) {
    return [&progress, from, to](double f) { return report(progress, from + (to - from) * f); };
  };
  if (!report(progress, 0.0)) return cancelled();

  // 1. Voxelise.
  auto t0 = clock::now();
  const std::vector<uint8_t> touched = touched_voxels(g, V, F, threads);
  const CageReport topo = check_cage(character);
  const bool open = !(topo.closed && topo.consistently_oriented);
  std::vector<uint8_t> forbidden = inside_voxels(g, touched, V, F, threads, open);
  {
    const std::vector<float> d2 = squared_distance_transform(g, touched, threads);
    const float b2 = static_cast<float>(band * band);
    for (long i = 0; i < g.size(); ++i)
      if (d2[static_cast<size_t>(i)] <= b2) forbidden[static_cast<size_t>(i)] = 1;
  }
  auto t1 = clock::now();
  st.voxelise_seconds = std::chrono::duration<double>(t1 - t0).count();
  if (!report(progress, 0.1)) return cancelled();

  // 2. Close: dilate by margin + radius, erode by radius, keep the margin.
  const std::vector<float> d2f = squared_distance_transform(g, forbidden, threads);
  std::vector<uint8_t> solid(static_cast<size_t>(g.size()), 0);
  {
    std::vector<uint8_t> outside(static_cast<size_t>(g.size()), 0);
    const float dil = static_cast<float>((margin + radius) * (margin + radius));
    for (long i = 0; i < g.size(); ++i) outside[static_cast<size_t>(i)] = d2f[static_cast<size_t>(i)] > dil ? 1 : 0;
    const std::vector<float> d2o = squared_distance_transform(g, outside, threads);
    const float ero = static_cast<float>(radius * radius), m2 = static_cast<float>(margin * margin);
    for (long i = 0; i < g.size(); ++i)
      solid[static_cast<size_t>(i)] = (d2o[static_cast<size_t>(i)] > ero || d2f[static_cast<size_t>(i)] <= m2) ? 1 : 0;
  }
  // The surface starts from blocks of 2³ voxels: a quarter of the vertices to simplify, while the
  // forbidden voxels keep the fine grid's tightness.
  constexpr int kCoarse = 2;
  std::vector<uint8_t> coarse;
  const VoxelGrid gc = coarsen(g, solid, kCoarse, coarse);
  solid.clear();
  fill_cavities(gc, coarse);
  make_boundary_manifold(gc, coarse);
  auto t2 = clock::now();
  st.close_seconds = std::chrono::duration<double>(t2 - t1).count();
  if (!report(progress, 0.2)) return cancelled();

  // 3. Boundary surface.
  std::vector<Eigen::Vector3d> P;
  std::vector<std::array<int, 3>> T;
  boundary_surface(gc, coarse, P, T);
  for (auto& p : P) p *= kCoarse;
  st.surface_vertices = static_cast<long>(P.size());
  ForbiddenVoxels fv;
  fv.grid = g;
  fv.representatives = component_representatives(g, forbidden);
  fv.mask = std::move(forbidden);
  auto t3 = clock::now();
  st.extract_seconds = std::chrono::duration<double>(t3 - t2).count();

  // 4. Simplify.
  ConstrainedSimplifier simplifier(fv, std::move(P), T);
  if (!simplifier.simplify(opt.vertices, stage(0.2, 0.85))) return cancelled();
  auto t4 = clock::now();
  st.simplify_seconds = std::chrono::duration<double>(t4 - t3).count();
  if (4 * simplifier.vertex_count() > 5 * opt.vertices) {
    if (stats) *stats = st;
    return Status::error("cannot simplify the cage below " + std::to_string(simplifier.vertex_count()) +
                         " vertices without crossing the character (target " + std::to_string(opt.vertices) +
                         "): use more --vertices or a finer --resolution");
  }

  // 5. Fit.
  if (!simplifier.fit(d2f, std::sqrt(3.0) / 2.0 + 0.35, 4, stage(0.85, 0.95))) return cancelled();
  auto t5 = clock::now();
  st.fit_seconds = std::chrono::duration<double>(t5 - t4).count();

  Mesh out;
  simplifier.result(out.V, out.F);
  for (Eigen::Index v = 0; v < out.V.rows(); ++v)
    out.V.row(v) = (g.origin + g.h * out.V.row(v).transpose()).transpose();
  out.polygon_count = out.F.rows();

  // 6. Check.
  s = check_generated_cage(character, out, opt.vertices, st.validity, threads);
  st.check_seconds = std::chrono::duration<double>(clock::now() - t5).count();
  if (stats) *stats = st;
  if (!s) return s;
  if (!report(progress, 1.0)) return cancelled();
  cage = std::move(out);
  return s;
}

CAGELAB_INLINE Status generate_cage(const Mesh& character, const CageGenOptions& opt, Mesh& cage, CageGenStats* stats,
                                    const Progress& progress) {
  Status s = cage_gen_detail::check_input(character, opt);
  if (!s) return s;
  const int res = opt.resolution > 0 ? opt.resolution : default_cage_resolution(opt.vertices);
  s = cage_gen_detail::generate_cage_at(character, opt, res, cage, stats, progress);
  if (s || opt.resolution > 0 || s.message == "cancelled") return s;
  const Status retry = cage_gen_detail::generate_cage_at(character, opt, res * 3 / 2, cage, stats, progress);
  return retry || retry.message == "cancelled" ? retry : s;
}

}  // namespace cagelab

#endif  // CAGELAB_COMPILE_GENERATE_CAGE
