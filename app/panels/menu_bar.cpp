// The menu bar: File, Edit, View, Help.
#include <filesystem>

#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/state/session.h"

namespace cagelab::app {

void draw_menu_bar(AppState& s) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    using K = PendingAction::Kind;
    const bool has_both = s.has_character() && s.has_cage();
    if (ImGui::MenuItem("New session", "Ctrl+N")) request(s, {K::New});
    if (ImGui::MenuItem("Open session...")) request(s, {K::OpenDialog, FileAction::OpenSession});
    if (ImGui::MenuItem("Save session", "Ctrl+S", false, has_both)) save_session_or_ask(s);
    if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S", false, has_both))
      open_file_dialog(s, FileAction::SaveSession);
    ImGui::Separator();
    // What replaces the character or the cage asks about unsaved changes first.
    if (ImGui::MenuItem("Open character...", "Ctrl+O")) request(s, {K::OpenDialog, FileAction::OpenCharacter});
    if (ImGui::MenuItem("Open cage...")) request(s, {K::OpenDialog, FileAction::OpenCage});
    if (ImGui::MenuItem("Open scene (FBX, glTF)...")) request(s, {K::OpenDialog, FileAction::OpenScene});
    if (ImGui::MenuItem("Load weights...", nullptr, false, s.has_character() && s.has_cage()))
      open_file_dialog(s, FileAction::LoadWeights);
    if (ImGui::MenuItem("Load pose...", nullptr, false, s.has_cage())) open_file_dialog(s, FileAction::LoadPose);
    ImGui::Separator();
    if (ImGui::MenuItem("Save character...", nullptr, false, s.has_character()))
      open_file_dialog(s, FileAction::SaveCharacter);
    if (ImGui::MenuItem("Save cage...", nullptr, false, s.has_cage())) open_file_dialog(s, FileAction::SaveCage);
    if (ImGui::MenuItem("Save weights...", nullptr, false, s.scene.binding != nullptr))
      open_file_dialog(s, FileAction::SaveWeights);
    ImGui::Separator();
    if (ImGui::BeginMenu("Recent files", !s.ui.recent_files.empty())) {
      std::string chosen;
      for (const std::string& r : s.ui.recent_files) {
        const std::string label = std::filesystem::path(r).filename().string() + "##" + r;
        if (ImGui::MenuItem(label.c_str())) chosen = r;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Clear list")) s.ui.recent_files.clear();
      ImGui::EndMenu();
      if (!chosen.empty()) request(s, {K::OpenFile, FileAction::None, chosen});
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) s.ui.quit_requested = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, can_undo(s))) undo(s);
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, can_redo(s))) redo(s);
    ImGui::Separator();
    if (ImGui::MenuItem("Select all handles", "Ctrl+A", false, s.has_cage())) select_all(s);
    if (ImGui::MenuItem("Deselect all", "Esc", false, s.has_cage())) deselect_all(s);
    if (ImGui::MenuItem("Rest pose", nullptr, false, s.has_cage() && !s.ui.cage_locked)) apply(s, ResetPose{});
    ImGui::MenuItem("Lock cage", nullptr, &s.ui.cage_locked);
    ImGui::Separator();
    ImGui::MenuItem("Bind after loading", nullptr, &s.ui.auto_bind);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Left column", nullptr, &s.ui.show_left_column);
    ImGui::MenuItem("Tools", nullptr, &s.ui.show_tools);
    ImGui::MenuItem("FBX importer panel", nullptr, &s.ui.show_fbx_importer);
    ImGui::MenuItem("Animator panel", nullptr, &s.ui.show_animator);
    ImGui::Separator();
    if (ImGui::MenuItem("Frame everything", "F")) frame_all(s);
    ImGui::MenuItem("Character", nullptr, &s.view.render.draw_character);
    ImGui::MenuItem("Wireframe", "W", &s.view.render.wireframe);
    ImGui::MenuItem("Cage", nullptr, &s.view.render.draw_cage);
    ImGui::MenuItem("Handles", nullptr, &s.view.render.draw_handles);
    ImGui::MenuItem("Cage weights", "V", &s.view.render.show_weights);
    ImGui::Separator();
    draw_compare_menu(s);
    ImGui::Separator();
    ImGui::ColorEdit3("Background", s.view.render.background.data(), ImGuiColorEditFlags_NoInputs);
    if (ImGui::MenuItem("Snapshot", "P")) s.ui.snapshot_requested = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Shortcuts", "F1")) s.ui.show_help = true;
    ImGui::EndMenu();
  }
  // Status on the right of the bar: the last info message.
  if (!s.ui.status_line.empty()) {
    const float w = ImGui::CalcTextSize(s.ui.status_line.c_str()).x;
    const float x = ImGui::GetWindowWidth() - w - ImGui::GetStyle().ItemSpacing.x * 2.0f;
    if (x > ImGui::GetCursorPosX()) {
      ImGui::SetCursorPosX(x);
      ImGui::TextDisabled("%s", s.ui.status_line.c_str());
    }
  }
  ImGui::EndMainMenuBar();
}

}  // namespace cagelab::app
