#pragma once
/// Binding a character to a cage: the weight matrices of one coordinate kind, and deformation.
///
///   Binding b;
///   Status s = bind(character, cage, CoordKind::MeanValue, b, progress);   // bind.h
///   Eigen::MatrixXd V_posed = b.deform(C_posed);          // one-shot, double precision
///
///   PosedCharacter pose(b);                               // the viewer's fast path
///   pose.set_pose(C_posed);                                // full re-pose (float weights)
///   pose.move_handles({3, 7}, C_posed);                    // O(#V × moved columns) while dragging
///   const Eigen::MatrixXd& V_now = pose.vertices();
///
/// Every type: V' = W · A + Psi · B with the coefficients of binding_layout.h. Types without face terms
/// (mean value, harmonic): V' = W · C'. Green (Lipman, Levin, Cohen-Or 2008): V' = Phi · C' + Psi · (s ⊙ N'),
/// with N' the posed cage's unit face normals and s the per-face stretch factor (rest area in the
/// denominator).
#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

#include "aligned_storage.h"
#include "binding_layout.h"
#include "coord_types.h"
#include "coords/parallel_blocks.h"
#include "deformation_terms.h"
#include "mesh.h"
#include "progress.h"
#include "status.h"

namespace cagelab {

struct BindOptions {
  int threads = 0;     ///< worker threads; 0 = all hardware threads
  CoordParams params;  ///< the parameters of the types that take them (coord_types.h)
};

namespace binding_detail {

/// out(r, :) (+)= Σ_k A(r, cols[k]) · coef(k, :) for the rows r of [r0, r1), with A column-major
/// (#rows × ·, leading dimension ld) in float or double, coef #cols×3 and out #rows×3 (column-major,
/// leading dimension ldo), accumulated in double. Rows are processed in cache-sized blocks.
template <class Scalar>
void accumulate_rows(const Scalar* A, long ld, const long* cols, const double* coef, long ncols, double* out, long ldo,
                     long r0, long r1, bool add) {
  constexpr long B = 512;
  alignas(64) double acc[3][B];
  for (long b0 = r0; b0 < r1; b0 += B) {
    const long m = std::min(B, r1 - b0);
    for (int d = 0; d < 3; ++d) {
      if (add)
        for (long i = 0; i < m; ++i) acc[d][i] = out[d * ldo + b0 + i];
      else
        for (long i = 0; i < m; ++i) acc[d][i] = 0.0;
    }
    double* __restrict ax = acc[0];
    double* __restrict ay = acc[1];
    double* __restrict az = acc[2];
    long k = 0;
    for (; k + 4 <= ncols; k += 4) {  // four columns per sweep: a quarter of the accumulator traffic
      const Scalar* __restrict a0 = A + cols[k] * ld + b0;
      const Scalar* __restrict a1 = A + cols[k + 1] * ld + b0;
      const Scalar* __restrict a2 = A + cols[k + 2] * ld + b0;
      const Scalar* __restrict a3 = A + cols[k + 3] * ld + b0;
      const double* c = coef + 3 * k;
#pragma omp simd
      for (long i = 0; i < m; ++i) {
        const double w0 = static_cast<double>(a0[i]), w1 = static_cast<double>(a1[i]);
        const double w2 = static_cast<double>(a2[i]), w3 = static_cast<double>(a3[i]);
        ax[i] += w0 * c[0] + w1 * c[3] + w2 * c[6] + w3 * c[9];
        ay[i] += w0 * c[1] + w1 * c[4] + w2 * c[7] + w3 * c[10];
        az[i] += w0 * c[2] + w1 * c[5] + w2 * c[8] + w3 * c[11];
      }
    }
    for (; k < ncols; ++k) {
      const Scalar* __restrict a = A + cols[k] * ld + b0;
      const double cx = coef[3 * k], cy = coef[3 * k + 1], cz = coef[3 * k + 2];
#pragma omp simd
      for (long i = 0; i < m; ++i) {
        const double w = static_cast<double>(a[i]);
        ax[i] += w * cx;
        ay[i] += w * cy;
        az[i] += w * cz;
      }
    }
    for (int d = 0; d < 3; ++d)
      for (long i = 0; i < m; ++i) out[d * ldo + b0 + i] = acc[d][i];
  }
}

/// The same over all rows, on `threads` threads (row blocks of 4096).
template <class Scalar>
void accumulate(const Scalar* A, long nrows, const std::vector<long>& cols, const std::vector<double>& coef,
                Eigen::MatrixXd& out, bool add, int threads) {
  const long n = nrows;
  if (cols.empty() && add) return;
  const long nb = (n + 4095) / 4096;
  threads = std::max(1, std::min(threads, static_cast<int>(std::min<long>(nb, 64))));
  parallel_blocks(n, 4096, threads, Progress{}, [&](long b, long e, int) {
    accumulate_rows(A, n, cols.data(), coef.data(), static_cast<long>(cols.size()), out.data(), n, b, e, add);
  });
}

inline bool same_shape(const Eigen::MatrixXd& A, long rows, long cols) { return A.rows() == rows && A.cols() == cols; }

}  // namespace binding_detail

class Binding {
 public:
  CoordKind kind() const { return kind_; }
  long vertex_count() const { return static_cast<long>(W_.rows()); }  ///< #V of the bound character
  long cage_vertex_count() const { return cage_.vertex_count(); }     ///< #C
  long cage_face_count() const { return cage_.face_count(); }         ///< #CF (triangles)
  const Mesh& cage() const { return cage_; }                          ///< the rest cage, with its quads
  const Eigen::MatrixXd& rest_cage() const { return cage_.V; }        ///< #C×3
  const Eigen::MatrixXi& cage_faces() const { return cage_.F; }       ///< #CF×3
  /// The parameters the binding was made with; those a type applies at deformation time (see
  /// binding_layout.h) can be changed without binding again.
  const CoordParams& params() const { return params_; }
  void set_params(const CoordParams& p) { params_ = p; }
  /// #V×Kw vertex columns (binding_layout.h): for scalar types the weights, column j being handle j's
  /// weight field (Phi for Green).
  const Eigen::MatrixXd& W() const { return W_; }
  /// #V×#C: each cage vertex's scalar weight field, as metrics and the weight view show it: W's first
  /// #C columns (for Somigliana, its Green part φ; binding_layout.h).
  Eigen::Block<const Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true> weight_fields() const {
    return W_.leftCols(cage_vertex_count());
  }
  /// #V×Kp face columns (types with face terms; 0×0 otherwise).
  const Eigen::MatrixXd& Psi() const { return Psi_; }

  /// Deformed character (#V×3) for a posed cage (#C×3, same faces), in double precision, on all
  /// cores. Returns a 0×3 matrix when C_posed is not #C×3.
  Eigen::MatrixXd deform(const Eigen::MatrixXd& C_posed) const { return deform(C_posed, 0); }
  /// The same on `threads` threads (0 = all).
  Eigen::MatrixXd deform(const Eigen::MatrixXd& C_posed, int threads) const {
    if (!binding_detail::same_shape(C_posed, cage_vertex_count(), 3)) return Eigen::MatrixXd(0, 3);
    Eigen::MatrixXd V(vertex_count(), 3);
    const Eigen::MatrixXd coef = deformation_coefficients(kind_, cage_, C_posed, params_);
    threads = resolve_thread_count(threads);
    const long kw = W_.cols(), kp = Psi_.cols();
    std::vector<long> cols(static_cast<size_t>(kw));
    std::vector<double> c(3 * cols.size());
    for (long j = 0; j < kw; ++j) {
      cols[static_cast<size_t>(j)] = j;
      for (int d = 0; d < 3; ++d) c[static_cast<size_t>(3 * j + d)] = coef(j, d);
    }
    binding_detail::accumulate(W_.data(), vertex_count(), cols, c, V, false, threads);
    if (kp > 0) {
      cols.resize(static_cast<size_t>(kp));
      c.resize(3 * cols.size());
      for (long j = 0; j < kp; ++j) {
        cols[static_cast<size_t>(j)] = j;
        for (int d = 0; d < 3; ++d) c[static_cast<size_t>(3 * j + d)] = coef(kw + j, d);
      }
      binding_detail::accumulate(Psi_.data(), vertex_count(), cols, c, V, true, threads);
    }
    return V;
  }

  /// A binding from weights read from a file (see weights_io.h): W #V×Kw and Psi #V×Kp as
  /// binding_layout.h gives them for the cage (Psi empty for types without face terms). Fails when the
  /// shapes do not match the cage.
  static Status from_weights(const Mesh& cage, CoordKind kind, Eigen::MatrixXd W, Eigen::MatrixXd Psi, Binding& out,
                             const CoordParams& params = {}) {
    if (kind == CoordKind::None) return Status::error("weights: no coordinate kind given");
    if (cage.V.rows() == 0 || cage.F.rows() == 0) return Status::error("weights: the cage is empty");
    if (W.rows() == 0) return Status::error("weights: no rows");
    const long kw = vertex_columns(kind, cage), kp = face_columns(kind, cage);
    if (W.cols() != kw)
      return Status::error("weights: " + std::to_string(W.cols()) + " columns for a cage of " +
                           std::to_string(cage.V.rows()) + " vertices (" + coord_kind_label(kind) +
                           " coordinates need " + std::to_string(kw) + ")");
    if (kp > 0) {
      if (Psi.rows() != W.rows() || Psi.cols() != kp)
        return Status::error(std::string("weights: ") + coord_kind_label(kind) + " coordinates need " +
                             std::to_string(kp) + " face columns per row for this cage, got " +
                             std::to_string(Psi.rows()) + "×" + std::to_string(Psi.cols()));
    } else if (Psi.size() != 0) {
      return Status::error(std::string("weights: face columns given for ") + coord_kind_label(kind) + " coordinates");
    }
    if (!W.allFinite() || !Psi.allFinite()) return Status::error("weights: non-finite value");
    Binding b;
    b.kind_ = kind;
    b.cage_ = with_positions(cage, cage.V);
    b.params_ = params;
    b.W_ = std::move(W);
    b.Psi_ = kp > 0 ? std::move(Psi) : Eigen::MatrixXd();
    out = std::move(b);
    return Status::success();
  }

 private:
  friend Status bind(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out, const Progress& progress,
                     const BindOptions& options);
  CoordKind kind_ = CoordKind::None;
  Mesh cage_ = Mesh{Eigen::MatrixXd(0, 3), Eigen::MatrixXi(0, 3)};
  CoordParams params_;
  Eigen::MatrixXd W_;
  Eigen::MatrixXd Psi_;
};

/// The current pose of a bound character, updated incrementally while handles are dragged.
///
/// Keeps float copies of the weights (memory traffic is what limits both updates) twice: in tiles of
/// 32 rows × all columns (W's, then Psi's), each tile column-major and contiguous, so that a re-pose
/// streams through memory once with its accumulators in registers; and column-major, so that a drag
/// reads just the few columns it needs sequentially. The pose's coefficients are kept as deformation
/// terms (deformation_terms.h): for a type with one identity term the posed vertices are its sum
/// itself; otherwise (Somigliana) each term's sum S_t (#V×3, double) is kept too and V = Σ_t M_t S_t is
/// formed again after every update, so that a drag reads only the columns whose K rows changed, even
/// though the terms' global factors M_t change with every pose. set_pose and move_handles apply the
/// same linear map, so any sequence of incremental updates stays within double rounding of a full
/// re-pose: nothing drifts. Compared with Binding::deform (double weights) the positions differ by the
/// float rounding of the weights (~1e-7 of the cage size). The binding is only read during
/// construction.
class PosedCharacter {
 public:
  static constexpr long kTile = 32;  ///< rows per tile

  explicit PosedCharacter(const Binding& binding, int threads = 2)
      : kind_(binding.kind()), threads_(std::max(1, threads)), cage_(binding.cage()), params_(binding.params()) {
    nv_ = binding.vertex_count();
    nc_ = binding.cage_vertex_count();
    kw_ = binding.W().cols();
    ncols_ = kw_ + binding.Psi().cols();
    ntiles_ = (nv_ + kTile - 1) / kTile;
    resize_uninitialized_huge(tiles_, ntiles_ * kTile * ncols_, 1);
    resize_uninitialized_huge(cols_, nv_, ncols_);
    const Eigen::MatrixXd& W = binding.W();
    const Eigen::MatrixXd& Psi = binding.Psi();
    parallel_blocks(ntiles_, 16, threads_, Progress{}, [&](long t0, long t1, int) {
      for (long t = t0; t < t1; ++t) {
        float* tile = tiles_.data() + t * kTile * ncols_;
        const long r0 = t * kTile, m = std::min(kTile, nv_ - r0);
        for (long j = 0; j < ncols_; ++j) {
          const double* src = j < kw_ ? W.data() + j * nv_ + r0 : Psi.data() + (j - kw_) * nv_ + r0;
          float* dst = tile + j * kTile;
          float* col = cols_.data() + j * nv_ + r0;
          for (long i = 0; i < m; ++i) dst[i] = col[i] = static_cast<float>(src[i]);
          for (long i = m; i < kTile; ++i) dst[i] = 0.0f;
        }
      }
    });
    V_.resize(nv_, 3);
    set_pose(cage_.V);
  }  ///< starts at the rest pose

  /// Full re-pose from a #C×3 cage pose (ignored when the shape is wrong).
  void set_pose(const Eigen::MatrixXd& C_posed) {
    if (!binding_detail::same_shape(C_posed, nc_, 3)) return;
    C_ = C_posed;
    terms_ = deformation_terms(kind_, cage_, C_, params_);
    plain_ = plain_coefficients(terms_, ncols_);
    if (!plain_) S_.resize(nv_, 3 * static_cast<long>(terms_.size()));
    std::vector<double> coef;  // every term's K rows, 3 per row, term after term
    for (const DeformationTerm& t : terms_)
      for (long j = 0; j < t.K.rows(); ++j)
        for (int d = 0; d < 3; ++d) coef.push_back(t.K(j, d));
    parallel_blocks(ntiles_, 64, threads_, Progress{}, [&](long t0, long t1, int) {
      for (long t = t0; t < t1; ++t) pose_tile(t, coef.data());
    });
  }

  /// Only the listed cage vertices changed (their new positions are read from C_posed): the columns
  /// whose local coefficients (K rows) changed are added, O(#V × changed columns): the moved handles'
  /// and, for the types with face terms, their faces'. Terms whose global factor changed (Somigliana's
  /// fitted similarity) cost one more pass over the kept sums.
  void move_handles(const std::vector<int>& moved, const Eigen::MatrixXd& C_posed) {
    if (!binding_detail::same_shape(C_posed, nc_, 3)) return;
    bool any = false;
    for (int j : moved) {
      if (j < 0 || j >= nc_ || C_posed.row(j) == C_.row(j)) continue;
      C_.row(j) = C_posed.row(j);
      any = true;
    }
    if (!any) return;
    std::vector<DeformationTerm> next = deformation_terms(kind_, cage_, C_, params_);
    if (next.size() != terms_.size()) return set_pose(Eigen::MatrixXd(C_));
    // Per term, the changed K rows as (column, ΔK).
    std::vector<std::vector<long>> cols(next.size());
    std::vector<std::vector<double>> coef(next.size());
    long changed = 0;
    bool global = false;
    for (size_t t = 0; t < next.size(); ++t) {
      const DeformationTerm &a = terms_[t], &b = next[t];
      if (a.begin != b.begin || a.K.rows() != b.K.rows()) return set_pose(Eigen::MatrixXd(C_));
      global = global || a.M != b.M;
      for (long j = 0; j < b.K.rows(); ++j) {
        if (b.K.row(j) == a.K.row(j)) continue;
        cols[t].push_back(b.begin + j);
        for (int d = 0; d < 3; ++d) coef[t].push_back(b.K(j, d) - a.K(j, d));
      }
      changed += static_cast<long>(cols[t].size());
    }
    // Most columns changed (Somigliana's bulging follows the whole pose): a re-pose reads them faster.
    if (3 * changed > ncols_) return set_pose(Eigen::MatrixXd(C_));
    terms_ = std::move(next);
    if (changed == 0 && !global) return;
    // A few columns: read them whole from the column-major copy (sequential, unlike the tiles).
    const long work = nv_ * (changed + (plain_ ? 0 : 3 * static_cast<long>(terms_.size())));
    const int threads = work > (plain_ ? 200000 : 1000000) ? threads_ : 1;
    if (plain_) {
      binding_detail::accumulate(cols_.data(), nv_, cols[0], coef[0], V_, true, threads);
      return;
    }
    parallel_blocks(nv_, 1024, threads, Progress{}, [&](long r0, long r1, int) { update_rows(cols, coef, r0, r1); });
  }

  /// New deformation-time parameters (coord_types.h, CoordParam::at_deform): a full re-pose.
  void set_params(const CoordParams& p) {
    params_ = p;
    set_pose(Eigen::MatrixXd(C_));
  }

  const Eigen::MatrixXd& vertices() const { return V_; }  ///< #V×3
  const Eigen::MatrixXd& cage() const { return C_; }      ///< #C×3, the current pose

 private:
  /// One tile's rows: every term's sum over its columns, into V (one identity term) or into S and then V.
  void pose_tile(long t, const double* __restrict coef) {
    const float* __restrict tile = tiles_.data() + t * kTile * ncols_;
    const long r0 = t * kTile, m = std::min(kTile, nv_ - r0);
    for (size_t g = 0; g < terms_.size(); ++g) {
      const DeformationTerm& term = terms_[g];
      alignas(64) double ax[kTile] = {}, ay[kTile] = {}, az[kTile] = {};
      for (long j = 0; j < term.K.rows(); ++j, coef += 3) {
        const float* __restrict w = tile + (term.begin + j) * kTile;
        const double cx = coef[0], cy = coef[1], cz = coef[2];
#pragma omp simd
        for (long i = 0; i < kTile; ++i) {
          const double v = static_cast<double>(w[i]);
          ax[i] += v * cx;
          ay[i] += v * cy;
          az[i] += v * cz;
        }
      }
      double* out = plain_ ? V_.data() : S_.data() + 3 * static_cast<long>(g) * nv_;
      for (long i = 0; i < m; ++i) out[r0 + i] = ax[i], out[nv_ + r0 + i] = ay[i], out[2 * nv_ + r0 + i] = az[i];
    }
    if (!plain_) combine_rows(r0, r0 + m);
  }

  /// For the rows [r0, r1): S_t += the changed columns of term t times their ΔK (cols[t], coef[t]), and
  /// V = Σ_t M_t S_t, in blocks of rows whose sums stay in registers between the two.
  void update_rows(const std::vector<std::vector<long>>& cols, const std::vector<std::vector<double>>& coef, long r0,
                   long r1) {
    constexpr long B = 512;
    for (long b0 = r0; b0 < r1; b0 += B) {
      const long m = std::min(B, r1 - b0);
      alignas(64) double vx[B] = {}, vy[B] = {}, vz[B] = {};
      for (size_t t = 0; t < terms_.size(); ++t) {
        double* S = S_.data() + 3 * static_cast<long>(t) * nv_;
        if (!cols[t].empty())
          binding_detail::accumulate_rows(cols_.data(), nv_, cols[t].data(), coef[t].data(),
                                          static_cast<long>(cols[t].size()), S, nv_, b0, b0 + m, true);
        const double* sx = S + b0;
        const double* sy = sx + nv_;
        const double* sz = sy + nv_;
        const Eigen::Matrix3d& M = terms_[t].M;
#pragma omp simd
        for (long i = 0; i < m; ++i) {
          vx[i] += M(0, 0) * sx[i] + M(0, 1) * sy[i] + M(0, 2) * sz[i];
          vy[i] += M(1, 0) * sx[i] + M(1, 1) * sy[i] + M(1, 2) * sz[i];
          vz[i] += M(2, 0) * sx[i] + M(2, 1) * sy[i] + M(2, 2) * sz[i];
        }
      }
      double* X = V_.data() + b0;
      for (long i = 0; i < m; ++i) X[i] = vx[i], X[nv_ + i] = vy[i], X[2 * nv_ + i] = vz[i];
    }
  }

  /// V(r, :) = Σ_t M_t S_t(r, :) for the rows [r0, r1).
  void combine_rows(long r0, long r1) {
    double* __restrict X = V_.data();
    double* __restrict Y = X + nv_;
    double* __restrict Z = Y + nv_;
    for (long i = r0; i < r1; ++i) X[i] = Y[i] = Z[i] = 0.0;
    for (size_t g = 0; g < terms_.size(); ++g) {
      const Eigen::Matrix3d& M = terms_[g].M;
      const double* __restrict sx = S_.data() + 3 * static_cast<long>(g) * nv_;
      const double* __restrict sy = sx + nv_;
      const double* __restrict sz = sy + nv_;
#pragma omp simd
      for (long i = r0; i < r1; ++i) {
        X[i] += M(0, 0) * sx[i] + M(0, 1) * sy[i] + M(0, 2) * sz[i];
        Y[i] += M(1, 0) * sx[i] + M(1, 1) * sy[i] + M(1, 2) * sz[i];
        Z[i] += M(2, 0) * sx[i] + M(2, 1) * sy[i] + M(2, 2) * sz[i];
      }
    }
  }

  CoordKind kind_;
  int threads_;
  Mesh cage_;  // the rest cage
  CoordParams params_;
  long nv_ = 0, nc_ = 0, kw_ = 0, ncols_ = 0, ntiles_ = 0;
  Eigen::MatrixXf tiles_;               // ntiles × (32 × ncols) floats, see above
  Eigen::MatrixXf cols_;                // #V × ncols floats, column-major (the same values), for move_handles
  Eigen::MatrixXd C_;                   // current pose
  std::vector<DeformationTerm> terms_;  // its coefficients (deformation_terms.h)
  bool plain_ = true;                   // one identity term: V is its sum
  Eigen::MatrixXd S_;                   // #V × 3·#terms: each term's sum (unless plain_)
  Eigen::MatrixXd V_;                   // current vertices
};

}  // namespace cagelab
