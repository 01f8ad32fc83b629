#pragma once
/// Summing per-corner values of a triangle cage into per-vertex values.
///
/// A kernel computes three values per face (one per corner) into three consecutive arrays of #CF
/// doubles. Adding them into the cage vertices face by face is a chain of scattered read-modify-writes
/// that stalls on store forwarding, and gathering each vertex's corners in a loop of its own length
/// mispredicts a branch per vertex. Here the vertices are taken in groups of kLanes, each group's
/// corner lists padded to the group's largest valence with the index of a zero (sliced ELLPACK): every
/// group is a fixed number of vector gathers and adds.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace cagelab {

class CornerGather {
 public:
  static constexpr int kLanes = 8;

  CornerGather() = default;
  /// For the #CF×3 faces F of a cage with nc vertices (indices already checked).
  CornerGather(const Eigen::MatrixXi& F, long nc) : nc_(nc), zero_(static_cast<int>(3 * F.rows())) {
    const long nf = F.rows();
    std::vector<std::vector<int>> lists(static_cast<size_t>(nc));
    for (int k = 0; k < 3; ++k)
      for (long f = 0; f < nf; ++f) lists[static_cast<size_t>(F(f, k))].push_back(static_cast<int>(k * nf + f));
    const long groups = (nc + kLanes - 1) / kLanes;
    group_start_.assign(static_cast<size_t>(groups + 1), 0);
    for (long g = 0; g < groups; ++g) {
      size_t len = 0;
      for (long j = g * kLanes; j < std::min(nc, (g + 1) * kLanes); ++j)
        len = std::max(len, lists[static_cast<size_t>(j)].size());
      group_start_[static_cast<size_t>(g + 1)] = group_start_[static_cast<size_t>(g)] + static_cast<int>(len);
    }
    index_.assign(static_cast<size_t>(group_start_.back()) * kLanes, zero_);
    for (long g = 0; g < groups; ++g)
      for (long j = g * kLanes; j < std::min(nc, (g + 1) * kLanes); ++j) {
        const auto& list = lists[static_cast<size_t>(j)];
        for (size_t s = 0; s < list.size(); ++s)
          index_[(static_cast<size_t>(group_start_[static_cast<size_t>(g)]) + s) * kLanes +
                 static_cast<size_t>(j - g * kLanes)] = list[s];
      }
  }

  /// Doubles `values` must hold: the 3·#CF corner values and one more, for the padding's zero.
  long value_count() const { return static_cast<long>(zero_) + 1; }

  /// out[j] = Σ of the values of vertex j's corners, with values[k·#CF + f] the value of corner k of
  /// face f; returns Σ_j out[j]. Sets values[3·#CF], the padding, to 0 first.
  double gather(double* values, double* out) const {
    values[zero_] = 0.0;
    const long groups = static_cast<long>(group_start_.size()) - 1;
    double sum = 0;
    for (long g = 0; g < groups; ++g) {
      double acc[kLanes] = {};
      const int* idx = index_.data() + static_cast<size_t>(group_start_[static_cast<size_t>(g)]) * kLanes;
      const int len = group_start_[static_cast<size_t>(g + 1)] - group_start_[static_cast<size_t>(g)];
      for (int s = 0; s < len; ++s, idx += kLanes) {
#pragma omp simd
        for (int l = 0; l < kLanes; ++l) acc[l] += values[idx[l]];
      }
      const long j0 = g * kLanes, n = std::min<long>(kLanes, nc_ - j0);
      for (long l = 0; l < n; ++l) out[j0 + l] = acc[l], sum += acc[l];
    }
    return sum;
  }

 private:
  long nc_ = 0;
  int zero_ = 0;                  ///< index of the zero that pads the lists (3·#CF)
  std::vector<int> group_start_;  ///< group g's slots are [group_start_[g], group_start_[g + 1])
  std::vector<int> index_;        ///< slot-major, kLanes indices (k·#CF + f) per slot
};

}  // namespace cagelab
