#include "app/panels/file_browser.h"

#include <imgui.h>
#include <imgui_stdlib.h>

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

std::string home_folder() {
  const char* h = std::getenv("HOME");
  return h && *h ? std::string(h) : std::string("/");
}

}  // namespace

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
    if (it->is_directory(e2)) dirs.push_back(name + "/");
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

bool FileBrowser::draw(const std::vector<std::string>& recent_files) {
  if (!open_) return false;
  const std::string popup_id = title_ + "##file_browser";
  if (popup_pending_) {
    ImGui::OpenPopup(popup_id.c_str());
    popup_pending_ = false;
  }
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(ImVec2(std::min(720.0f, vp->WorkSize.x * 0.9f), std::min(520.0f, vp->WorkSize.y * 0.85f)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
                          ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool still_open = true;
  bool done = false;
  if (!ImGui::BeginPopupModal(popup_id.c_str(), &still_open)) {
    if (!still_open) open_ = false;
    return false;
  }
  // Folder line: parent, home, the folder's path.
  if (ImGui::Button("Up")) set_folder(fs::path(folder_).parent_path().string());
  ImGui::SameLine();
  if (ImGui::Button("Home")) set_folder(home_folder());
  ImGui::SameLine();
  if (ImGui::Checkbox("Hidden", &show_hidden_)) refresh();
  ImGui::SameLine();
  std::string folder_text = folder_;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##folder", &folder_text, ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::error_code ec;
    if (fs::is_directory(folder_text, ec)) set_folder(folder_text);
    else error_ = folder_text + " is not a folder";
  }

  const float footer = ImGui::GetFrameHeightWithSpacing() * 3.2f;
  const bool has_recent = !recent_files.empty() && kind_ == Kind::OpenFile;
  if (has_recent) {
    ImGui::BeginChild("##recent", ImVec2(ImGui::GetContentRegionAvail().x * 0.3f, -footer), true);
    ImGui::TextDisabled("Recent");
    for (const std::string& r : recent_files) {
      const std::string name = fs::path(r).filename().string();
      if (ImGui::Selectable((name + "##" + r).c_str())) {
        set_folder(fs::path(r).parent_path().string());
        path_text_ = name;
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
    }
    ImGui::EndChild();
    ImGui::SameLine();
  }
  ImGui::BeginChild("##listing", ImVec2(0, -footer), true);
  std::string enter;
  for (const std::string& e : entries_) {
    const bool is_dir = !e.empty() && e.back() == '/';
    const bool selected = !is_dir && e == path_text_;
    if (is_dir) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.55f, 0.75f, 1.0f, 1.0f));
    if (ImGui::Selectable(e.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      if (is_dir) {
        enter = e;  // one click opens a folder
      } else {
        path_text_ = e;
        if (ImGui::IsMouseDoubleClicked(0)) done = accept(path_text_);
      }
    }
    if (is_dir) ImGui::PopStyleColor();
  }
  if (entries_.empty()) ImGui::TextDisabled(kind_ == Kind::ChooseFolder ? "(no sub-folders)" : "(no matching files)");
  ImGui::EndChild();
  if (!enter.empty()) set_folder((fs::path(folder_) / enter.substr(0, enter.size() - 1)).string());

  // Path box and filter.
  const float filter_width = 220.0f;
  ImGui::SetNextItemWidth(-filter_width - ImGui::GetStyle().ItemSpacing.x);
  const char* hint = kind_ == Kind::ChooseFolder ? "folder (empty: this one)" : "file name or path";
  if (ImGui::InputTextWithHint("##path", hint, &path_text_, ImGuiInputTextFlags_EnterReturnsTrue))
    done = accept(path_text_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(filter_width);
  if (kind_ != Kind::ChooseFolder &&
      ImGui::BeginCombo("##filter", filters_[static_cast<size_t>(filter_)].label.c_str())) {
    for (int i = 0; i < static_cast<int>(filters_.size()); ++i)
      if (ImGui::Selectable(filters_[static_cast<size_t>(i)].label.c_str(), i == filter_)) {
        filter_ = i;
        refresh();
      }
    ImGui::EndCombo();
  }
  if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
  else
    ImGui::TextDisabled("%s", folder_.c_str());

  const char* ok_label = kind_ == Kind::SaveFile ? "Save" : kind_ == Kind::ChooseFolder ? "Choose" : "Open";
  if (ImGui::Button(ok_label, ImVec2(100, 0))) done = accept(path_text_);
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
    open_ = false;
    ImGui::CloseCurrentPopup();
  }

  // Saving over an existing file asks first.
  if (done && kind_ == Kind::SaveFile) {
    std::error_code ec;
    if (fs::exists(chosen_, ec) && overwrite_candidate_ != chosen_) {
      overwrite_candidate_ = chosen_;
      done = false;
      ImGui::OpenPopup("Replace?##file_browser");
    }
  }
  if (ImGui::BeginPopupModal("Replace?##file_browser", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s already exists. Replace it?", overwrite_candidate_.c_str());
    if (ImGui::Button("Replace", ImVec2(100, 0))) {
      chosen_ = overwrite_candidate_;
      done = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) {
      overwrite_candidate_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (done) {
    open_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  if (!still_open) open_ = false;
  return done;
}

}  // namespace cagelab::app
