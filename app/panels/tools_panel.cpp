// Tools sidebar: the four modes (the active one marked), cage lock, undo / redo, selection, camera
// save / load / copy / paste, snapshots.
#include <filesystem>

#include "app/state/commands.h"
#include "app/panels/panels.h"

namespace cagelab::app {

namespace {

void mode_button(AppState& s, Mode m, const char* label, const char* key, Mode effective) {
  const bool active = s.ui.mode == m;
  const bool temporary = effective == m && !active;
  if (active)
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.85f, 0.45f, 0.10f, 1.0f));
  else if (temporary)
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.55f, 0.35f, 0.15f, 1.0f));
  char text[64];
  snprintf(text, sizeof text, "%s%s (%s)", active ? "> " : "", label, key);
  if (ImGui::Button(text, ImVec2(-1, 0))) s.ui.mode = m;
  if (active || temporary) ImGui::PopStyleColor();
}

/// Pins on the character: their count, Clear, what holds still and how stiff the cage is.
void draw_pin_tools(AppState& s) {
  if (s.ui.mode != Mode::Pin && s.document.pins.empty()) return;
  ImGui::TextDisabled("Pins: %zu", s.document.pins.size());
  ImGui::SameLine();
  ImGui::BeginDisabled(s.document.pins.empty());
  if (ImGui::SmallButton("Clear##pins")) clear_pins(s);
  ImGui::EndDisabled();
  PinSettings& p = s.ui.pins;
  ImGui::Checkbox("Hold selected handles", &p.hold_selection);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The selected cage vertices stay put while a pin is dragged");
  int prior = p.arap ? 0 : 1;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##pin prior", &prior, "Rigid cage (ARAP)\0Smooth cage (Laplacian)\0")) p.arap = prior == 0;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("How the cage keeps its shape where no pin pulls: as rigid as it can, or smooth");
  float stiffness = static_cast<float>(p.stiffness);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat("##pin stiffness", &stiffness, 1e-5f, 1e-1f, "stiffness %.0e", ImGuiSliderFlags_Logarithmic))
    p.stiffness = static_cast<double>(stiffness);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Lower follows the pins more closely; higher keeps the cage's shape");
}

}  // namespace

void draw_tools_panel(AppState& s) {
  ImGui::TextDisabled("Mode");
  const Mode effective = s.ui.drag.active ? s.ui.drag.mode : s.ui.mode;
  mode_button(s, Mode::Camera, "Camera", "C", effective);
  mode_button(s, Mode::Select, "Select", "S", effective);
  mode_button(s, Mode::Deselect, "Deselect", "R", effective);
  mode_button(s, Mode::Deform, "Deform", "D", effective);
  mode_button(s, Mode::Pin, "Pin", "H", effective);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Pose by the character: pin points on it and drag them; the cage follows");
  ImGui::Checkbox("Lock cage", &s.ui.cage_locked);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("While locked, nothing moves the cage");
  draw_pin_tools(s);

  ImGui::Separator();
  ImGui::BeginDisabled(!can_undo(s));
  if (ImGui::Button("Undo")) undo(s);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!can_redo(s));
  if (ImGui::Button("Redo")) redo(s);
  ImGui::EndDisabled();

  ImGui::Separator();
  const std::vector<int> sel = selected_handles(s);
  ImGui::TextDisabled("Selection: %zu of %ld", sel.size(), s.cage_vertex_count());
  if (ImGui::Button("All")) select_all(s);
  ImGui::SameLine();
  if (ImGui::Button("None")) deselect_all(s);
  if (sel.size() == 1) {
    // "Set coords": type the position of the one selected handle.
    double p[3] = {s.document.cage_pose(sel[0], 0), s.document.cage_pose(sel[0], 1), s.document.cage_pose(sel[0], 2)};
    ImGui::Text("Handle %d", sel[0]);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputScalarN("##position", ImGuiDataType_Double, p, 3, nullptr, nullptr, "%.4g",
                            ImGuiInputTextFlags_EnterReturnsTrue)) {
      SetHandlePositions cmd;
      cmd.handles = sel;
      cmd.positions = Eigen::RowVector3d(p[0], p[1], p[2]);
      if (!apply(s, cmd)) report(s, MessageLevel::Info, s.ui.cage_locked ? "the cage is locked" : "position refused");
    }
  }

  ImGui::Separator();
  ImGui::TextDisabled("Camera");
  if (ImGui::Button("Frame (F)", ImVec2(-1, 0))) frame_all(s);
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float quarter = (ImGui::GetContentRegionAvail().x - 3.0f * spacing) / 4.0f;
  const float half = (ImGui::GetContentRegionAvail().x - spacing) / 2.0f;
  if (ImGui::Button("Save", ImVec2(quarter, 0))) {
    s.view.saved_camera = s.view.camera;
    report(s, MessageLevel::Info, "camera saved (Load brings it back)");
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.view.saved_camera);
  if (ImGui::Button("Load", ImVec2(quarter, 0))) {
    const double radius = s.view.camera.scene_radius;
    const glm::dvec3 centre = s.view.camera.scene_centre;
    s.view.camera = *s.view.saved_camera;
    s.view.camera.scene_radius = radius;
    s.view.camera.scene_centre = centre;
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Copy", ImVec2(quarter, 0))) {
    ImGui::SetClipboardText(camera_text(s).c_str());
    report(s, MessageLevel::Info, "camera copied to the clipboard");
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Paste it in another CageLab window for the same view");
  ImGui::SameLine();
  if (ImGui::Button("Paste", ImVec2(quarter, 0))) {
    const char* t = ImGui::GetClipboardText();
    paste_camera(s, t ? t : "");
  }
  if (ImGui::Button("Save file...", ImVec2(half, 0))) open_file_dialog(s, FileAction::SaveCamera);
  ImGui::SameLine();
  if (ImGui::Button("Load file...", ImVec2(half, 0))) open_file_dialog(s, FileAction::LoadCamera);

  ImGui::Separator();
  ImGui::TextDisabled("Snapshot");
  if (ImGui::Button("Snapshot (P)", ImVec2(-1, 0))) s.ui.snapshot_requested = true;
  ImGui::RadioButton("x1", &s.ui.snapshot.scale, 1);
  ImGui::SameLine();
  ImGui::RadioButton("x2", &s.ui.snapshot.scale, 2);
  ImGui::SameLine();
  ImGui::RadioButton("x4", &s.ui.snapshot.scale, 4);
  ImGui::Checkbox("Transparent", &s.ui.snapshot.transparent);
  if (ImGui::Button("Folder...")) open_file_dialog(s, FileAction::SnapshotFolder);
  ImGui::SameLine();
  std::error_code ec;
  const std::string folder = std::filesystem::absolute(s.ui.snapshot.folder, ec).lexically_normal().string();
  const std::string leaf = std::filesystem::path(folder).filename().string();
  ImGui::TextDisabled("%s", (leaf.empty() ? folder : leaf).c_str());
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", folder.c_str());
  if (!s.ui.last_snapshot.empty()) {
    ImGui::TextDisabled("%s", std::filesystem::path(s.ui.last_snapshot).filename().string().c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.ui.last_snapshot.c_str());
  }
}

}  // namespace cagelab::app
