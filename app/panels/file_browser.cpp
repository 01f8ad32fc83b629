// The file dialog's window (the folder listing and its state: app/state/file_browser.h).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

#include "app/panels/panels.h"
#include "app/state/file_browser.h"

namespace cagelab::app {

namespace fs = std::filesystem;

bool draw_file_browser(FileBrowser& b, const std::vector<std::string>& recent_files) {
  if (!b.open_) return false;
  const std::string popup_id = b.title_ + "##file_browser";
  if (b.popup_pending_) {
    ImGui::OpenPopup(popup_id.c_str());
    b.popup_pending_ = false;
  }
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(ImVec2(std::min(720.0f, vp->WorkSize.x * 0.9f), std::min(520.0f, vp->WorkSize.y * 0.85f)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
                          ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool still_open = true;
  bool done = false;
  if (!ImGui::BeginPopupModal(popup_id.c_str(), &still_open)) {
    if (!still_open) b.open_ = false;
    return false;
  }
  // Folder line: parent, home, the folder's path.
  if (ImGui::Button("Up")) b.set_folder(fs::path(b.folder_).parent_path().string());
  ImGui::SameLine();
  if (ImGui::Button("Home")) b.set_folder(home_folder());
  ImGui::SameLine();
  if (ImGui::Checkbox("Hidden", &b.show_hidden_)) b.refresh();
  ImGui::SameLine();
  std::string folder_text = b.folder_;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##folder", &folder_text, ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::error_code ec;
    if (fs::is_directory(folder_text, ec))
      b.set_folder(folder_text);
    else
      b.error_ = folder_text + " is not a folder";
  }

  const float footer = ImGui::GetFrameHeightWithSpacing() * 3.2f;
  const bool has_recent = !recent_files.empty() && b.kind_ == FileBrowser::Kind::OpenFile;
  if (has_recent) {
    ImGui::BeginChild("##recent", ImVec2(ImGui::GetContentRegionAvail().x * 0.3f, -footer), true);
    ImGui::TextDisabled("Recent");
    for (const std::string& r : recent_files) {
      const std::string name = fs::path(r).filename().string();
      if (ImGui::Selectable((name + "##" + r).c_str())) {
        b.set_folder(fs::path(r).parent_path().string());
        b.path_text_ = name;
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
    }
    ImGui::EndChild();
    ImGui::SameLine();
  }
  ImGui::BeginChild("##listing", ImVec2(0, -footer), true);
  std::string enter;
  for (const std::string& e : b.entries_) {
    const bool is_dir = !e.empty() && e.back() == '/';
    const bool selected = !is_dir && e == b.path_text_;
    if (is_dir) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.55f, 0.75f, 1.0f, 1.0f));
    if (ImGui::Selectable(e.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      if (is_dir) {
        enter = e;  // one click opens a folder
      } else {
        b.path_text_ = e;
        if (ImGui::IsMouseDoubleClicked(0)) done = b.accept(b.path_text_);
      }
    }
    if (is_dir) ImGui::PopStyleColor();
  }
  if (b.entries_.empty())
    ImGui::TextDisabled(b.kind_ == FileBrowser::Kind::ChooseFolder ? "(no sub-folders)" : "(no matching files)");
  ImGui::EndChild();
  if (!enter.empty()) b.set_folder((fs::path(b.folder_) / enter.substr(0, enter.size() - 1)).string());

  // Path box and filter.
  const float filter_width = 220.0f;
  ImGui::SetNextItemWidth(-filter_width - ImGui::GetStyle().ItemSpacing.x);
  const char* hint = b.kind_ == FileBrowser::Kind::ChooseFolder ? "folder (empty: this one)" : "file name or path";
  if (ImGui::InputTextWithHint("##path", hint, &b.path_text_, ImGuiInputTextFlags_EnterReturnsTrue))
    done = b.accept(b.path_text_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(filter_width);
  if (b.kind_ != FileBrowser::Kind::ChooseFolder &&
      ImGui::BeginCombo("##filter", b.filters_[static_cast<size_t>(b.filter_)].label.c_str())) {
    for (int i = 0; i < static_cast<int>(b.filters_.size()); ++i)
      if (ImGui::Selectable(b.filters_[static_cast<size_t>(i)].label.c_str(), i == b.filter_)) {
        b.filter_ = i;
        b.refresh();
      }
    ImGui::EndCombo();
  }
  if (!b.error_.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", b.error_.c_str());
  else
    ImGui::TextDisabled("%s", b.folder_.c_str());

  const char* ok_label = b.kind_ == FileBrowser::Kind::SaveFile       ? "Save"
                         : b.kind_ == FileBrowser::Kind::ChooseFolder ? "Choose"
                                                                      : "Open";
  if (ImGui::Button(ok_label, ImVec2(100, 0))) done = b.accept(b.path_text_);
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
    b.open_ = false;
    ImGui::CloseCurrentPopup();
  }

  // Saving over an existing file asks first.
  if (done && b.kind_ == FileBrowser::Kind::SaveFile) {
    std::error_code ec;
    if (fs::exists(b.chosen_, ec) && b.overwrite_candidate_ != b.chosen_) {
      b.overwrite_candidate_ = b.chosen_;
      done = false;
      ImGui::OpenPopup("Replace?##file_browser");
    }
  }
  if (ImGui::BeginPopupModal("Replace?##file_browser", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s already exists. Replace it?", b.overwrite_candidate_.c_str());
    if (ImGui::Button("Replace", ImVec2(100, 0))) {
      b.chosen_ = b.overwrite_candidate_;
      done = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) {
      b.overwrite_candidate_.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (done) {
    b.open_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  if (!still_open) b.open_ = false;
  return done;
}

}  // namespace cagelab::app
