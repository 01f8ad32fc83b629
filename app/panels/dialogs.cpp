// Modal dialogs: messages (errors and warnings), the file browser and its actions, the question a
// dropped mesh may raise (character or cage?), "Unsaved changes" (Save / Don't save / Cancel) and the
// offer to recover an autosave.
#include <filesystem>
#include <utility>

#include "app/state/animation_state.h"
#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/state/session.h"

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

const char* pending_verb(const PendingAction& a) {
  switch (a.kind) {
    case PendingAction::Kind::Quit:
      return "closing";
    case PendingAction::Kind::New:
      return "starting a new session";
    default:
      return "opening another file";
  }
}

/// "Unsaved changes" and "Recover unsaved work?": opened only while no other modal is up, so they do
/// not take turns with the message modal.
void draw_session_modals(AppState& s) {
  const bool other_modal = !s.ui.messages.empty() || s.ui.browser.is_open() || !s.ui.pending_drop.empty();
  const bool asking = s.session.pending.kind != PendingAction::Kind::None && !s.session.continue_after_save;
  if (asking && !other_modal && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    const std::string name = s.session.path.empty() ? std::string("this untitled session")
                                                    : std::filesystem::path(s.session.path).filename().string();
    ImGui::Text("Save the changes to %s before %s?", name.c_str(), pending_verb(s.session.pending));
    ImGui::TextDisabled("Your changes are lost if you don't save them.");
    const ImVec2 button(ImGui::GetFontSize() * 8.0f, 0);
    int answer = 0;
    if (ImGui::Button("Save", button) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) answer = 1;
    ImGui::SameLine();
    if (ImGui::Button("Don't save", button)) answer = 2;
    ImGui::SameLine();
    if (ImGui::Button("Cancel", button) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) answer = 3;
    if (answer != 0 || !asking) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    if (answer == 1) answer_save(s);
    if (answer == 2) answer_dont_save(s);
    if (answer == 3) answer_cancel(s);
  }

  const bool offer = !s.session.recovery_path.empty();
  if (offer && !other_modal && !asking && !ImGui::IsPopupOpen("Recover unsaved work?"))
    ImGui::OpenPopup("Recover unsaved work?");
  if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("CageLab did not close cleanly last time. An autosave of the unsaved work was kept.");
    ImGui::TextDisabled("%s", s.session.recovery_path.c_str());
    const ImVec2 button(ImGui::GetFontSize() * 8.0f, 0);
    int answer = 0;
    if (ImGui::Button("Recover", button)) answer = 1;
    ImGui::SameLine();
    if (ImGui::Button("Discard", button)) answer = 2;
    if (answer != 0 || !offer) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    if (answer == 1) recover_autosave(s);
    if (answer == 2) discard_autosave(s);
  }
}

}  // namespace

void open_file_dialog(AppState& s, FileAction action) {
  FileBrowser& b = s.ui.browser;
  using K = FileBrowser::Kind;
  const Document& d = s.document;
  switch (action) {
    case FileAction::OpenCharacter:
      b.open("Open a character", K::OpenFile, start_folder(s, d.character_path), mesh_filters());
      break;
    case FileAction::OpenCage:
      b.open("Open a cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters());
      break;
    case FileAction::OpenSecondCage:
      b.open("Open a second cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters());
      break;
    case FileAction::SaveCharacter:
      b.open("Save the character", K::SaveFile, start_folder(s, d.character_path), mesh_filters(),
             stem_with(d.character_path, "_posed.obj"));
      break;
    case FileAction::SaveCage:
      b.open("Save the cage", K::SaveFile, start_folder(s, d.cage_path), mesh_filters(),
             stem_with(d.cage_path, "_posed.obj"));
      break;
    case FileAction::LoadWeights:
      b.open("Load weights", K::OpenFile, start_folder(s, d.cage_path), weights_filters());
      break;
    case FileAction::SaveWeights:
      b.open("Save weights", K::SaveFile, start_folder(s, d.cage_path), weights_filters(),
             stem_with(d.cage_path, std::string("_") + coord_kind_name(d.coords) + "_weights.txt"));
      break;
    case FileAction::LoadCamera:
      b.open("Load a camera", K::OpenFile, b.folder(), camera_filters());
      break;
    case FileAction::SaveCamera:
      b.open("Save the camera", K::SaveFile, b.folder(), camera_filters(), "camera.json");
      break;
    case FileAction::OpenScene:
      b.open("Open a scene", K::OpenFile, b.folder(), scene_filters());
      break;
    case FileAction::LoadPose:
      b.open("Load a posed cage", K::OpenFile, start_folder(s, d.cage_path), mesh_filters());
      break;
    case FileAction::SnapshotFolder:
      b.open("Snapshot folder", K::ChooseFolder, s.ui.snapshot.folder, {});
      break;
    case FileAction::LoadAnimation:
      b.open("Load an animation", K::OpenFile, start_folder(s, s.animation.path), animation_filters());
      break;
    case FileAction::SaveAnimation:
      b.open("Save the animation", K::SaveFile, start_folder(s, s.animation.path), animation_filters(),
             s.animation.path.empty() ? stem_with(d.cage_path, "_anim.txt")
                                      : std::filesystem::path(s.animation.path).filename().string());
      break;
    case FileAction::OpenSession:
      b.open("Open a session", K::OpenFile, start_folder(s, s.session.path), session_filters());
      break;
    case FileAction::SaveSession:
      b.open("Save the session", K::SaveFile,
             start_folder(s, s.session.path.empty() ? d.character_path : s.session.path), session_filters(),
             s.session.path.empty() ? stem_with(d.character_path, ".cagelab")
                                    : std::filesystem::path(s.session.path).filename().string());
      break;
    case FileAction::None:
      return;
  }
  s.ui.browser_action = action;
}

void run_file_action(AppState& s, FileAction action, const std::string& path) {
  switch (action) {
    case FileAction::OpenCharacter:
      load_character(s, path);
      break;
    case FileAction::OpenCage:
      load_cage(s, path);
      break;
    case FileAction::OpenSecondCage:
      load_second_cage(s, path);
      break;
    case FileAction::SaveCharacter:
      save_character(s, path);
      break;
    case FileAction::SaveCage:
      save_cage(s, path);
      break;
    case FileAction::LoadWeights:
      load_weights(s, path);
      break;
    case FileAction::SaveWeights:
      save_weights(s, path);
      break;
    case FileAction::LoadCamera:
      load_camera(s, path);
      break;
    case FileAction::SaveCamera:
      save_camera(s, path);
      break;
    case FileAction::LoadPose:
      load_pose(s, path);
      break;
    case FileAction::SnapshotFolder:
      s.ui.snapshot.folder = path;
      break;
    case FileAction::LoadAnimation:
      load_animation(s, path);
      break;
    case FileAction::SaveAnimation:
      save_animation(s, path);
      break;
    case FileAction::OpenScene:
      start_scene_read(s, path);
      break;  // the FBX importer lists its meshes
    case FileAction::OpenSession:
      open_session(s, path);
      break;
    case FileAction::SaveSession:
      // Saved for the "Unsaved changes" question: what was asked about goes ahead.
      if (save_session(s, path) && s.session.continue_after_save) answer_dont_save(s);
      break;
    case FileAction::None:
      break;
  }
}

void draw_dialogs(AppState& s) {
  // File browser: first the one the state asked for.
  if (s.ui.dialog_request != FileAction::None)
    open_file_dialog(s, std::exchange(s.ui.dialog_request, FileAction::None));
  if (s.ui.browser.is_open() && draw_file_browser(s.ui.browser, s.ui.recent_files)) {
    const FileAction a = s.ui.browser_action;
    s.ui.browser_action = FileAction::None;
    run_file_action(s, a, s.ui.browser.chosen());
  }
  // "Save as" for the "Unsaved changes" question was closed without saving: nothing goes ahead.
  if (s.session.continue_after_save && !s.ui.browser.is_open()) answer_cancel(s);

  draw_session_modals(s);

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
    } else if (s.ui.messages.empty()) {  // cleared elsewhere (a script, a test)
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace cagelab::app
