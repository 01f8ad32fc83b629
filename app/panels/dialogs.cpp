// Modal dialogs: messages (errors and warnings), the file browser and its actions, and the question
// a dropped mesh may raise (character or cage?).
#include <filesystem>

#include "app/commands.h"
#include "app/panels/panels.h"
#include "app/scene_input.h"

namespace cagelab::app {

namespace {

std::string folder_of(const std::string& path) {
  if (path.empty()) return "";
  return std::filesystem::path(path).parent_path().string();
}

/// Where a dialog starts: next to the file it is about, else where the last dialog was.
std::string start_folder(const AppState& s, const std::string& near) {
  const std::string f = folder_of(near);
  std::error_code ec;
  if (!f.empty() && std::filesystem::is_directory(f, ec)) return f;
  return s.ui.browser.folder();
}

std::string stem_with(const std::string& path, const std::string& suffix) {
  if (path.empty()) return "untitled" + suffix;
  return std::filesystem::path(path).stem().string() + suffix;
}

}  // namespace

void open_file_dialog(AppState& s, FileAction action) {
  FileBrowser& b = s.ui.browser;
  using K = FileBrowser::Kind;
  const Document& d = s.document;
  switch (action) {
    case FileAction::OpenCharacter: b.open("Open a character", K::OpenFile, start_folder(s, d.character_path), mesh_filters()); break;
    case FileAction::OpenCage: b.open("Open a cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters()); break;
    case FileAction::OpenSecondCage:
      b.open("Open a second cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters());
      break;
    case FileAction::SaveCharacter:
      b.open("Save the character", K::SaveFile, start_folder(s, d.character_path), mesh_filters(),
             stem_with(d.character_path, "_posed.obj"));
      break;
    case FileAction::SaveCage:
      b.open("Save the cage", K::SaveFile, start_folder(s, d.cage_path), mesh_filters(), stem_with(d.cage_path, "_posed.obj"));
      break;
    case FileAction::LoadWeights: b.open("Load weights", K::OpenFile, start_folder(s, d.cage_path), weights_filters()); break;
    case FileAction::SaveWeights:
      b.open("Save weights", K::SaveFile, start_folder(s, d.cage_path), weights_filters(),
             stem_with(d.cage_path, std::string("_") + coord_kind_name(d.coords) + "_weights.txt"));
      break;
    case FileAction::LoadCamera: b.open("Load a camera", K::OpenFile, b.folder(), camera_filters()); break;
    case FileAction::SaveCamera: b.open("Save the camera", K::SaveFile, b.folder(), camera_filters(), "camera.json"); break;
    case FileAction::OpenScene: b.open("Open a scene", K::OpenFile, b.folder(), scene_filters()); break;
    case FileAction::LoadPose: b.open("Load a posed cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters()); break;
    case FileAction::SnapshotFolder: b.open("Snapshot folder", K::ChooseFolder, s.ui.snapshot.folder, {}); break;
    case FileAction::None: return;
  }
  s.ui.browser_action = action;
}

void run_file_action(AppState& s, FileAction action, const std::string& path) {
  switch (action) {
    case FileAction::OpenCharacter: load_character(s, path); break;
    case FileAction::OpenCage: load_cage(s, path); break;
    case FileAction::OpenSecondCage: load_second_cage(s, path); break;
    case FileAction::SaveCharacter: save_character(s, path); break;
    case FileAction::SaveCage: save_cage(s, path); break;
    case FileAction::LoadWeights: load_weights(s, path); break;
    case FileAction::SaveWeights: save_weights(s, path); break;
    case FileAction::LoadCamera: load_camera(s, path); break;
    case FileAction::SaveCamera: save_camera(s, path); break;
    case FileAction::LoadPose: load_pose(s, path); break;
    case FileAction::SnapshotFolder: s.ui.snapshot.folder = path; break;
    case FileAction::OpenScene: {
      SceneInput in;
      in.fbx = path;
      auto character = std::make_shared<Mesh>();
      auto cage = std::make_shared<Mesh>();
      const Status st = app::load_scene(in, *character, *cage);
      if (!st) {
        report_error(s, st.message);
        break;
      }
      if (apply(s, ReplaceScene{character, path + "#Character", cage, path + "#Cage"})) {
        add_recent_file(s, path);
        if (s.ui.auto_bind && s.document.coords != CoordKind::None) start_compute_weights(s, {s.document.coords});
      }
      break;
    }
    case FileAction::None: break;
  }
}

void draw_dialogs(AppState& s) {
  // File browser.
  if (s.ui.browser.is_open() && s.ui.browser.draw(s.ui.recent_files)) {
    const FileAction a = s.ui.browser_action;
    s.ui.browser_action = FileAction::None;
    run_file_action(s, a, s.ui.browser.chosen());
  }

  // A dropped mesh that could be either.
  if (!s.ui.pending_drop.empty() && !ImGui::IsPopupOpen("Open as?")) ImGui::OpenPopup("Open as?");
  if (ImGui::BeginPopupModal("Open as?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("Open %s as", std::filesystem::path(s.ui.pending_drop).filename().string().c_str());
    std::string path = s.ui.pending_drop;
    if (ImGui::Button("Character", ImVec2(110, 0))) {
      s.ui.pending_drop.clear();
      ImGui::CloseCurrentPopup();
      load_character(s, path);
    }
    ImGui::SameLine();
    if (ImGui::Button("Cage", ImVec2(110, 0))) {
      s.ui.pending_drop.clear();
      ImGui::CloseCurrentPopup();
      load_cage(s, path);
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(110, 0))) {
      s.ui.pending_drop.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  // Messages, one at a time.
  if (!s.ui.messages.empty() && !ImGui::IsPopupOpen("Message##modal")) ImGui::OpenPopup("Message##modal");
  ImGui::SetNextWindowSizeConstraints(ImVec2(320, 0), ImVec2(720, 600));
  if (ImGui::BeginPopupModal("Message##modal", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (!s.ui.messages.empty()) {
      const Message& m = s.ui.messages.front();
      const bool error = m.level == MessageLevel::Error;
      ImGui::TextColored(error ? ImVec4(1.0f, 0.45f, 0.4f, 1) : ImVec4(1.0f, 0.8f, 0.35f, 1), "%s",
                         error ? "Error" : "Warning");
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
      ImGui::TextUnformatted(m.text.c_str());
      ImGui::PopTextWrapPos();
      if (s.ui.messages.size() > 1) ImGui::TextDisabled("(%zu more)", s.ui.messages.size() - 1);
    }
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      if (!s.ui.messages.empty()) s.ui.messages.pop_front();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace cagelab::app
