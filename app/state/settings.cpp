#include "app/state/settings.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cagelab/io/atomic_write.h"

namespace cagelab::app {

namespace fs = std::filesystem;
using nlohmann::json;

std::string config_folder() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) return (fs::path(xdg) / "cagelab").string();
  const char* home = std::getenv("HOME");
  if (home && *home) return (fs::path(home) / ".config" / "cagelab").string();
  return "";
}

std::string settings_to_json(const AppState& s) {
  const auto& r = s.view.render;
  json j;
  j["cagelab_settings"] = 1;
  j["recent_files"] = s.ui.recent_files;
  j["snapshot"] = {
      {"folder", s.ui.snapshot.folder}, {"scale", s.ui.snapshot.scale}, {"transparent", s.ui.snapshot.transparent}};
  j["panels"] = {{"left_column", s.ui.show_left_column},
                 {"tools", s.ui.show_tools},
                 {"fbx_importer", s.ui.show_fbx_importer},
                 {"animator", s.ui.show_animator}};
  j["view"] = {{"background", r.background},
               {"character_colour", r.character_colour},
               {"shading", r.shading == render::Shading::None   ? "none"
                           : r.shading == render::Shading::Flat ? "flat"
                                                                : "smooth"},
               {"handle_size_percent", s.view.handle_size_percent},
               {"auto_bind", s.ui.auto_bind}};
  return j.dump(2) + "\n";
}

namespace {

template <typename T, typename Check>
void read_value(const json& j, const char* key, T& out, Check ok, std::vector<std::string>& warnings) {
  if (!j.is_object() || !j.contains(key)) return;
  try {
    T v = j.at(key).get<T>();
    if (ok(v))
      out = v;
    else
      warnings.push_back(std::string("\"") + key + "\" out of range, ignored");
  } catch (const std::exception&) {
    warnings.push_back(std::string("\"") + key + "\" has the wrong type, ignored");
  }
}

bool unit_colour(const std::array<float, 3>& c) {
  for (float x : c)
    if (!(x >= 0.0f && x <= 1.0f)) return false;
  return true;
}

}  // namespace

Status settings_from_json(const std::string& text, const std::string& name, AppState& s) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::error(name + ": not a settings file (expected a JSON object)");
  std::vector<std::string> w;
  auto any = [](const auto&) { return true; };
  std::vector<std::string> recent;
  read_value(
      j, "recent_files", recent, [](const std::vector<std::string>& v) { return v.size() <= 64; }, w);
  s.ui.recent_files.clear();
  for (const auto& r : recent)
    if (!r.empty() && r.size() < 4096) s.ui.recent_files.push_back(r);
  if (s.ui.recent_files.size() > 12) s.ui.recent_files.resize(12);
  if (j.contains("snapshot")) {
    const json& sn = j["snapshot"];
    read_value(
        sn, "folder", s.ui.snapshot.folder, [](const std::string& f) { return !f.empty() && f.size() < 4096; }, w);
    read_value(
        sn, "scale", s.ui.snapshot.scale, [](int v) { return v == 1 || v == 2 || v == 4; }, w);
    read_value(sn, "transparent", s.ui.snapshot.transparent, any, w);
  }
  if (j.contains("panels")) {
    const json& p = j["panels"];
    read_value(p, "left_column", s.ui.show_left_column, any, w);
    read_value(p, "tools", s.ui.show_tools, any, w);
    read_value(p, "fbx_importer", s.ui.show_fbx_importer, any, w);
    read_value(p, "animator", s.ui.show_animator, any, w);
  }
  if (j.contains("view")) {
    const json& v = j["view"];
    auto& r = s.view.render;
    read_value(v, "background", r.background, unit_colour, w);
    read_value(v, "character_colour", r.character_colour, unit_colour, w);
    std::string shading;
    read_value(
        v, "shading", shading, [](const std::string& x) { return x == "none" || x == "flat" || x == "smooth"; }, w);
    if (shading == "none")
      r.shading = render::Shading::None;
    else if (shading == "flat")
      r.shading = render::Shading::Flat;
    else if (shading == "smooth")
      r.shading = render::Shading::Smooth;
    read_value(
        v, "handle_size_percent", s.view.handle_size_percent, [](double x) { return x >= 0.05 && x <= 10.0; }, w);
    read_value(v, "auto_bind", s.ui.auto_bind, any, w);
  }
  Status st;
  for (auto& m : w) st.warnings.push_back(name + ": " + m);
  return st;
}

Status load_settings(const std::string& folder, AppState& s) {
  if (folder.empty()) return Status::success();
  const fs::path p = fs::path(folder) / "settings.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) return Status::success();
  std::ifstream in(p, std::ios::binary);
  if (!in) return Status::error(p.string() + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (1u << 20)) return Status::error(p.string() + ": too large for a settings file");
  return settings_from_json(ss.str(), p.string(), s);
}

Status save_settings(const std::string& folder, const AppState& s) {
  if (folder.empty()) return Status::success();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Status::error(folder + ": cannot create the config folder (" + ec.message() + ")");
  return write_file_atomically((fs::path(folder) / "settings.json").string(), settings_to_json(s));
}

}  // namespace cagelab::app
