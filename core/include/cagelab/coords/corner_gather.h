#pragma once
/// Summing per-corner values of a triangle cage into per-vertex values.
///
/// A kernel computes three values per face (one per corner) into three consecutive arrays of #CF
/// doubles. Adding them into the cage vertices face by face is a chain of scattered read-modify-writes
/// that stalls on store forwarding; gathering each vertex's corners instead reads them and writes each
/// vertex once.
#include <Eigen/Core>
#include <vector>

namespace cagelab {

class CornerGather {
 public:
  CornerGather() = default;
  /// For the #CF×3 faces F of a cage with nc vertices (indices already checked).
  CornerGather(const Eigen::MatrixXi& F, long nc) {
    const long nf = F.rows();
    start_.assign(static_cast<size_t>(nc + 1), 0);
    for (long f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) ++start_[static_cast<size_t>(F(f, k)) + 1];
    for (long j = 0; j < nc; ++j) start_[static_cast<size_t>(j + 1)] += start_[static_cast<size_t>(j)];
    corners_.resize(static_cast<size_t>(3 * nf));
    std::vector<int> next(start_.begin(), start_.end() - 1);
    for (int k = 0; k < 3; ++k)
      for (long f = 0; f < nf; ++f) corners_[static_cast<size_t>(next[static_cast<size_t>(F(f, k))]++)] = static_cast<int>(k * nf + f);
  }

  /// out[j] = Σ of the values of vertex j's corners, with values[k·#CF + f] the value of corner k of
  /// face f; returns Σ_j out[j].
  double gather(const double* values, double* out) const {
    const long nc = static_cast<long>(start_.size()) - 1;
    double sum = 0;
    for (long j = 0; j < nc; ++j) {
      double acc = 0;
      for (int i = start_[static_cast<size_t>(j)]; i < start_[static_cast<size_t>(j + 1)]; ++i)
        acc += values[corners_[static_cast<size_t>(i)]];
      out[j] = acc;
      sum += acc;
    }
    return sum;
  }

 private:
  std::vector<int> start_;    ///< vertex j's corners are corners_[start_[j] .. start_[j + 1])
  std::vector<int> corners_;  ///< k·#CF + f
};

}  // namespace cagelab
