#pragma once
/// compare_coordinates(): binds a character with several coordinate types and measures every binding
/// the same way (metrics.h): bind time, weight memory, the weight metrics, the rest reproduction error
/// and, for a posed cage, how far each type's deformation is from the first type's. `cagelab compare`
/// and the Python module print and return these rows.
///
///   std::vector<CoordComparison> rows;
///   Status s = compare_coordinates(character, cage, {CoordKind::MeanValue, CoordKind::Green}, &C_posed,
///                                  [&](CoordKind k, Binding& b) { return bind(character, cage, k, b); }, rows);
///   for (const ComparisonNumber& n : comparison_numbers(rows[0])) ...   // "min_weight", ...
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "binding.h"
#include "coord_types.h"
#include "mesh.h"
#include "metrics.h"
#include "status.h"

namespace cagelab {

/// The measures of one coordinate type's binding.
struct CoordComparison {
  CoordKind kind = CoordKind::None;
  double bind_seconds = 0;     ///< wall-clock time of the bind
  long long weight_bytes = 0;  ///< memory of W and Psi
  WeightMetrics metrics;       ///< weight_metrics() of W
  double rest_error = 0;       ///< rest_error() of the deformation by the rest cage
  bool has_pose = false;
  DeformationDifference pose;  ///< deformation by the posed cage against the first type's
};

/// How compare_coordinates binds the character with one type (e.g. bind() with progress and options).
using BindKindFn = std::function<Status(CoordKind kind, Binding& out)>;

/// Binds the character (V #V×3, F #F×3) to the cage (#C×3, #CF×3) with each of `kinds` through
/// `bind_kind` and measures each binding; `C_posed` (#C×3, or nullptr) is a pose of the cage. Fails,
/// leaving `out` untouched, on a pose of another shape or when a bind fails (the message starts with
/// the type's token: "harmonic: cancelled"). The binds' warnings come back prefixed the same way.
inline Status compare_coordinates(const Mesh& character, const Mesh& cage, const std::vector<CoordKind>& kinds,
                                  const Eigen::MatrixXd* C_posed, const BindKindFn& bind_kind,
                                  std::vector<CoordComparison>& out) {
  if (C_posed && (C_posed->rows() != cage.V.rows() || C_posed->cols() != 3))
    return Status::error("compare: the pose has " + std::to_string(C_posed->rows()) + " vertices but the cage has " +
                         std::to_string(cage.V.rows()));
  Status result;
  std::vector<CoordComparison> rows;
  const double diag = bbox_diagonal(character.V);
  Eigen::MatrixXd first_posed;
  for (CoordKind kind : kinds) {
    CoordComparison row;
    row.kind = kind;
    Binding b;
    const auto t0 = std::chrono::steady_clock::now();
    Status s = bind_kind(kind, b);
    row.bind_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string token = coord_kind_name(kind);
    if (!s) return Status::error(token + ": " + s.message);
    for (const std::string& w : s.warnings) result.warnings.push_back(token + ": " + w);
    row.weight_bytes = static_cast<long long>(b.W().size() + b.Psi().size()) * static_cast<long long>(sizeof(double));
    row.metrics = weight_metrics(character.V, character.F, cage.V, Eigen::MatrixXd(b.weight_fields()));
    row.rest_error = rest_error(character.V, b.deform(cage.V));
    if (C_posed) {
      const Eigen::MatrixXd posed = b.deform(*C_posed);
      if (rows.empty()) first_posed = posed;
      row.has_pose = true;
      row.pose = deformation_difference(posed, first_posed, diag);
    }
    rows.push_back(std::move(row));
  }
  out = std::move(rows);
  return result;
}

/// One number of a comparison row, by the name `cagelab compare` gives its column.
struct ComparisonNumber {
  const char* key;
  double value;
  bool integer;  ///< a count (weight_bytes)
  bool present;  ///< false for the pose columns without a pose
};

/// The numbers of a row in the command line's column order (the falloff profile, a list, is apart:
/// row.metrics.locality_falloff_profile).
inline std::vector<ComparisonNumber> comparison_numbers(const CoordComparison& r) {
  const WeightMetrics& m = r.metrics;
  return {{"bind_seconds", r.bind_seconds, false, true},
          {"weight_bytes", static_cast<double>(r.weight_bytes), true, true},
          {"min_weight", m.min_weight, false, true},
          {"negative_share", m.negative_share, false, true},
          {"locality_support_share", m.locality_support_share, false, true},
          {"locality_falloff_radius", m.locality_falloff_radius, false, true},
          {"locality_falloff_mean_distance", m.locality_falloff_mean_distance, false, true},
          {"smoothness_dirichlet", m.smoothness_dirichlet, false, true},
          {"rest_error", r.rest_error, false, true},
          {"pose_max_diff", r.pose.max, false, r.has_pose},
          {"pose_rms_diff", r.pose.rms, false, r.has_pose}};
}

/// What a type guarantees (coord_types.h), by the names of the comparison's last columns.
struct ComparisonGuarantee {
  const char* key;
  Holds holds;
};

inline std::array<ComparisonGuarantee, 3> comparison_guarantees(CoordKind kind) {
  const CoordType& t = coord_type(kind);
  return {
      {{"non_negative", t.non_negative}, {"linear_precision", t.linear_precision}, {"interpolating", t.interpolating}}};
}

/// What a comparison shows beyond its numbers, one sentence each: the types ranked by locality (the share
/// of vertices with weight > 0.01 per handle, most local first, with how many of the others each is more
/// local than) and the types that are not linearly precise with their rest error. Empty for no rows.
inline std::vector<std::string> comparison_notes(const std::vector<CoordComparison>& rows) {
  std::vector<std::string> notes;
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  if (rows.size() >= 2) {
    std::vector<const CoordComparison*> order;
    for (const CoordComparison& r : rows) order.push_back(&r);
    std::stable_sort(order.begin(), order.end(), [](const CoordComparison* a, const CoordComparison* b) {
      return a->metrics.locality_support_share < b->metrics.locality_support_share;
    });
    std::string line = "locality (share of vertices with weight > 0.01 per handle; lower is more local):";
    for (size_t i = 0; i < order.size(); ++i)
      line += std::string(i ? "," : "") + " " + coord_kind_name(order[i]->kind) + " " +
              num(order[i]->metrics.locality_support_share);
    notes.push_back(line);
    const CoordComparison* best = order.front();
    std::string than;
    for (size_t i = 1; i < order.size(); ++i)
      if (order[i]->metrics.locality_support_share > best->metrics.locality_support_share)
        than += std::string(than.empty() ? "" : ", ") + coord_kind_name(order[i]->kind);
    if (!than.empty())
      notes.push_back(std::string(coord_kind_name(best->kind)) + " is the most local: more than " + than);
  }
  for (const CoordComparison& r : rows)
    if (coord_type(r.kind).linear_precision == Holds::No && !coord_type(r.kind).face_terms)
      notes.push_back(std::string(coord_kind_name(r.kind)) +
                      " is not linearly precise: it does not reproduce the character at rest (rest_error " +
                      num(r.rest_error) + " of the bounding box diagonal)");
  return notes;
}

}  // namespace cagelab
