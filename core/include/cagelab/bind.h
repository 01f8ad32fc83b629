#pragma once
/// bind(): the coordinates of a character in a cage, of any type in the table of coordinate types
/// (coord_types.h), each computed by its kernel in coords/.
///
///   Binding b;
///   BindOptions options;                                  // threads, the types' parameters
///   Status s = bind(character, cage, CoordKind::Harmonic, b, progress, options);
#include <string>

#include "precompiled.h"
#include "binding.h"
#include "coord_types.h"
#include "mesh.h"
#include "progress.h"
#include "status.h"

namespace cagelab {

struct HarmonicGrid;  // coords/harmonic.h

/// The fields of a type solved on a grid (coord_types.h: on_grid; harmonic, bounded biharmonic, local
/// barycentric) for `cage`, with the type's parameters, into `out` (interpolate them at any points with
/// harmonic_interpolate). Fails like the type's kernel, or for a type that is not on a grid.
CAGELAB_INLINE Status solve_coordinate_grid(CoordKind kind, const Mesh& cage, const CoordParams& params,
                                            HarmonicGrid& out, const Progress& progress = {}, int threads = 0);

namespace binding_detail {

/// The kernel of each type: W (#V×#C) and, for types with face terms, Psi (#V×#CF).
CAGELAB_INLINE Status compute_coordinates(CoordKind kind, const Mesh& character, const Mesh& cage,
                                          const BindOptions& options, Eigen::MatrixXd& W, Eigen::MatrixXd& Psi,
                                          const Progress& progress);

}  // namespace binding_detail

namespace binding_detail {

inline Status check_bind_input(const Mesh& character, const Mesh& cage) {
  if (character.V.rows() == 0 || character.V.cols() != 3) return Status::error("bind: the character has no vertices");
  if (cage.V.rows() == 0 || cage.V.cols() != 3 || cage.F.rows() == 0 || cage.F.cols() != 3)
    return Status::error("bind: the cage has no triangles");
  if (!character.V.allFinite()) return Status::error("bind: the character has non-finite coordinates");
  if (!cage.V.allFinite()) return Status::error("bind: the cage has non-finite coordinates");
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (cage.F(f, k) < 0 || cage.F(f, k) >= cage.V.rows())
        return Status::error("bind: cage face " + std::to_string(f) + " uses vertex " + std::to_string(cage.F(f, k)) +
                             " (the cage has " + std::to_string(cage.V.rows()) + ")");
  if (!(bbox_diagonal(cage.V) > 0)) return Status::error("bind: the cage is a single point");
  const std::string quads = quad_layout_error(cage);
  if (!quads.empty()) return Status::error("bind: the cage's " + quads);
  return Status::success();
}

/// Signed volume enclosed by a triangle mesh (positive when its faces point outward).
inline double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double v = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

}  // namespace binding_detail

/// Computes the coordinates of every character vertex (#V) of type `kind` (any entry of coord_types())
/// with respect to the closed triangle cage (#C vertices, #CF faces) on `options.threads` threads, with
/// the type's parameters from `options.params`. Fails (leaving `out` untouched) on an empty or
/// non-finite input, a parameter out of range, or when cancelled through `progress`. Warnings (an open
/// cage, vertices outside it) come back in the Status.
CAGELAB_INLINE Status bind(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out,
                           const Progress& progress = {}, const BindOptions& options = {});

}  // namespace cagelab

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h), with the kernels they call.
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_BIND)
#include "coords/bounded_biharmonic.h"
#include "coords/green.h"
#include "coords/harmonic.h"
#include "coords/local_barycentric.h"
#include "coords/max_entropy.h"
#include "coords/max_likelihood.h"
#include "coords/mean_value.h"
#include "coords/quad_mean_value.h"
#include "coords/somigliana.h"
#include "coords/triquad_green.h"

namespace cagelab {

CAGELAB_INLINE Status solve_coordinate_grid(CoordKind kind, const Mesh& cage, const CoordParams& params,
                                            HarmonicGrid& out, const Progress& progress, int threads) {
  switch (kind) {
    case CoordKind::Harmonic:
      return harmonic_grid_solve(cage, params.grid(), out, progress, threads);
    case CoordKind::BoundedBiharmonic:
      return bbw_grid_solve(cage, params.grid(), out, progress, threads);
    case CoordKind::LocalBarycentric:
      return lbc_grid_solve(cage, params.grid(),
                            static_cast<LbcWeighting>(static_cast<int>(params[CoordParamId::Weighting])), out, progress,
                            threads);
    default:
      return Status::error(std::string("bind: ") + coord_kind_label(kind) + " coordinates are not solved on a grid");
  }
}

CAGELAB_INLINE Status binding_detail::compute_coordinates(CoordKind kind, const Mesh& character, const Mesh& cage,
                                                          const BindOptions& options, Eigen::MatrixXd& W,
                                                          Eigen::MatrixXd& Psi, const Progress& progress) {
  switch (kind) {
    case CoordKind::MeanValue:
      return mean_value_coordinates(character.V, cage.V, cage.F, W, progress, options.threads);
    case CoordKind::Green:
      return green_coordinates(character.V, cage.V, cage.F, W, Psi, progress, options.threads);
    case CoordKind::Harmonic:
      return harmonic_coordinates(character.V, cage, options.params.grid(), W, progress, options.threads);
    case CoordKind::QuadMeanValue:
      return quad_mean_value_coordinates(character.V, cage, W, progress, options.threads);
    case CoordKind::TriquadGreen:
      return triquad_green_coordinates(character.V, cage, W, Psi, progress, options.threads);
    case CoordKind::Somigliana:
      return somigliana_coordinates(character.V, cage, W, Psi, progress, options.threads);
    case CoordKind::MaxEntropy:
      return maximum_entropy_coordinates(
          character.V, cage, static_cast<MaxEntropyPrior>(static_cast<int>(options.params[CoordParamId::Prior])), W,
          progress, options.threads);
    case CoordKind::MaxLikelihood:
      return maximum_likelihood_coordinates(character.V, cage, W, progress, options.threads);
    case CoordKind::BoundedBiharmonic:
    case CoordKind::LocalBarycentric: {
      HarmonicGrid solved;
      const Status s = solve_coordinate_grid(kind, cage, options.params, solved, progress, options.threads);
      if (!s) return s;
      Status t = harmonic_interpolate(solved, character.V, W);
      t.warnings.insert(t.warnings.begin(), s.warnings.begin(), s.warnings.end());
      return t;
    }
    case CoordKind::None:
      break;
  }
  return Status::error("bind: no coordinate kind chosen");
}

CAGELAB_INLINE Status bind(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out,
                           const Progress& progress, const BindOptions& options) {
  Status s = binding_detail::check_bind_input(character, cage);
  if (!s) return s;
  Binding b;
  b.kind_ = kind;
  b.cage_ = with_positions(cage, cage.V);
  b.params_ = options.params;
  const CoordType* type = find_coord_type(kind);
  if (!type) return Status::error("bind: no coordinate kind chosen");
  for (const CoordParam& p : coord_params())
    if (type->takes(p.id)) {
      const std::string bad = check_coord_param(p.id, options.params[p.id]);
      if (!bad.empty()) return Status::error("bind: " + bad);
    }
  if (type->quads && cage.large_polygons > 0)
    return Status::error("bind: the cage has " + std::to_string(cage.large_polygons) +
                         " polygons of more than four corners; " + type->label +
                         " coordinates take triangles and quads: split those polygons first");
  // Face terms integrate against the outward normals: an inward cage would negate every weight.
  if (type->face_terms && binding_detail::signed_volume(cage.V, cage.F) < 0)
    return Status::error(std::string("bind: the cage's faces point inward (negative enclosed volume); ") + type->label +
                         " coordinates need an outward-oriented cage: flip it first");
  s = binding_detail::compute_coordinates(kind, character, cage, options, b.W_, b.Psi_, progress);
  if (!s) return s;
  out = std::move(b);
  return s;
}

}  // namespace cagelab

#endif  // CAGELAB_COMPILE_BIND
