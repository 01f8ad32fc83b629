#include "app/state/file_browser.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

namespace cagelab::app {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string home_folder() {
  const char* h = std::getenv("HOME");
  return h && *h ? std::string(h) : std::string("/");
}

std::vector<FileFilter> mesh_filters() {
  return {{"Meshes (*.obj *.off *.ply)", {".obj", ".off", ".ply"}}, {"All files", {}}};
}
std::vector<FileFilter> weights_filters() { return {{"Weights (*.txt)", {".txt"}}, {"All files", {}}}; }
std::vector<FileFilter> animation_filters() { return {{"Animations (*.txt)", {".txt"}}, {"All files", {}}}; }
std::vector<FileFilter> camera_filters() { return {{"Cameras (*.json)", {".json"}}, {"All files", {}}}; }
std::vector<FileFilter> session_filters() { return {{"Sessions (*.cagelab)", {".cagelab"}}, {"All files", {}}}; }
std::vector<FileFilter> scene_filters() {
  return {{"Scenes (*.fbx *.gltf *.glb *.dae)", {".fbx", ".gltf", ".glb", ".dae"}}, {"All files", {}}};
}

void FileBrowser::open(const std::string& title, Kind kind, const std::string& folder, std::vector<FileFilter> filters,
                       const std::string& file_name) {
  title_ = title;
  kind_ = kind;
  filters_ = std::move(filters);
  if (filters_.empty()) filters_.push_back({"All files", {}});
  filter_ = 0;
  path_text_ = file_name;
  chosen_.clear();
  error_.clear();
  overwrite_candidate_.clear();
  std::error_code ec;
  std::string start = folder;
  if (start.empty() || !fs::is_directory(start, ec)) start = fs::current_path(ec).string();
  set_folder(start);
  open_ = true;
  popup_pending_ = true;
}

void FileBrowser::set_folder(const std::string& folder) {
  std::error_code ec;
  fs::path p = fs::absolute(folder, ec);
  if (ec) p = folder;
  p = p.lexically_normal();
  std::string s = p.string();
  if (s.size() > 1 && s.back() == '/') s.pop_back();
  folder_ = s;
  refresh();
}

bool FileBrowser::matches_filter(const std::string& name) const {
  if (filters_.empty() || filter_ < 0 || filter_ >= static_cast<int>(filters_.size())) return true;
  const auto& exts = filters_[static_cast<size_t>(filter_)].extensions;
  if (exts.empty()) return true;
  const std::string ext = lower(fs::path(name).extension().string());
  return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

void FileBrowser::refresh() {
  entries_.clear();
  error_.clear();
  std::vector<std::string> dirs, files;
  std::error_code ec;
  fs::directory_iterator it(folder_, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    error_ = "cannot list " + folder_ + ": " + ec.message();
    return;
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (!show_hidden_ && !name.empty() && name[0] == '.') continue;
    std::error_code e2;
    if (it->is_directory(e2))
      dirs.push_back(name + "/");
    else if (kind_ != Kind::ChooseFolder && matches_filter(name))
      files.push_back(name);
  }
  auto by_name = [](const std::string& a, const std::string& b) { return lower(a) < lower(b); };
  std::sort(dirs.begin(), dirs.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  entries_ = std::move(dirs);
  entries_.insert(entries_.end(), files.begin(), files.end());
}

bool FileBrowser::accept(const std::string& text_in) {
  error_.clear();
  std::string text = text_in;
  if (!text.empty() && text[0] == '~') text = home_folder() + text.substr(1);
  if (kind_ == Kind::ChooseFolder && text.empty()) text = folder_;
  if (text.empty()) {
    error_ = "type a file name or pick one";
    return false;
  }
  fs::path p(text);
  if (p.is_relative()) p = fs::path(folder_) / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (kind_ == Kind::ChooseFolder) {
    if (!fs::is_directory(p, ec)) {
      error_ = p.string() + " is not a folder";
      return false;
    }
    chosen_ = p.string();
    return true;
  }
  if (fs::is_directory(p, ec)) {
    set_folder(p.string());
    path_text_.clear();
    return false;
  }
  if (kind_ == Kind::OpenFile) {
    if (!fs::exists(p, ec)) {
      error_ = p.string() + " does not exist";
      return false;
    }
    chosen_ = p.string();
    return true;
  }
  // Saving: give the first extension of the filter when none was typed; the folder must exist.
  if (p.extension().empty() && filter_ >= 0 && filter_ < static_cast<int>(filters_.size()) &&
      !filters_[static_cast<size_t>(filter_)].extensions.empty())
    p += filters_[static_cast<size_t>(filter_)].extensions.front();
  if (!fs::is_directory(p.parent_path(), ec)) {
    error_ = "folder " + p.parent_path().string() + " does not exist";
    return false;
  }
  chosen_ = p.string();
  return true;
}

}  // namespace cagelab::app
