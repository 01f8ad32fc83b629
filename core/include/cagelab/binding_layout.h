#pragma once
/// What a binding of each coordinate type stores per character vertex, and how a pose turns it into
/// positions: every type keeps K = Kw + Kp columns (W: Kw "vertex" columns, Psi: Kp "face" columns),
/// and a posed cage gives one 3-vector of coefficients per column, so that
///
///   V' = W · A + Psi · B,   [A; B] = deformation_coefficients(kind, rest cage, C_posed, params).
///
/// For the scalar types (mean value, harmonic, quad mean value, maximum entropy and likelihood) Kw = #C,
/// A = C_posed and Kp = 0. Green adds one face column per cage triangle with B = the posed normals times
/// the stretch factor; triquad Green four per quad (coords/triquad_green.h). Somigliana's weights are
/// 3×3 matrices: 9 columns per cage vertex and 4 per face, its coefficients fitted to the whole pose,
/// with the Poisson ratio and the bulging (coords/somigliana.h); they come as deformation terms
/// (deformation_terms.h), whose global factors keep a drag local. Everything that stores, reads or
/// applies a binding (binding.h, weights files, the viewer's pose) goes through these functions.
#include <Eigen/Core>
#include <vector>

#include "precompiled.h"
#include "coord_types.h"
#include "deformation_terms.h"
#include "mesh.h"

namespace cagelab {

/// Kw: the columns of W (one per cage vertex for every scalar type).
CAGELAB_INLINE long vertex_columns(CoordKind kind, const Mesh& cage);

/// Kp: the columns of Psi (0 for types without face terms).
CAGELAB_INLINE long face_columns(CoordKind kind, const Mesh& cage);

/// The coefficients of a pose C_posed (#C×3) of `rest` (the cage the binding was made with) as
/// deformation terms (deformation_terms.h), for the type's deformation-time parameters in `params`:
/// one identity term over all columns for every type but Somigliana, whose fitted similarity is global.
/// No terms when C_posed is not #C×3.
CAGELAB_INLINE std::vector<DeformationTerm> deformation_terms(CoordKind kind, const Mesh& rest,
                                                              const Eigen::MatrixXd& C_posed,
                                                              const CoordParams& params);

/// The (Kw + Kp)×3 coefficients of a pose C_posed (#C×3) of `rest`: its deformation terms added up
/// (0×3 when C_posed is not #C×3).
CAGELAB_INLINE Eigen::MatrixXd deformation_coefficients(CoordKind kind, const Mesh& rest,
                                                        const Eigen::MatrixXd& C_posed, const CoordParams& params);

}  // namespace cagelab

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h), with the kernels they call.
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_BINDING_LAYOUT)
#include "coords/green.h"
#include "coords/somigliana.h"
#include "coords/triquad_green.h"

namespace cagelab {

CAGELAB_INLINE long vertex_columns(CoordKind kind, const Mesh& cage) {
  return kind == CoordKind::Somigliana ? somigliana_vertex_columns(cage) : cage.vertex_count();
}

CAGELAB_INLINE long face_columns(CoordKind kind, const Mesh& cage) {
  switch (kind) {
    case CoordKind::Green:
      return cage.face_count();
    case CoordKind::TriquadGreen:
      return triquad_green_face_columns(cage);
    case CoordKind::Somigliana:
      return somigliana_face_columns(cage);
    default:
      return 0;
  }
}

CAGELAB_INLINE std::vector<DeformationTerm> deformation_terms(CoordKind kind, const Mesh& rest,
                                                              const Eigen::MatrixXd& C_posed,
                                                              const CoordParams& params) {
  if (kind == CoordKind::Somigliana)
    return somigliana_deformation_terms(rest, C_posed,
                                        SomiglianaParams{params[CoordParamId::Nu], params[CoordParamId::Gamma]});
  if (C_posed.rows() != rest.V.rows() || C_posed.cols() != 3) return {};
  const long kw = vertex_columns(kind, rest), kp = face_columns(kind, rest);
  std::vector<DeformationTerm> terms(1);
  Eigen::MatrixXd& coef = terms[0].K;
  coef.resize(kw + kp, 3);
  coef.topRows(kw) = C_posed;
  if (kind == CoordKind::Green) coef.bottomRows(kp) = green_face_terms(rest.V, C_posed, rest.F);
  if (kind == CoordKind::TriquadGreen) coef.bottomRows(kp) = triquad_green_face_coefficients(rest, C_posed);
  return terms;
}

CAGELAB_INLINE Eigen::MatrixXd deformation_coefficients(CoordKind kind, const Mesh& rest,
                                                        const Eigen::MatrixXd& C_posed, const CoordParams& params) {
  std::vector<DeformationTerm> terms = deformation_terms(kind, rest, C_posed, params);
  if (terms.empty()) return Eigen::MatrixXd(0, 3);
  const long ncols = vertex_columns(kind, rest) + face_columns(kind, rest);
  if (plain_coefficients(terms, ncols)) return std::move(terms[0].K);
  return expand_coefficients(terms, ncols);
}

}  // namespace cagelab

#endif  // CAGELAB_COMPILE_BINDING_LAYOUT
