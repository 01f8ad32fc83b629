#include "app/io/session_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cagelab/io/atomic_write.h"
#include "cagelab/unit_quaternion.h"
#include "cagelab/value_limits.h"

namespace cagelab::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kSessionVersion = 1;

// ---- writing ----

/// {"path": relative to the session folder when there is one, "absolute": the absolute path}.
json file_ref(const std::string& path, const std::string& session_folder) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec).lexically_normal();
  json j;
  std::string shown = abs.string();
  if (!session_folder.empty()) {
    const fs::path folder = fs::absolute(session_folder, ec).lexically_normal();
    const fs::path rel = abs.lexically_relative(folder);
    if (!rel.empty()) shown = rel.string();
  }
  j["path"] = shown;
  j["absolute"] = abs.string();
  return j;
}

json matrix_rows(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) rows.push_back({M(i, 0), M(i, 1), M(i, 2)});
  return rows;
}

// The view options a session keeps, by key: the reader and the writer share these tables.
using render::RenderOptions;
struct FlagOption {
  const char* key;
  bool RenderOptions::*member;
};
constexpr FlagOption kFlagOptions[] = {
    {"draw_character", &RenderOptions::draw_character},
    {"wireframe", &RenderOptions::wireframe},
    {"show_weights", &RenderOptions::show_weights},
    {"show_negative", &RenderOptions::show_negative},
    {"draw_cage", &RenderOptions::draw_cage},
    {"draw_handles", &RenderOptions::draw_handles},
    {"cull_back_faces", &RenderOptions::cull_back_faces},
};
struct ColourOption {
  const char* key;
  std::array<float, 3> RenderOptions::*member;
};
constexpr ColourOption kColourOptions[] = {
    {"character_colour", &RenderOptions::character_colour},
    {"wireframe_colour", &RenderOptions::wireframe_colour},
    {"negative_colour", &RenderOptions::negative_colour},
    {"handle_colour", &RenderOptions::handle_colour},
    {"selected_handle_colour", &RenderOptions::selected_handle_colour},
    {"background", &RenderOptions::background},
};

const char* shading_name(render::Shading s) {
  switch (s) {
    case render::Shading::None:
      return "none";
    case render::Shading::Flat:
      return "flat";
    default:
      return "smooth";
  }
}

// ---- reading: every value is checked where it is taken; the first problem ends the read ----

/// A problem at a place in the document, e.g. `"pose"[3][1]: expected a number`.
struct SessionError {
  std::string message;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw SessionError{where.empty() ? what : where + ": " + what};
}

std::string key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? "\"" + key + "\"" : parent + ".\"" + key + "\"";
}

std::string index_path(const std::string& parent, size_t i) { return parent + "[" + std::to_string(i) + "]"; }

const json& member(const json& obj, const std::string& where, const char* key) {
  if (!obj.is_object()) fail(where, "expected an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(where, std::string("missing \"") + key + "\"");
  return *it;
}

const json* optional_member(const json& obj, const std::string& where, const char* key) {
  if (!obj.is_object()) fail(where, "expected an object");
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) fail(where, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(where, "the number is not finite");
  return v;
}

double number_in(const json& j, const std::string& where, double lo, double hi) {
  const double v = number(j, where);
  if (v < lo || v > hi) fail(where, "out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
  return v;
}

long integer_in(const json& j, const std::string& where, long lo, long hi) {
  if (!j.is_number_integer()) fail(where, "expected a whole number");
  if (j.is_number_unsigned() ? j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi) : j.get<std::int64_t>() > hi)
    fail(where, "out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
  const long v = static_cast<long>(j.get<std::int64_t>());
  if (v < lo) fail(where, "out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
  return v;
}

bool boolean(const json& j, const std::string& where) {
  if (!j.is_boolean()) fail(where, "expected true or false");
  return j.get<bool>();
}

const std::string& text(const json& j, const std::string& where) {
  if (!j.is_string()) fail(where, "expected a string");
  return j.get_ref<const std::string&>();
}

const json& array_of(const json& j, const std::string& where, size_t n) {
  if (!j.is_array()) fail(where, "expected an array");
  if (n != 0 && j.size() != n)
    fail(where, "expected " + std::to_string(n) + " values, found " + std::to_string(j.size()));
  return j;
}

template <size_t N>
std::array<double, N> vec(const json& j, const std::string& where) {
  array_of(j, where, N);
  std::array<double, N> v{};
  for (size_t i = 0; i < N; ++i) v[i] = number(j[i], index_path(where, i));
  return v;
}

template <size_t N>
std::array<float, N> colour(const json& j, const std::string& where) {
  array_of(j, where, N);
  std::array<float, N> c{};
  for (size_t i = 0; i < N; ++i) c[i] = static_cast<float>(number_in(j[i], index_path(where, i), 0.0, 1.0));
  return c;
}

/// A #C×3 matrix of finite numbers, one [x, y, z] row per cage vertex.
Eigen::MatrixXd pose_rows(const json& j, const std::string& where, long count) {
  array_of(j, where, 0);
  if (static_cast<long>(j.size()) != count)
    fail(where, "has " + std::to_string(j.size()) + " vertices, the cage has " + std::to_string(count));
  Eigen::MatrixXd P(count, 3);
  for (long i = 0; i < count; ++i) {
    const std::string w = index_path(where, static_cast<size_t>(i));
    const json& row = array_of(j[static_cast<size_t>(i)], w, 3);
    for (int c = 0; c < 3; ++c) {
      const std::string at = index_path(w, static_cast<size_t>(c));
      P(i, c) = number(row[static_cast<size_t>(c)], at);
      if (!within_limit(P(i, c), kMaxCoordinate)) fail(at, too_large_text("", P(i, c), kMaxCoordinate));
    }
  }
  return P;
}

/// Pins on the character: [{"vertex": i, "target": [x, y, z]}, ...], distinct vertices.
std::vector<PosePin> pin_list(const json& j, const std::string& where) {
  array_of(j, where, 0);
  std::vector<PosePin> pins;
  std::vector<long> seen;
  for (size_t k = 0; k < j.size(); ++k) {
    const std::string at = index_path(where, k);
    PosePin p;
    p.vertex = integer_in(member(j[k], at, "vertex"), key_path(at, "vertex"), 0, 1L << 31);
    const std::string tw = key_path(at, "target");
    const std::array<double, 3> t = vec<3>(member(j[k], at, "target"), tw);
    for (size_t c = 0; c < 3; ++c)
      if (!within_limit(t[c], kMaxCoordinate)) fail(index_path(tw, c), too_large_text("", t[c], kMaxCoordinate));
    p.target = Eigen::RowVector3d(t[0], t[1], t[2]);
    seen.push_back(p.vertex);
    pins.push_back(p);
  }
  std::sort(seen.begin(), seen.end());
  const auto twice = std::adjacent_find(seen.begin(), seen.end());
  if (twice != seen.end()) fail(where, "vertex " + std::to_string(*twice) + " is pinned twice");
  return pins;
}

/// An [x, y, z] of finite numbers within the coordinate limit.
Eigen::RowVector3d point3(const json& j, const std::string& where) {
  const std::array<double, 3> t = vec<3>(j, where);
  for (size_t c = 0; c < 3; ++c)
    if (!within_limit(t[c], kMaxCoordinate)) fail(index_path(where, c), too_large_text("", t[c], kMaxCoordinate));
  return Eigen::RowVector3d(t[0], t[1], t[2]);
}

constexpr const char* kPivotNames[] = {"selection", "point", "cursor"};

/// "posing": the pivot, the 3D cursor, symmetry and the falloff; each member optional.
void read_posing(const json& j, SessionData& d) {
  const std::string w = "\"posing\"";
  if (!j.is_object()) fail(w, "expected an object");
  if (const json* p = optional_member(j, w, "pivot")) {
    const std::string& name = text(*p, key_path(w, "pivot"));
    const auto* end = std::end(kPivotNames);
    const auto* it = std::find(std::begin(kPivotNames), end, name);
    if (it == end) fail(key_path(w, "pivot"), "'" + name + "' is not selection, point or cursor");
    d.pivot = static_cast<int>(it - std::begin(kPivotNames));
  }
  if (const json* p = optional_member(j, w, "point")) d.pivot_point = point3(*p, key_path(w, "point"));
  if (const json* p = optional_member(j, w, "cursor")) d.cursor = point3(*p, key_path(w, "cursor"));
  if (const json* p = optional_member(j, w, "symmetry")) d.symmetry = boolean(*p, key_path(w, "symmetry"));
  if (const json* p = optional_member(j, w, "plane")) {
    const std::string pw = key_path(w, "plane");
    const Eigen::RowVector3d n = point3(member(*p, pw, "normal"), key_path(pw, "normal"));
    if (!(n.norm() > 1e-12)) fail(key_path(pw, "normal"), "the normal is zero");
    d.plane.normal = n.transpose().normalized();
    d.plane.offset = number_in(member(*p, pw, "offset"), key_path(pw, "offset"), -kMaxCoordinate, kMaxCoordinate);
  }
  if (const json* p = optional_member(j, w, "falloff"))
    d.falloff = number_in(*p, key_path(w, "falloff"), 0.0, kMaxCoordinate);
}

/// A file reference: {"path", "absolute"} or a plain path string. The path is taken relative to the
/// session folder first, then the absolute one; the first that exists wins.
std::string file_path(const json& j, const std::string& where, const std::string& session_folder, bool check_files) {
  std::vector<std::string> candidates;
  auto add = [&](const std::string& p, const std::string& w) {
    if (p.empty()) fail(w, "empty path");
    if (p.size() > 4096 || p.find('\0') != std::string::npos) fail(w, "not a path");
    fs::path path(p);
    if (path.is_relative() && !session_folder.empty()) path = fs::path(session_folder) / path;
    std::error_code ec;
    const fs::path abs = fs::absolute(path, ec);
    candidates.push_back((ec ? path : abs).lexically_normal().string());
  };
  if (j.is_string()) {
    add(text(j, where), where);
  } else {
    add(text(member(j, where, "path"), key_path(where, "path")), key_path(where, "path"));
    if (const json* a = optional_member(j, where, "absolute"))
      add(text(*a, key_path(where, "absolute")), key_path(where, "absolute"));
  }
  if (!check_files) return candidates.front();
  for (const std::string& c : candidates) {
    std::error_code ec;
    const fs::file_status st = fs::status(c, ec);
    if (fs::is_regular_file(st)) return c;
    if (fs::is_directory(st)) fail(where, c + " is a folder, not a file");
  }
  fail(where, candidates.front() + ": no such file");
}

render::Shading shading(const json& j, const std::string& where) {
  const std::string& s = text(j, where);
  if (s == "none") return render::Shading::None;
  if (s == "flat") return render::Shading::Flat;
  if (s == "smooth") return render::Shading::Smooth;
  fail(where, "'" + s + "' is not none, flat or smooth");
}

void read_view(const json& v, SessionView& out) {
  const std::string w = "\"view\"";
  if (!v.is_object()) fail(w, "expected an object");
  auto& r = out.render;
  // Every key is optional (defaults stay); a key that is present must be right.
  auto flag = [&](const char* key, bool& x) {
    if (const json* j = optional_member(v, w, key)) x = boolean(*j, key_path(w, key));
  };
  auto rgb = [&](const char* key, std::array<float, 3>& x) {
    if (const json* j = optional_member(v, w, key)) x = colour<3>(*j, key_path(w, key));
  };
  for (const FlagOption& f : kFlagOptions) flag(f.key, r.*f.member);
  for (const ColourOption& c : kColourOptions) rgb(c.key, r.*c.member);
  if (const json* j = optional_member(v, w, "shading")) r.shading = shading(*j, key_path(w, "shading"));
  if (const json* j = optional_member(v, w, "cage_colour")) r.cage_colour = colour<4>(*j, key_path(w, "cage_colour"));
  if (const json* j = optional_member(v, w, "handle_size_percent"))
    out.handle_size_percent = number_in(*j, key_path(w, "handle_size_percent"), 0.05, 10.0);
  flag("normalise_weights", out.normalise_weights);
  flag("weight_probe", out.weight_probe);
}

SessionCamera read_camera(const json& c) {
  const std::string w = "\"camera\"";
  SessionCamera cam;
  cam.target = vec<3>(member(c, w, "target"), key_path(w, "target"));
  for (size_t i = 0; i < 3; ++i)
    if (!within_limit(cam.target[i], kMaxCoordinate))
      fail(index_path(key_path(w, "target"), i), too_large_text("", cam.target[i], kMaxCoordinate));
  cam.distance = number(member(c, w, "distance"), key_path(w, "distance"));
  if (!(cam.distance > 0.0)) fail(key_path(w, "distance"), "must be positive");
  if (cam.distance > kMaxCameraDistance)
    fail(key_path(w, "distance"), too_large_text("", cam.distance, kMaxCameraDistance));
  cam.rotation = vec<4>(member(c, w, "rotation"), key_path(w, "rotation"));
  if (!unit_quaternion(cam.rotation)) fail(key_path(w, "rotation"), "not a rotation (zero quaternion)");
  if (const json* f = optional_member(c, w, "fov_y_degrees"))
    cam.fov_y_degrees = number_in(*f, key_path(w, "fov_y_degrees"), 1.0, 170.0);
  return cam;
}

SessionData read_session(const json& j, const std::string& folder, bool check_files) {
  if (!j.is_object()) fail("", "not a session (expected a JSON object)");
  const json* version = optional_member(j, "", "cagelab_session");
  if (!version) fail("", "not a CageLab session (no \"cagelab_session\")");
  if (integer_in(*version, "\"cagelab_session\"", 1, 1000000) > kSessionVersion)
    fail("\"cagelab_session\"",
         "version " + version->dump() + " is newer than this CageLab reads (" + std::to_string(kSessionVersion) + ")");
  SessionData d;
  if (const json* scene = optional_member(j, "", "scene")) {
    if (j.contains("character") || j.contains("cage"))
      fail("\"scene\"", "give either a scene or a character and a cage");
    d.scene_path = file_path(*scene, "\"scene\"", folder, check_files);
    d.scene_character = integer_in(member(*scene, "\"scene\"", "character"), "\"scene\".\"character\"", -1, 1L << 30);
    d.scene_cage = integer_in(member(*scene, "\"scene\"", "cage"), "\"scene\".\"cage\"", -1, 1L << 30);
    if (d.scene_character >= 0 && d.scene_character == d.scene_cage)
      fail("\"scene\"", "the character and the cage are the same entry");
  } else {
    d.character_path = file_path(member(j, "", "character"), "\"character\"", folder, check_files);
    d.cage_path = file_path(member(j, "", "cage"), "\"cage\"", folder, check_files);
  }
  const std::string& coords = text(member(j, "", "coords"), "\"coords\"");
  if (!parse_coord_kind(coords, d.coords)) fail("\"coords\"", "'" + coords + "' is not none, " + coord_tokens());
  // Optional (sessions written before it have the defaults): {"grid": 64, ...}, each in its range.
  if (const json* params = optional_member(j, "", "coord_params")) {
    if (!params->is_object()) fail("\"coord_params\"", "expected an object");
    for (const CoordParam& p : coord_params())
      if (const json* v = optional_member(*params, "\"coord_params\"", p.key)) {
        const std::string where = std::string("\"coord_params\".\"") + p.key + "\"";
        d.coord_params[p.id] =
            p.integer ? static_cast<double>(integer_in(*v, where, static_cast<long>(p.min), static_cast<long>(p.max)))
                      : number_in(*v, where, p.min, p.max);
      }
  }

  const long count = integer_in(member(j, "", "cage_vertex_count"), "\"cage_vertex_count\"", 4, 1L << 26);
  d.cage_pose = pose_rows(member(j, "", "pose"), "\"pose\"", count);
  if (const json* pins = optional_member(j, "", "pins")) d.pins = pin_list(*pins, "\"pins\"");
  if (const json* posing = optional_member(j, "", "posing")) read_posing(*posing, d);

  if (const json* a = optional_member(j, "", "animation")) {
    const std::string w = "\"animation\"";
    if (const json* i = optional_member(*a, w, "interpolation")) {
      const std::string& name = text(*i, key_path(w, "interpolation"));
      if (!parse_interpolation(name, d.interpolation))
        fail(key_path(w, "interpolation"), "'" + name + "' is not linear or smooth");
    }
    if (const json* t = optional_member(*a, w, "time"))
      d.animation_time = number_in(*t, key_path(w, "time"), 0.0, kMaxKeyframeTime);
    if (const json* keys = optional_member(*a, w, "keyframes")) {
      const std::string kw = key_path(w, "keyframes");
      array_of(*keys, kw, 0);
      KeyframeTrack track(count);
      for (size_t k = 0; k < keys->size(); ++k) {
        const std::string at = index_path(kw, k);
        const json& key = (*keys)[k];
        const double time = number(member(key, at, "time"), key_path(at, "time"));
        if (time > kMaxKeyframeTime) fail(key_path(at, "time"), too_large_text("", time, kMaxKeyframeTime));
        const Eigen::MatrixXd pose = pose_rows(member(key, at, "pose"), key_path(at, "pose"), count);
        const Status st = track.add(time, pose);
        if (!st) fail(at, st.message);
      }
      d.keyframes = track.keyframes();
    }
  }
  const json* camera = optional_member(j, "", "camera");
  d.has_camera = camera != nullptr;
  if (camera) d.camera = read_camera(*camera);
  if (const json* v = optional_member(j, "", "view")) read_view(*v, d.view);
  if (const json* a = optional_member(j, "", "autosave_of")) d.autosave_of = text(*a, "\"autosave_of\"");
  return d;
}

/// nlohmann's "[json.exception.parse_error.101] parse error at line 2, column 4: ..." without the tag,
/// and with the bytes it quotes from the file shown as \xNN unless they are printable ASCII.
std::string without_exception_tag(const std::string& what) {
  const size_t close = what.rfind("] ", what.find(' '));
  const std::string m =
      what.rfind("[json.exception.", 0) == 0 && close != std::string::npos ? what.substr(close + 2) : what;
  std::string out;
  for (const char ch : m) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

}  // namespace

std::string session_to_json(const SessionData& d, const std::string& session_folder) {
  json j;
  j["cagelab_session"] = kSessionVersion;
  if (!d.scene_path.empty()) {
    json s = file_ref(d.scene_path, session_folder);
    s["character"] = d.scene_character;
    s["cage"] = d.scene_cage;
    j["scene"] = s;
  } else {
    j["character"] = file_ref(d.character_path, session_folder);
    j["cage"] = file_ref(d.cage_path, session_folder);
  }
  j["coords"] = coord_kind_name(d.coords);
  json params = json::object();
  for (const CoordParam& p : coord_params()) {
    if (p.integer)
      params[p.key] = static_cast<long>(d.coord_params[p.id]);
    else
      params[p.key] = d.coord_params[p.id];
  }
  j["coord_params"] = params;
  j["cage_vertex_count"] = d.cage_pose.rows();
  j["pose"] = matrix_rows(d.cage_pose);
  if (!d.pins.empty()) {
    json pins = json::array();
    for (const PosePin& p : d.pins)
      pins.push_back({{"vertex", p.vertex}, {"target", {p.target[0], p.target[1], p.target[2]}}});
    j["pins"] = pins;
  }
  j["posing"] = {
      {"pivot", kPivotNames[std::clamp(d.pivot, 0, 2)]},
      {"point", {d.pivot_point[0], d.pivot_point[1], d.pivot_point[2]}},
      {"cursor", {d.cursor[0], d.cursor[1], d.cursor[2]}},
      {"symmetry", d.symmetry},
      {"plane", {{"normal", {d.plane.normal[0], d.plane.normal[1], d.plane.normal[2]}}, {"offset", d.plane.offset}}},
      {"falloff", d.falloff}};
  json keys = json::array();
  for (const Keyframe& k : d.keyframes) keys.push_back({{"time", k.time}, {"pose", matrix_rows(k.pose)}});
  j["animation"] = {
      {"interpolation", interpolation_name(d.interpolation)}, {"time", d.animation_time}, {"keyframes", keys}};
  const SessionCamera& c = d.camera;
  j["camera"] = {
      {"target", c.target}, {"distance", c.distance}, {"rotation", c.rotation}, {"fov_y_degrees", c.fov_y_degrees}};
  const render::RenderOptions& r = d.view.render;
  json view = {{"shading", shading_name(r.shading)},
               {"cage_colour", r.cage_colour},
               {"handle_size_percent", d.view.handle_size_percent},
               {"normalise_weights", d.view.normalise_weights},
               {"weight_probe", d.view.weight_probe}};
  for (const FlagOption& f : kFlagOptions) view[f.key] = r.*f.member;
  for (const ColourOption& c : kColourOptions) view[c.key] = r.*c.member;
  j["view"] = view;
  if (!d.autosave_of.empty()) j["autosave_of"] = d.autosave_of;
  // nlohmann writes the shortest text that reads back as the same double.
  return j.dump(1) + "\n";
}

Status session_from_json(const std::string& text, const std::string& name, const std::string& session_folder,
                         SessionData& out, bool check_files) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return Status::error(name + ": not a session: " + without_exception_tag(e.what()) + " (byte " +
                         std::to_string(e.byte) + ")");
  } catch (const std::exception& e) {
    return Status::error(name + ": not a session: " + without_exception_tag(e.what()));
  }
  try {
    out = read_session(j, session_folder, check_files);
  } catch (const SessionError& e) {
    return Status::error(name + ": " + e.message);
  } catch (const std::exception& e) {  // allocation failures and the like: still no change
    return Status::error(name + ": " + e.what());
  }
  return Status::success();
}

Status read_session_file(const std::string& path, SessionData& out) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return Status::error(path + ": no such file");
  if (fs::is_directory(st)) return Status::error(path + ": is a folder, not a session file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxSessionBytes) return Status::error(path + ": too large for a session file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::error(path + ": read error");
  const fs::path folder = fs::absolute(path, ec).parent_path();
  return session_from_json(ss.str(), path, folder.string(), out, true);
}

Status write_session_file(const std::string& path, const SessionData& d) {
  std::error_code ec;
  const fs::path folder = fs::absolute(path, ec).parent_path();
  return write_file_atomically(path, session_to_json(d, folder.string()));
}

}  // namespace cagelab::app
