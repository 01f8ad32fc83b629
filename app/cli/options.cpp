#include "app/cli/options.h"

#include <CLI/CLI.hpp>
#include <map>
#include <sstream>

#include "app/cli/output.h"
#include "app/io/scene_import.h"
#include "cagelab/bind.h"
#include "app/state/memory_policy.h"
#include "cagelab/cage_check.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/read_binding.h"

namespace cagelab::app {

void add_scene_options(CLI::App* cmd, SceneInput& in) {
  cmd->add_option("--mesh", in.mesh, "Character mesh (OBJ, OFF, PLY)");
  cmd->add_option("--cage", in.cage, "Cage: a closed triangle mesh around the character");
  cmd->add_option("--fbx", in.fbx,
                  "A scene file holding nodes named Character and Cage (FBX, glTF, GLB, Collada), instead of "
                  "--mesh and --cage");
  cmd->add_option("--fbx-character", in.fbx_character,
                  "With --fbx: the mesh to use as the character, by its number in `cagelab info F`")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fbx-cage", in.fbx_cage,
                  "With --fbx: the mesh to use as the cage, by its number in `cagelab info F`")
      ->check(CLI::NonNegativeNumber);
}

Status read_scene_input(const SceneInput& in, Mesh& character, Mesh& cage) {
  if (!in.fbx.empty()) {
    if (!in.mesh.empty() || !in.cage.empty()) return Status::error("give either --fbx or --mesh and --cage, not both");
    SceneChoice choice;
    choice.character = in.fbx_character;
    choice.cage = in.fbx_cage;
    return import_scene(
        in.fbx, character, cage, choice,
        " (pick them with --fbx-character N --fbx-cage N, numbered as `cagelab info " + in.fbx + "` lists them)");
  }
  if (in.fbx_character >= 0 || in.fbx_cage >= 0) return Status::error("--fbx-character and --fbx-cage need --fbx");
  if (in.mesh.empty() || in.cage.empty()) return Status::error("give --mesh and --cage (or --fbx)");
  Mesh m, c;
  Status s = read_mesh(in.mesh, m);
  if (!s) return s;
  Status sc = read_mesh(in.cage, c);
  if (!sc) return sc;
  s.warnings.insert(s.warnings.end(), sc.warnings.begin(), sc.warnings.end());
  character = std::move(m);
  cage = std::move(c);
  return s;
}

namespace {

/// "a, b or c": the names of a parameter's choices.
std::string coord_tokens_of(const CoordParam& p) {
  std::string s;
  for (int k = 0; !coord_param_choice(p, k).empty(); ++k)
    s += (k ? (coord_param_choice(p, k + 1).empty() ? " or " : ", ") : "") + coord_param_choice(p, k);
  return s;
}

/// "--grid: cells on the longest side ... (8-256, default 64; harmonic)": the range, the default and the
/// types that take the parameter, from the table.
std::string param_help(const CoordParam& p) {
  std::ostringstream o;
  if (p.choices)
    o << p.help << " (" << coord_tokens_of(p) << ", default " << coord_param_choice(p, static_cast<int>(p.fallback))
      << "; for";
  else
    o << p.help << " (" << p.min << "-" << p.max << ", default " << p.fallback << "; for";
  for (const CoordType& t : coord_types())
    if (t.takes(p.id)) o << " " << t.token;
  o << ")";
  return o.str();
}

}  // namespace

void add_bind_options(CLI::App* cmd, BindInput& in, const BindOptionsSpec& spec) {
  std::string help = "Coordinates: " + (spec.allow_none ? coord_tokens(", ") + " or none" : coord_tokens());
  if (!spec.coords_required) help += std::string(" (default ") + spec.default_token + ")";
  if (spec.weights) help += "; with --weights, the type of the file's weights";
  CLI::Option* coords = cmd->add_option("--coords", in.coords, help);
  if (spec.coords_required) coords->required();
  if (spec.weights)
    cmd->add_option("--weights", in.weights, "Weights file saved by `cagelab weights` (instead of computing)");
  add_coord_param_options(cmd, in.params);
  if (spec.threads) add_threads_option(cmd, in.threads);
}

void add_coord_param_options(CLI::App* cmd, CoordParams& params) {
  for (const CoordParam& p : coord_params()) {
    const size_t i = static_cast<size_t>(p.id);
    CLI::Option* o = cmd->add_option(std::string("--") + p.key, params.value[i], param_help(p));
    if (p.choices) {  // a name or its number
      std::map<std::string, int> names;
      for (int k = 0; !coord_param_choice(p, k).empty(); ++k) names[coord_param_choice(p, k)] = k;
      o->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
    } else {
      o->check(CLI::Range(p.min, p.max));
    }
  }
}

void add_threads_option(CLI::App* cmd, int& threads, const char* help) {
  cmd->add_option("--threads", threads, help)->check(CLI::NonNegativeNumber);
}

void add_fps_option(CLI::App* cmd, double& fps, const std::string& help) {
  cmd->add_option("--fps", fps, help)->check(CLI::PositiveNumber);
}

Status parse_coords_option(const std::string& token, CoordKind& kind, bool allow_none, const char* default_token) {
  const std::string t = token.empty() ? std::string(default_token) : token;
  CoordKind k = CoordKind::None;
  if (!parse_coord_kind(t, k) || (k == CoordKind::None && !allow_none))
    return Status::error("--coords: unknown coordinates '" + t + "' (use " +
                         (allow_none ? coord_tokens(", ") + " or none)" : coord_tokens() + ")"));
  kind = k;
  return Status::success();
}

Status parse_coords_list(const std::string& list, std::vector<CoordKind>& kinds) {
  std::vector<CoordKind> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    if (item == "all") {
      for (const CoordType& t : coord_types())
        if (std::find(out.begin(), out.end(), t.kind) == out.end()) out.push_back(t.kind);
      continue;
    }
    if (item.empty()) return Status::error("--coords: an empty entry in '" + list + "'");
    CoordKind k = CoordKind::None;
    Status s = parse_coords_option(item, k);
    if (!s) return s;
    for (CoordKind seen : out)
      if (seen == k) return Status::error(std::string("--coords: ") + coord_kind_name(k) + " is listed twice");
    out.push_back(k);
  }
  if (out.empty()) return Status::error("--coords: give at least one of " + coord_tokens() + " (or all)");
  kinds = std::move(out);
  return Status::success();
}

Status binding_warnings(const Mesh& character, const Mesh& cage, const std::string& cage_name, bool outside,
                        int threads) {
  Status s;
  if (!check_cage(cage).closed) s.warnings.push_back(cage_name + ": the cage is not closed; coordinates may be wrong");
  const long n = outside ? count_outside(character.V, cage, nullptr, threads) : 0;
  if (n > 0)
    s.warnings.push_back(cage_name + ": " + std::to_string(n) + " of " + std::to_string(character.vertex_count()) +
                         " character vertices lie outside the cage");
  return s;
}

Status compute_for_command(const BindInput& in, CoordKind kind, const Mesh& character, const Mesh& cage, Binding& out) {
  // The commands that bind keep the weights for many frames: say so now when they cannot fit.
  const std::string too_big =
      binding_memory_problem(kind, character.vertex_count(), cage.vertex_count(), cage.face_count());
  if (!too_big.empty()) return Status::error(too_big);
  BindOptions opt;
  opt.threads = in.threads;
  opt.params = in.params;
  return cagelab::bind(character, cage, kind, out, stderr_progress(std::string("binding ") + coord_kind_label(kind)),
                       opt);
}

Status bind_for_command(const BindInput& in, CoordKind kind, const Mesh& character, const Mesh& cage,
                        const std::string& cage_name, Binding& out) {
  if (in.weights.empty() && kind == CoordKind::None)
    return Status::error("--coords: give " + coord_tokens() + " or --weights W.txt");
  // Read weights were computed elsewhere: only the cage's own check applies to them.
  Status s = binding_warnings(character, cage, cage_name, in.weights.empty(), in.threads);
  if (!in.weights.empty()) {
    // --coords, when given, says which type the file holds; otherwise its shape does.
    const CoordKind hint = in.coords.empty() ? CoordKind::None : kind;
    Status r = read_binding(in.weights, character, cage, out, hint, in.threads);
    if (!r) return r;
    return s;
  }
  Status r = compute_for_command(in, kind, character, cage, out);
  if (!r) return r;
  s.warnings.insert(s.warnings.end(), r.warnings.begin(), r.warnings.end());
  return s;
}

Status bind_for_command(const BindInput& in, const Mesh& character, const Mesh& cage, const std::string& cage_name,
                        Binding& out) {
  CoordKind kind = CoordKind::None;
  Status s = parse_coords_option(in.coords, kind);
  if (!s) return s;
  return bind_for_command(in, kind, character, cage, cage_name, out);
}

}  // namespace cagelab::app
