#pragma once
/// A pose's deformation coefficients split into a local and a global factor, so that a drag can update
/// only what the moved cage vertices change.
///
///   std::vector<DeformationTerm> terms = deformation_terms(kind, rest, C_posed, params);  // binding_layout.h
///   [A; B] = expand_coefficients(terms, Kw + Kp);   // V' = W · A + Psi · B
///
/// Term t covers the columns [begin, begin + K.rows()) of [W Psi] and gives column begin + j the
/// coefficient row (M · K(j, :)ᵀ)ᵀ; a column may be covered by several terms, whose rows add. K holds
/// what depends on a few cage vertices each (posed positions, face normals), M what depends on the
/// whole pose (Somigliana's fitted rotation and scale). So a drag changes a few rows of K and, at most,
/// the terms' 3×3 matrices: V'(x) = Σ_t M_t · S_t(x) with S_t(x) = Σ_j [W Psi](x, begin_t + j) K_t(j, :)ᵀ,
/// where only the moved rows' columns change S_t. The scalar types and Green have one term with M = I.
#include <Eigen/Core>
#include <vector>

namespace cagelab {

/// Columns [begin, begin + K.rows()) of [W Psi] with coefficient rows (M · K(j, :)ᵀ)ᵀ (see the top).
struct DeformationTerm {
  long begin = 0;
  Eigen::MatrixXd K;                                ///< rows × 3
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();  ///< the pose's global factor
};

/// The ncols×3 coefficients the terms add up to (rows no term covers are 0).
inline Eigen::MatrixXd expand_coefficients(const std::vector<DeformationTerm>& terms, long ncols) {
  Eigen::MatrixXd coef = Eigen::MatrixXd::Zero(ncols, 3);
  for (const DeformationTerm& t : terms) coef.middleRows(t.begin, t.K.rows()).noalias() += t.K * t.M.transpose();
  return coef;
}

/// True when the terms are one identity term over all ncols columns: the coefficients are K itself.
inline bool plain_coefficients(const std::vector<DeformationTerm>& terms, long ncols) {
  return terms.size() == 1 && terms[0].begin == 0 && terms[0].K.rows() == ncols &&
         terms[0].M == Eigen::Matrix3d::Identity();
}

}  // namespace cagelab
