#pragma once
/// Posing by the character: the cage pose that moves a few pinned character vertices to targets while
/// the cage stays as rigid and smooth as it can (a variational cage pose).
///
///   std::vector<PosePin> pins = {{1203, {0.1, 1.2, 0.3}}, {88, {0.0, 0.0, 0.1}}};
///   Eigen::MatrixXd C_posed;
///   Status s = fit_pose(binding, pins, /*locks=*/{4, 5}, FitPoseOptions{}, C_posed);   // one-shot
///
///   FitPoseSolver solver;                                // drags: factor once per pin set
///   s = solver.setup(binding, pin_vertices, locks, options);
///   s = solver.solve(targets, C_now, C_next);            // per mouse move, warm-started from C_now
///
/// The pose P (#C×3) minimises
///
///   E(P) = ½ Σ_k ‖V_k(P) − t_k‖²  +  μ · R(P),     μ = stiffness · #pins,
///
/// with V_k(P) the pinned character vertex under the binding (binding_layout.h) and R the prior, a
/// mean over the cage's edges (each of weight w = 1 / #edges) so that the stiffness does not depend on
/// the cage's resolution:
/// - PosePrior::Arap (default): as-rigid-as-possible on the cage (Sorkine, Alexa: As-Rigid-As-Possible
///   Surface Modeling, SGP 2007), R = ¼ Σ_i Σ_{j∈N(i)} w ‖(p_i − p_j) − R_i (c_i − c_j)‖² over the
///   cage's edges, with one rotation R_i per cage vertex. Solved by local–global iterations: the
///   rotations (a 3×3 SVD each, then refined from the last iteration's), then one linear solve whose
///   matrix depends only on the pins, the locks and μ, so it is factored once by setup(). Warm-started
///   from the given pose.
/// - PosePrior::Laplacian: R = ½ ‖L (P − C)‖² (L the graph Laplacian of the cage, C the rest cage),
///   one linear solve. Smooth, but a bent part shears.
/// Locked cage vertices are eliminated from the unknowns: they keep exactly the start pose's positions.
///
/// Types whose deformation is linear in the cage (every type without face terms): V_k(P) = W_k · P,
/// and each iteration is exact. Green-like types (green, qgc, somigliana: coord_types.h face_terms)
/// also depend on the posed face normals and stretch (or, for Somigliana, on a fit of the whole pose):
/// each iteration is then a Gauss–Newton step on the whole energy at the iteration's rotations, V_k
/// linearised around the current pose with its Jacobian taken by central differences of the type's
/// own coefficients (deformation_coefficients), damped (Levenberg–Marquardt) until the energy
/// decreases. Nothing is approximated at the solution, a stationary point of E, as long as no cage
/// face collapses on the way (a face normal is not differentiable there). Those steps solve a
/// 3·#free × 3·#free dense system, so they cost more than the linear types' back-substitutions.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "precompiled.h"
#include "binding.h"
#include "binding_layout.h"
#include "coord_types.h"
#include "pose_pin.h"
#include "status.h"

namespace cagelab {

enum class PosePrior {
  Arap,       ///< as-rigid-as-possible on the cage, local–global iterations
  Laplacian,  ///< squared Laplacian of the displacement, one linear solve
};

struct FitPoseOptions {
  PosePrior prior = PosePrior::Arap;
  /// Weight of the prior against the pins (dimensionless; smaller follows the pins more closely).
  double stiffness = 1e-3;
  int iterations = 200;  ///< at most this many local–global (Gauss–Newton) iterations per solve
  /// Stop when no cage vertex moved more than this fraction of the cage's bounding-box diagonal.
  double tolerance = 1e-9;
  /// One-shot fit_pose only: also start from the best rigid motion of the pins (Kabsch) and keep the
  /// start that ends with the lower energy (ignored when cage vertices are locked).
  bool rigid_start = true;

  /// For a drag (one solve per mouse move, warm-started from the last pose): a few iterations per
  /// step; the pose keeps converging over the steps of the drag, and one solve with the default
  /// options when the mouse is released finishes it.
  static FitPoseOptions drag() {
    FitPoseOptions o;
    o.iterations = 8;
    o.tolerance = 1e-6;
    o.rigid_start = false;
    return o;
  }
};

/// Solves cage poses for one binding, pin set and lock set; reusable across drag steps (only the
/// targets and the start pose change). Holds copies of what it needs: the binding may go away.
class FitPoseSolver {
 public:
  /// Checks and factors. `pins`: character vertex indices (rows of the binding, at least one, no
  /// repeats); `locks`: cage vertex indices that stay put (no repeats). Fails with a message naming the
  /// offending entry; the solver is then empty.
  Status setup(const Binding& binding, const std::vector<long>& pins, const std::vector<int>& locks,
               const FitPoseOptions& options = {});

  /// The pose for `targets` (#pins×3, in the order of setup's pins), warm-started from `C_start`
  /// (#C×3; its locked rows are kept exactly), into `C_posed` (#C×3). Fails on a shape mismatch or a
  /// non-finite target or start, leaving C_posed untouched. C_start and C_posed may be the same matrix.
  Status solve(const Eigen::MatrixXd& targets, const Eigen::MatrixXd& C_start, Eigen::MatrixXd& C_posed) const;

  /// E(P) for `targets` (#pins×3) and a pose P (#C×3), at the rotations that minimise it for P.
  double energy(const Eigen::MatrixXd& targets, const Eigen::MatrixXd& P) const;

  /// The pinned vertices' positions (#pins×3) under a cage pose P (#C×3).
  Eigen::MatrixXd pinned_positions(const Eigen::MatrixXd& P) const;

  /// When later solves stop (FitPoseOptions::iterations, tolerance); setup's factors stay. A drag
  /// solves with FitPoseOptions::drag()'s few iterations and finishes with the defaults on release.
  void set_stopping(int iterations, double tolerance) {
    options_.iterations = std::max(iterations, 1);
    options_.tolerance = tolerance;
  }

  bool ready() const { return nc_ > 0; }
  long pin_count() const { return static_cast<long>(pins_.size()); }
  const std::vector<long>& pins() const { return pins_; }
  const std::vector<int>& locks() const { return locks_; }
  int last_iterations() const { return last_iterations_; }  ///< iterations the last solve took

 private:
  struct Edge {
    int i, j;
  };
  using Rotations = std::vector<Eigen::Matrix3d>;
  Eigen::MatrixXd prior_rhs(const Eigen::MatrixXd& P, Rotations& R, double* energy = nullptr) const;
  Eigen::MatrixXd coefficients(const Eigen::MatrixXd& P) const {
    return deformation_coefficients(kind_, rest_, P, params_);
  }
  void gauss_newton_step(const Eigen::MatrixXd& targets, Eigen::MatrixXd& P, Rotations& R) const;

  CoordKind kind_ = CoordKind::None;
  Mesh rest_ = Mesh{Eigen::MatrixXd(0, 3), Eigen::MatrixXi(0, 3)};
  CoordParams params_;
  FitPoseOptions options_;
  long nc_ = 0;
  bool linear_ = true;
  std::vector<long> pins_;
  std::vector<int> locks_;
  std::vector<int> free_;    // the unlocked cage vertices, increasing
  std::vector<int> locked_;  // the locked ones, increasing
  std::vector<Edge> edges_;  // the cage's undirected edges
  Eigen::MatrixXd A_;        // #pins × (Kw + Kp): the pins' rows of [W Psi]
  Eigen::MatrixXd Q_;        // #C×#C prior matrix: the prior's gradient is μ (Q P − prior_rhs(P))
  double mu_ = 0;
  double diagonal_ = 1;  // rest cage bounding-box diagonal
  // Linear types: (AᵀA + μQ) restricted to the free vertices. Computed on an empty matrix first, so that a
  // default solver copies a defined state (Eigen leaves a default LLT's status uninitialised).
  Eigen::LLT<Eigen::MatrixXd> llt_{Eigen::MatrixXd(0, 0)};
  Eigen::MatrixXd M_fl_;  // its free × locked block
  mutable int last_iterations_ = 0;
};

/// One-shot: the pose of `binding`'s cage that moves each pin's vertex to its target, starting from
/// the rest cage (locked vertices stay at rest), into C_posed (#C×3). Fails, leaving C_posed
/// untouched, on an empty binding, no pins, a pin or lock index out of range or repeated, or a
/// non-finite target.
CAGELAB_INLINE Status fit_pose(const Binding& binding, const std::vector<PosePin>& pins, const std::vector<int>& locks,
                               const FitPoseOptions& options, Eigen::MatrixXd& C_posed);

// --- implementation ---

namespace fit_pose_detail {

/// The rotation R maximising tr(R S) (so that R a ≈ b for S = Σ a bᵀ): V Uᵀ from the SVD S = U Σ Vᵀ,
/// reflections removed.
inline Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& S) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d V = svd.matrixV();
  const Eigen::Matrix3d U = svd.matrixU();
  if ((V * U.transpose()).determinant() < 0) V.col(2) *= -1.0;
  return V * U.transpose();
}

/// The same, improved from a nearby rotation R (the previous iteration's) by a few steps of Müller,
/// Bender, Chentanez, Macklin: A Robust Method to Extract the Rotational Part of Deformations (MIG
/// 2016); each step increases tr(R S), so a local–global iteration never raises the energy.
inline Eigen::Matrix3d improve_rotation(const Eigen::Matrix3d& S, const Eigen::Matrix3d& R0, int steps) {
  const Eigen::Matrix3d A = S.transpose();
  Eigen::Quaterniond q(R0);
  for (int it = 0; it < steps; ++it) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d omega =
        (R.col(0).cross(A.col(0)) + R.col(1).cross(A.col(1)) + R.col(2).cross(A.col(2))) /
        (std::abs(R.col(0).dot(A.col(0)) + R.col(1).dot(A.col(1)) + R.col(2).dot(A.col(2))) + 1e-300);
    const double w = omega.norm();
    if (!(w > 1e-12)) break;
    q = Eigen::Quaterniond(Eigen::AngleAxisd(w, omega / w)) * q;
    q.normalize();
  }
  return q.toRotationMatrix();
}

/// The rigid motion x ↦ R x + t that best maps the rows of X onto those of Y (Kabsch); identity
/// rotation when there are fewer than three points.
inline void best_rigid_motion(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, Eigen::Matrix3d& R,
                              Eigen::RowVector3d& t) {
  const Eigen::RowVector3d mx = X.colwise().mean(), my = Y.colwise().mean();
  R.setIdentity();
  if (X.rows() >= 3) R = best_rotation((X.rowwise() - mx).transpose() * (Y.rowwise() - my));
  t = my - mx * R.transpose();
}

}  // namespace fit_pose_detail

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_FIT_POSE)

CAGELAB_INLINE Status FitPoseSolver::setup(const Binding& binding, const std::vector<long>& pins,
                                           const std::vector<int>& locks, const FitPoseOptions& options) {
  *this = FitPoseSolver();
  const long nv = binding.vertex_count(), nc = binding.cage_vertex_count();
  if (binding.kind() == CoordKind::None || nv == 0 || nc == 0) return Status::error("fit-pose: the binding is empty");
  if (pins.empty()) return Status::error("fit-pose: no pinned vertices (at least one is needed)");
  if (!(std::isfinite(options.stiffness) && options.stiffness > 0))
    return Status::error("fit-pose: the stiffness must be positive and finite");
  if (options.iterations < 1) return Status::error("fit-pose: at least one iteration is needed");
  std::vector<char> seen(static_cast<size_t>(nv), 0);
  for (size_t k = 0; k < pins.size(); ++k) {
    const long v = pins[k];
    if (v < 0 || v >= nv)
      return Status::error("fit-pose: pin " + std::to_string(k) + ": vertex " + std::to_string(v) + " out of range (" +
                           std::to_string(nv) + " vertices)");
    if (seen[static_cast<size_t>(v)])
      return Status::error("fit-pose: pin " + std::to_string(k) + ": vertex " + std::to_string(v) + " pinned twice");
    seen[static_cast<size_t>(v)] = 1;
  }
  std::vector<char> locked(static_cast<size_t>(nc), 0);
  for (size_t k = 0; k < locks.size(); ++k) {
    const int c = locks[k];
    if (c < 0 || c >= nc)
      return Status::error("fit-pose: lock " + std::to_string(k) + ": cage vertex " + std::to_string(c) +
                           " out of range (" + std::to_string(nc) + " cage vertices)");
    if (locked[static_cast<size_t>(c)])
      return Status::error("fit-pose: lock " + std::to_string(k) + ": cage vertex " + std::to_string(c) +
                           " locked twice");
    locked[static_cast<size_t>(c)] = 1;
  }

  FitPoseSolver s;
  s.kind_ = binding.kind();
  s.rest_ = binding.cage();
  s.params_ = binding.params();
  s.options_ = options;
  s.nc_ = nc;
  s.linear_ = !has_face_terms(s.kind_);
  s.pins_ = pins;
  s.locks_ = locks;
  for (int c = 0; c < nc; ++c) (locked[static_cast<size_t>(c)] ? s.locked_ : s.free_).push_back(c);
  const Eigen::MatrixXd& C = s.rest_.V;
  s.diagonal_ = std::max((C.colwise().maxCoeff() - C.colwise().minCoeff()).norm(), 1e-300);

  const long kw = binding.W().cols(), kp = binding.Psi().cols(), np = static_cast<long>(pins.size());
  s.A_.resize(np, kw + kp);
  for (long k = 0; k < np; ++k) {
    s.A_.row(k).head(kw) = binding.W().row(pins[static_cast<size_t>(k)]);
    if (kp > 0) s.A_.row(k).tail(kp) = binding.Psi().row(pins[static_cast<size_t>(k)]);
  }

  // The cage's undirected edges, each of weight 1 / #edges: R is then a mean over the edges, and μ
  // weighs it against the pins' sum.
  const Eigen::MatrixXi& F = s.rest_.F;
  std::vector<std::pair<int, int>> e;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a != b) e.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  if (e.empty()) return Status::error("fit-pose: the cage has no edges");
  for (const auto& [a, b] : e) s.edges_.push_back({a, b});
  const double w = 1.0 / static_cast<double>(e.size());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(nc, nc);
  for (const Edge& ed : s.edges_) {
    L(ed.i, ed.i) += w;
    L(ed.j, ed.j) += w;
    L(ed.i, ed.j) -= w;
    L(ed.j, ed.i) -= w;
  }
  s.Q_ = options.prior == PosePrior::Laplacian
             ? Eigen::MatrixXd(L.transpose() * L / (L.transpose() * L).trace() * L.trace())
             : L;
  s.mu_ = options.stiffness * static_cast<double>(np);

  if (s.linear_ && !s.free_.empty()) {
    const Eigen::MatrixXd M = s.A_.transpose() * s.A_ + s.mu_ * s.Q_;
    const long nf = static_cast<long>(s.free_.size()), nl = static_cast<long>(s.locked_.size());
    Eigen::MatrixXd Mff(nf, nf);
    s.M_fl_.resize(nf, nl);
    for (long a = 0; a < nf; ++a) {
      for (long b = 0; b < nf; ++b) Mff(a, b) = M(s.free_[static_cast<size_t>(a)], s.free_[static_cast<size_t>(b)]);
      for (long l = 0; l < nl; ++l)
        s.M_fl_(a, l) = M(s.free_[static_cast<size_t>(a)], s.locked_[static_cast<size_t>(l)]);
    }
    s.llt_.compute(Mff);
    if (s.llt_.info() != Eigen::Success)
      return Status::error("fit-pose: the pins and locks leave the cage pose undetermined");
  }
  *this = std::move(s);
  return Status::success();
}

CAGELAB_INLINE Eigen::MatrixXd FitPoseSolver::pinned_positions(const Eigen::MatrixXd& P) const {
  if (linear_) return A_ * P;
  return A_ * coefficients(P);
}

// The local step: one rotation per cage vertex (improved from R when it holds one per vertex, fitted
// from scratch otherwise; written back), then b_i = Σ_j (R_i + R_j)/2 (c_i − c_j) w. With `energy`,
// adds R(P) at those rotations.
CAGELAB_INLINE Eigen::MatrixXd FitPoseSolver::prior_rhs(const Eigen::MatrixXd& P, Rotations& R, double* energy) const {
  const Eigen::MatrixXd& C = rest_.V;
  if (options_.prior == PosePrior::Laplacian) {
    if (energy) *energy += 0.5 * ((P - C).transpose() * Q_ * (P - C)).trace();
    return Q_ * C;
  }
  const double w = 1.0 / static_cast<double>(edges_.size());
  std::vector<Eigen::Matrix3d> S(static_cast<size_t>(nc_), Eigen::Matrix3d::Zero());
  for (const Edge& e : edges_) {
    const Eigen::Matrix3d cp = (C.row(e.i) - C.row(e.j)).transpose() * (P.row(e.i) - P.row(e.j));
    S[static_cast<size_t>(e.i)] += cp;
    S[static_cast<size_t>(e.j)] += cp;
  }
  const bool warm = linear_ && static_cast<long>(R.size()) == nc_;
  R.resize(static_cast<size_t>(nc_));
  for (long i = 0; i < nc_; ++i) {
    const size_t k = static_cast<size_t>(i);
    R[k] = warm ? fit_pose_detail::improve_rotation(S[k], R[k], 4) : fit_pose_detail::best_rotation(S[k]);
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(nc_, 3);
  double en = 0;
  for (const Edge& e : edges_) {
    const Eigen::Vector3d c = (C.row(e.i) - C.row(e.j)).transpose();
    const Eigen::Matrix3d& Ri = R[static_cast<size_t>(e.i)];
    const Eigen::Matrix3d& Rj = R[static_cast<size_t>(e.j)];
    const Eigen::RowVector3d r = (0.5 * w * (Ri + Rj) * c).transpose();
    b.row(e.i) += r;
    b.row(e.j) -= r;
    if (energy) {
      const Eigen::Vector3d p = (P.row(e.i) - P.row(e.j)).transpose();
      en += 0.25 * w * ((p - Ri * c).squaredNorm() + (p - Rj * c).squaredNorm());
    }
  }
  if (energy) *energy += en;
  return b;
}

CAGELAB_INLINE double FitPoseSolver::energy(const Eigen::MatrixXd& targets, const Eigen::MatrixXd& P) const {
  double r = 0;
  Rotations R;
  prior_rhs(P, R, &r);
  return 0.5 * (pinned_positions(P) - targets).squaredNorm() + mu_ * r;
}

CAGELAB_INLINE void FitPoseSolver::gauss_newton_step(const Eigen::MatrixXd& targets, Eigen::MatrixXd& P,
                                                     Rotations& R) const {
  const long nf = static_cast<long>(free_.size()), np = pin_count();
  const Eigen::MatrixXd coef = coefficients(P);
  const Eigen::MatrixXd r = A_ * coef - targets;  // #pins×3
  // J: (3·#pins) × (3·#free), row d·np + k, column d'·nf + a.
  Eigen::MatrixXd J(3 * np, 3 * nf);
  const double h = 1e-6 * diagonal_;
  Eigen::MatrixXd Pp = P, Pm = P;
  for (long a = 0; a < nf; ++a) {
    const int c = free_[static_cast<size_t>(a)];
    for (int d = 0; d < 3; ++d) {
      Pp(c, d) = P(c, d) + h;
      Pm(c, d) = P(c, d) - h;
      const Eigen::MatrixXd dc = (coefficients(Pp) - coefficients(Pm)) / (2 * h);
      Pp(c, d) = Pm(c, d) = P(c, d);
      Eigen::MatrixXd col = Eigen::MatrixXd::Zero(np, 3);
      for (Eigen::Index j = 0; j < dc.rows(); ++j)
        if (dc(j, 0) != 0 || dc(j, 1) != 0 || dc(j, 2) != 0) col.noalias() += A_.col(j) * dc.row(j);
      for (int e = 0; e < 3; ++e) J.block(e * np, d * nf + a, np, 1) = col.col(e);
    }
  }
  const Eigen::MatrixXd b = prior_rhs(P, R);
  const Eigen::MatrixXd G = Q_ * P - b;  // prior gradient / μ
  Eigen::MatrixXd H = J.transpose() * J;
  Eigen::VectorXd rv(3 * np);
  for (int e = 0; e < 3; ++e) rv.segment(e * np, np) = r.col(e);
  Eigen::VectorXd g = J.transpose() * rv;
  for (int d = 0; d < 3; ++d)
    for (long a = 0; a < nf; ++a) {
      g(d * nf + a) += mu_ * G(free_[static_cast<size_t>(a)], d);
      for (long c = 0; c < nf; ++c)
        H(d * nf + a, d * nf + c) += mu_ * Q_(free_[static_cast<size_t>(a)], free_[static_cast<size_t>(c)]);
    }
  // E at these rotations (the prior is then quadratic). Where the face terms bend a lot the plain step
  // may not lower it: the step is then damped towards the gradient's (Levenberg–Marquardt) until it does.
  const auto surrogate = [&](const Eigen::MatrixXd& X) {
    return 0.5 * (A_ * coefficients(X) - targets).squaredNorm() +
           mu_ * (0.5 * (X.transpose() * Q_ * X).trace() - (X.transpose() * b).trace());
  };
  const double e0 = surrogate(P), scale = H.trace() / static_cast<double>(H.rows());
  Eigen::MatrixXd X = P;
  for (double damping = 0; damping < 1e7; damping = damping == 0 ? 1e-6 : damping * 10) {
    Eigen::MatrixXd Hd = H;
    Hd.diagonal().array() += damping * scale;
    const Eigen::VectorXd step = Hd.ldlt().solve(-g);
    for (int d = 0; d < 3; ++d)
      for (long a = 0; a < nf; ++a) {
        const int c = free_[static_cast<size_t>(a)];
        X(c, d) = P(c, d) + step(d * nf + a);
      }
    if (surrogate(X) < e0) {
      P = X;
      return;
    }
  }
}

CAGELAB_INLINE Status FitPoseSolver::solve(const Eigen::MatrixXd& targets, const Eigen::MatrixXd& C_start,
                                           Eigen::MatrixXd& C_posed) const {
  if (!ready()) return Status::error("fit-pose: the solver is not set up");
  if (targets.rows() != pin_count() || targets.cols() != 3)
    return Status::error("fit-pose: " + std::to_string(targets.rows()) + "×" + std::to_string(targets.cols()) +
                         " targets for " + std::to_string(pin_count()) + " pins (need #pins×3)");
  for (long k = 0; k < targets.rows(); ++k)
    if (!targets.row(k).allFinite())
      return Status::error("fit-pose: pin " + std::to_string(k) + ": target is not finite");
  if (C_start.rows() != nc_ || C_start.cols() != 3)
    return Status::error("fit-pose: start pose is " + std::to_string(C_start.rows()) + "×" +
                         std::to_string(C_start.cols()) + ", the cage has " + std::to_string(nc_) + " vertices");
  if (!C_start.allFinite()) return Status::error("fit-pose: start pose is not finite");
  Eigen::MatrixXd P = C_start;
  const long nf = static_cast<long>(free_.size());
  const int iterations = options_.prior == PosePrior::Laplacian && linear_ ? 1 : options_.iterations;
  const double tol = options_.tolerance * diagonal_;
  Eigen::MatrixXd locked_rows(static_cast<long>(locked_.size()), 3);
  for (size_t l = 0; l < locked_.size(); ++l) locked_rows.row(static_cast<long>(l)) = C_start.row(locked_[l]);
  const Eigen::MatrixXd AtT = linear_ ? Eigen::MatrixXd(A_.transpose() * targets) : Eigen::MatrixXd();
  last_iterations_ = 0;
  Rotations rotations;
  for (int it = 0; it < iterations && nf > 0; ++it) {
    const Eigen::MatrixXd before = P;
    if (linear_) {
      const Eigen::MatrixXd rhs = AtT + mu_ * prior_rhs(P, rotations);
      Eigen::MatrixXd rf(nf, 3);
      for (long a = 0; a < nf; ++a) rf.row(a) = rhs.row(free_[static_cast<size_t>(a)]);
      if (locked_rows.rows() > 0) rf.noalias() -= M_fl_ * locked_rows;
      const Eigen::MatrixXd x = llt_.solve(rf);
      for (long a = 0; a < nf; ++a) P.row(free_[static_cast<size_t>(a)]) = x.row(a);
    } else {
      gauss_newton_step(targets, P, rotations);
    }
    ++last_iterations_;
    if (!P.allFinite()) return Status::error("fit-pose: the solve diverged");
    if ((P - before).rowwise().norm().maxCoeff() <= tol) break;
  }
  C_posed = std::move(P);
  return Status::success();
}

CAGELAB_INLINE Status fit_pose(const Binding& binding, const std::vector<PosePin>& pins, const std::vector<int>& locks,
                               const FitPoseOptions& options, Eigen::MatrixXd& C_posed) {
  std::vector<long> vertices;
  Eigen::MatrixXd targets(static_cast<long>(pins.size()), 3);
  for (size_t k = 0; k < pins.size(); ++k) {
    vertices.push_back(pins[k].vertex);
    targets.row(static_cast<long>(k)) = pins[k].target;
  }
  FitPoseSolver solver;
  Status s = solver.setup(binding, vertices, locks, options);
  if (!s) return s;
  const Eigen::MatrixXd& C = binding.rest_cage();
  Eigen::MatrixXd best;
  s = solver.solve(targets, C, best);
  if (!s) return s;
  if (options.rigid_start && locks.empty() && options.prior == PosePrior::Arap) {
    Eigen::Matrix3d R;
    Eigen::RowVector3d t;
    fit_pose_detail::best_rigid_motion(solver.pinned_positions(C), targets, R, t);
    const Eigen::MatrixXd start = (C * R.transpose()).rowwise() + t;
    Eigen::MatrixXd other;
    s = solver.solve(targets, start, other);
    if (!s) return s;
    if (solver.energy(targets, other) < solver.energy(targets, best)) best = std::move(other);
  }
  C_posed = std::move(best);
  return Status::success();
}

#endif  // CAGELAB_COMPILE_FIT_POSE

}  // namespace cagelab
