// compare: binds the character with each listed coordinate type and prints one row per type: bind
// time, weight memory, the weight metrics of cagelab/metrics.h, the rest reproduction error and, with
// --pose, how far each type's deformation is from the first type's.
#include "app/cli/cli.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/output.h"
#include "app/cli/options.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/metrics.h"

namespace cagelab::app {
namespace {

int fail_message(const std::string& message) { return fail(Status::error(message)); }

struct CompareArgs {
  SceneInput scene;
  BindInput bind;
  std::string pose;
  bool csv = false;
  bool json = false;
};

struct CompareRow {
  CoordKind kind = CoordKind::None;
  double bind_seconds = 0;
  long long weight_bytes = 0;
  WeightMetrics metrics;
  double rest_error = 0;
  bool has_pose = false;
  DeformationDifference pose;
};

/// The columns, in output order; each names what it holds.
const std::vector<std::string> kColumns = {"coords",
                                           "bind_seconds",
                                           "weight_bytes",
                                           "min_weight",
                                           "negative_share",
                                           "locality_support_share",
                                           "locality_falloff_radius",
                                           "locality_falloff_mean_distance",
                                           "smoothness_dirichlet",
                                           "rest_error",
                                           "pose_max_diff",
                                           "pose_rms_diff",
                                           "non_negative",
                                           "linear_precision",
                                           "interpolating"};



std::string number(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// The cells of one row as text (empty pose cells without a pose).
std::vector<std::string> cells(const CompareRow& r, int digits) {
  const WeightMetrics& m = r.metrics;
  return {coord_kind_name(r.kind),
          number(r.bind_seconds, digits),
          std::to_string(r.weight_bytes),
          number(m.min_weight, digits),
          number(m.negative_share, digits),
          number(m.locality_support_share, digits),
          number(m.locality_falloff_radius, digits),
          number(m.locality_falloff_mean_distance, digits),
          number(m.smoothness_dirichlet, digits),
          number(r.rest_error, digits),
          r.has_pose ? number(r.pose.max, digits) : "",
          r.has_pose ? number(r.pose.rms, digits) : "",
          holds_word(coord_type(r.kind).non_negative),
          holds_word(coord_type(r.kind).linear_precision),
          holds_word(coord_type(r.kind).interpolating)};
}

void print_csv(const std::vector<CompareRow>& rows) {
  for (size_t c = 0; c < kColumns.size(); ++c) std::cout << (c ? "," : "") << kColumns[c];
  std::cout << "\n";
  for (const CompareRow& r : rows) {
    const std::vector<std::string> v = cells(r, 9);
    for (size_t c = 0; c < v.size(); ++c) std::cout << (c ? "," : "") << v[c];
    std::cout << "\n";
  }
}

void print_table(const std::vector<CompareRow>& rows) {
  std::vector<std::vector<std::string>> t;
  t.push_back(kColumns);
  for (const CompareRow& r : rows) t.push_back(cells(r, 4));
  std::vector<size_t> width(kColumns.size(), 0);
  for (const auto& row : t)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : t) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      line += c == 0 ? row[c] + pad : "  " + pad + row[c];  // names left, numbers right
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
  }
}

void print_json(const std::vector<CompareRow>& rows, const CompareArgs& a, const Mesh& character, const Mesh& cage) {
  nlohmann::ordered_json j;
  j["mesh"] = a.scene.fbx.empty() ? a.scene.mesh : a.scene.fbx;
  j["cage"] = a.scene.fbx.empty() ? a.scene.cage : a.scene.fbx;
  j["pose"] = a.pose.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(a.pose);
  j["vertices"] = character.vertex_count();
  j["cage_vertices"] = cage.vertex_count();
  j["cage_faces"] = cage.face_count();
  for (const CoordParam& p : coord_params()) j[p.key] = a.bind.params[p.id];
  j["locality_falloff_band_width"] = falloff_band_width;
  j["rows"] = nlohmann::ordered_json::array();
  for (const CompareRow& r : rows) {
    const WeightMetrics& m = r.metrics;
    nlohmann::ordered_json o;
    o["coords"] = coord_kind_name(r.kind);
    o["bind_seconds"] = r.bind_seconds;
    o["weight_bytes"] = r.weight_bytes;
    o["min_weight"] = m.min_weight;
    o["negative_share"] = m.negative_share;
    o["locality_support_share"] = m.locality_support_share;
    o["locality_falloff_radius"] = m.locality_falloff_radius;
    o["locality_falloff_mean_distance"] = m.locality_falloff_mean_distance;
    o["smoothness_dirichlet"] = m.smoothness_dirichlet;
    o["rest_error"] = r.rest_error;
    o["pose_max_diff"] = r.has_pose ? nlohmann::ordered_json(r.pose.max) : nlohmann::ordered_json();
    o["pose_rms_diff"] = r.has_pose ? nlohmann::ordered_json(r.pose.rms) : nlohmann::ordered_json();
    // Mean weight per distance band from the handles (NaN, written as null, for empty bands).
    o["locality_falloff_profile"] = m.locality_falloff_profile;
    const CoordType& t = coord_type(r.kind);
    o["non_negative"] = holds_word(t.non_negative);
    o["linear_precision"] = holds_word(t.linear_precision);
    o["interpolating"] = holds_word(t.interpolating);
    j["rows"].push_back(std::move(o));
  }
  std::cout << j.dump(2) << "\n";
}

int run_compare(const CompareArgs& a) {
  std::vector<CoordKind> kinds;
  Status s = parse_coords_list(a.bind.coords.empty() ? "all" : a.bind.coords, kinds);
  if (!s) return fail(s);
  Mesh character, cage, pose;
  s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  const bool has_pose = !a.pose.empty();
  if (has_pose) {
    s = read_mesh(a.pose, pose);
    if (!s) return fail(s);
    s = check_cage_pose(a.pose, pose, cage);
    if (!s) return fail(s);
  }

  // The pair's warnings once, not once per type.
  print_warnings(binding_warnings(character, cage, a.scene.cage_name(), true, a.bind.threads));
  const double diag = bbox_diagonal(character.V);
  std::vector<CompareRow> rows;
  Eigen::MatrixXd first_posed;
  for (CoordKind kind : kinds) {
    CompareRow row;
    row.kind = kind;
    Eigen::MatrixXd rest, posed;
    Binding b;
    auto t0 = std::chrono::steady_clock::now();
    s = compute_for_command(a.bind, kind, character, cage, b);
    row.bind_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!s) return fail_message(std::string(coord_kind_name(kind)) + ": " + s.message);
    row.weight_bytes = static_cast<long long>(b.W().size() + b.Psi().size()) * static_cast<long long>(sizeof(double));
    row.metrics = weight_metrics(character.V, character.F, cage.V, b.W());
    rest = b.deform(cage.V);
    if (has_pose) posed = b.deform(pose.V);
    for (const std::string& w : s.warnings)
      std::cerr << "cagelab: warning: " << coord_kind_name(kind) << ": " << w << "\n";
    row.rest_error = cagelab::rest_error(character.V, rest);
    if (has_pose) {
      if (rows.empty()) first_posed = posed;
      row.has_pose = true;
      row.pose = deformation_difference(posed, first_posed, diag);
    }
    rows.push_back(std::move(row));
  }

  if (a.json)
    print_json(rows, a, character, cage);
  else if (a.csv)
    print_csv(rows);
  else
    print_table(rows);
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& cli, CommandRunner& run) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = cli.add_subcommand(
      "compare",
      "Bind with several coordinate types and compare them: time, memory, sign, locality, smoothness, "
      "rest error and pose differences");
  add_scene_options(c, a->scene);
  BindOptionsSpec spec;
  spec.weights = false;
  add_bind_options(c, a->bind, spec);
  c->get_option("--coords")->description("Comma-separated coordinate types (" + coord_tokens("", ", ") + ") or all (default)");
  c->add_option("--pose", a->pose,
                "A posed cage (same vertex count and faces as --cage): deformation differences to the first type");
  CLI::Option* csv = c->add_flag("--csv", a->csv, "Print CSV instead of a table");
  c->add_flag("--json", a->json, "Print JSON instead of a table")->excludes(csv);
  c->callback([a, &run] { run = [a] { return run_compare(*a); }; });
}

}  // namespace cagelab::app
