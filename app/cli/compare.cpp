// compare: binds the character with each listed coordinate type and prints one row per type: bind
// time, weight memory, the weight metrics of cagelab/metrics.h, the rest reproduction error and, with
// --pose, how far each type's deformation is from the first type's.
#include "app/cli/cli.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/output.h"
#include "app/cli/options.h"
#include "cagelab/compare_coordinates.h"
#include "cagelab/io/read_mesh.h"

namespace cagelab::app {
namespace {

struct CompareArgs {
  SceneInput scene;
  BindInput bind;
  std::string pose;
  bool csv = false;
  bool json = false;
};

using CompareRow = CoordComparison;

/// The columns, in output order: the type, its numbers (compare_coordinates.h), its guarantees.
std::vector<std::string> columns() {
  std::vector<std::string> c = {"coords"};
  for (const ComparisonNumber& n : comparison_numbers(CompareRow{})) c.push_back(n.key);
  for (const ComparisonGuarantee& g : comparison_guarantees(coord_types()[0].kind)) c.push_back(g.key);
  return c;
}

std::string number(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// The cells of one row as text (empty pose cells without a pose).
std::vector<std::string> cells(const CompareRow& r, int digits) {
  std::vector<std::string> c = {coord_kind_name(r.kind)};
  for (const ComparisonNumber& n : comparison_numbers(r))
    c.push_back(!n.present  ? ""
                : n.integer ? std::to_string(static_cast<long long>(n.value))
                            : number(n.value, digits));
  for (const ComparisonGuarantee& g : comparison_guarantees(r.kind)) c.push_back(holds_word(g.holds));
  return c;
}

void print_csv(const std::vector<CompareRow>& rows) {
  const std::vector<std::string> kColumns = columns();
  for (size_t c = 0; c < kColumns.size(); ++c) std::cout << (c ? "," : "") << kColumns[c];
  std::cout << "\n";
  for (const CompareRow& r : rows) {
    const std::vector<std::string> v = cells(r, 9);
    for (size_t c = 0; c < v.size(); ++c) std::cout << (c ? "," : "") << v[c];
    std::cout << "\n";
  }
}

void print_table(const std::vector<CompareRow>& rows) {
  const std::vector<std::string> kColumns = columns();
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
    nlohmann::ordered_json o;
    o["coords"] = coord_kind_name(r.kind);
    for (const ComparisonNumber& n : comparison_numbers(r))
      o[n.key] = !n.present  ? nlohmann::ordered_json()
                 : n.integer ? nlohmann::ordered_json(static_cast<long long>(n.value))
                             : nlohmann::ordered_json(n.value);
    // Mean weight per distance band from the handles (NaN, written as null, for empty bands).
    o["locality_falloff_profile"] = r.metrics.locality_falloff_profile;
    for (const ComparisonGuarantee& g : comparison_guarantees(r.kind)) o[g.key] = holds_word(g.holds);
    j["rows"].push_back(std::move(o));
  }
  j["notes"] = comparison_notes(rows);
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
    print_warnings(s);
  }

  // The pair's warnings once, not once per type.
  print_warnings(binding_warnings(character, cage, a.scene.cage_name(), true, a.bind.threads));
  std::vector<CompareRow> rows;
  s = compare_coordinates(
      character, cage, kinds, has_pose ? &pose.V : nullptr,
      [&](CoordKind kind, Binding& b) { return compute_for_command(a.bind, kind, character, cage, b); }, rows);
  if (!s) return fail(s);
  print_warnings(s);

  // The notes (locality ranking, types that are not linearly precise) follow a table after a blank
  // line; beside CSV they go to stderr, and JSON holds them as "notes".
  const std::vector<std::string> notes = comparison_notes(rows);
  if (a.json) {
    print_json(rows, a, character, cage);
  } else if (a.csv) {
    print_csv(rows);
    for (const std::string& n : notes) std::cerr << "cagelab: note: " << n << "\n";
  } else {
    print_table(rows);
    if (!notes.empty()) std::cout << "\n";
    for (const std::string& n : notes) std::cout << n << "\n";
  }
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
  c->get_option("--coords")
      ->description("Comma-separated coordinate types (" + coord_tokens("", ", ") + ") or all (default)");
  c->add_option("--pose", a->pose,
                "A posed cage (same vertex count and faces as --cage): deformation differences to the first type");
  CLI::Option* csv = c->add_flag("--csv", a->csv, "Print CSV instead of a table");
  c->add_flag("--json", a->json, "Print JSON instead of a table")->excludes(csv);
  c->callback([a, &run] { run = [a] { return run_compare(*a); }; });
}

}  // namespace cagelab::app
