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

/// Applies edited posing tools; a slider's drag is one undo step (UiState::tools_gesture).
void set_tools(AppState& s, const PosingTools& t, bool dragging) {
  if (dragging && s.ui.tools_gesture == 0) s.ui.tools_gesture = begin_gesture(s);
  apply(s, SetPosingTools{t}, dragging ? s.ui.tools_gesture : 0);
}

/// Posing: the pivot, the 3D cursor, typed moves, symmetry and the soft selection's falloff.
void draw_posing_tools(AppState& s) {
  PosingTools t = s.document.tools;
  ImGui::TextDisabled("Posing");
  int gizmo = static_cast<int>(s.ui.gizmo);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##gizmo", &gizmo, "Gizmo: off\0Gizmo: move (G)\0Gizmo: rotate (G)\0Gizmo: scale (G)\0"))
    s.ui.gizmo = static_cast<GizmoKind>(gizmo);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("On the selection, at the pivot: drag an axis, a plane square, a ring or the centre");
  int pivot = static_cast<int>(t.pivot);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##pivot", &pivot, "Pivot: selection centre\0Pivot: picked point\0Pivot: 3D cursor\0")) {
    t.pivot = static_cast<PosingTools::Pivot>(pivot);
    set_tools(s, t, false);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Rotations and scalings of the selection turn about this point");
  const bool picking = s.ui.place_next == UiState::Place::Pivot, placing = s.ui.place_next == UiState::Place::Cursor;
  if (ImGui::Button(picking ? "Click a point..." : "Pick pivot"))
    s.ui.place_next = picking ? UiState::Place::Nothing : UiState::Place::Pivot;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The next click on the character or a handle is the pivot (Esc cancels)");
  ImGui::SameLine();
  if (ImGui::Button(placing ? "Click a point...##c" : "Place cursor"))
    s.ui.place_next = placing ? UiState::Place::Nothing : UiState::Place::Cursor;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The next click on the character or a handle places the 3D cursor");
  double cursor[3] = {t.cursor[0], t.cursor[1], t.cursor[2]};
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputScalarN("##cursor", ImGuiDataType_Double, cursor, 3, nullptr, nullptr, "%.4g",
                          ImGuiInputTextFlags_EnterReturnsTrue)) {
    t.cursor = Eigen::RowVector3d(cursor[0], cursor[1], cursor[2]);
    set_tools(s, t, false);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The 3D cursor (x y z)");

  // Typed edits of the selection (about the pivot).
  static double move[3] = {0.0, 0.0, 0.0};
  static double angle = 15.0, factor = 1.1;
  static int axis = 1;
  const bool none = selected_handles(s).empty();
  ImGui::BeginDisabled(none);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  ImGui::InputScalarN("##move", ImGuiDataType_Double, move, 3, nullptr, nullptr, "%.3g");
  ImGui::SameLine();
  if (ImGui::Button("Move")) apply(s, TranslateSelection{Eigen::RowVector3d(move[0], move[1], move[2])});
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.35f);
  ImGui::InputDouble("##angle", &angle, 0.0, 0.0, "%.3g deg");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
  ImGui::Combo("##axis", &axis, "about X\0about Y\0about Z\0");
  ImGui::SameLine();
  if (ImGui::Button("Rotate"))
    apply(s, RotateSelection{Eigen::Vector3d::Unit(axis), angle * 3.14159265358979323846 / 180.0});
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  ImGui::InputDouble("##factor", &factor, 0.0, 0.0, "x %.3g");
  ImGui::SameLine();
  if (ImGui::Button("Scale") && factor > 0.0) {
    ScaleSelection cmd;
    cmd.factor = factor;
    apply(s, cmd);
  }
  ImGui::EndDisabled();

  // Symmetry.
  std::string problem;
  const bool symmetric_cage = !mirror_partners_for(s, &problem).empty();
  bool mirror = t.symmetry;
  if (ImGui::Checkbox("Mirror", &mirror)) {
    if (mirror && !symmetric_cage) {
      report(s, MessageLevel::Warning, problem + " (Detect plane finds the character's)");
    } else {
      t.symmetry = mirror;
      set_tools(s, t, false);
    }
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Each handle's mirror partner takes the mirrored edit (plane %s)", plane_text(t.plane).c_str());
  ImGui::SameLine();
  if (ImGui::SmallButton("Detect plane")) detect_symmetry(s);
  ImGui::TextDisabled("plane %s%s", plane_text(t.plane).c_str(), symmetric_cage ? "" : " (cage not symmetric)");
  if (!symmetric_cage && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", problem.c_str());
  // The plane by hand: normal to an axis, through the 3D cursor.
  ImGui::TextDisabled("set:");
  for (int k = 0; k < 3; ++k) {
    ImGui::SameLine();
    const char* label[] = {"x##plane", "y##plane", "z##plane"};
    if (ImGui::SmallButton(label[k])) {
      t.plane = MirrorPlane{Eigen::Vector3d::Unit(k), t.cursor[k]};
      set_tools(s, t, false);
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("The mirror plane normal to %c, through the 3D cursor (%c = %.4g)", "xyz"[k], "xyz"[k],
                        t.cursor[k]);
  }
  ImGui::BeginDisabled(!symmetric_cage);
  if (ImGui::Button("Mirror pose", ImVec2(-1, 0)) && !apply(s, MirrorPose{}))
    report(s, MessageLevel::Info, s.ui.cage_locked ? "the cage is locked" : "the pose is its own mirror image");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Swap the pose's left and right about the plane");

  // Soft selection.
  const double diag = std::max(s.scene.cage_diagonal, 1e-12);
  float percent = static_cast<float>(100.0 * t.falloff / diag);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat("##falloff", &percent, 0.0f, 50.0f, percent > 0.0f ? "falloff %.1f%% diag" : "falloff off")) {
    t.falloff = std::max(0.0, static_cast<double>(percent)) * diag / 100.0;
    set_tools(s, t, true);
  }
  if (ImGui::IsItemDeactivated()) s.ui.tools_gesture = 0;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Soft selection: handles this near the selection follow its edits, less with distance");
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
  draw_posing_tools(s);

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
