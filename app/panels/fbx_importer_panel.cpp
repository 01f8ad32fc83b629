// FBX importer panel: opens a scene file holding a character and a cage (FBX, glTF, Collada), lists its
// meshes, and imports the two picked ones. The logic is in fbx_importer_state.h.
#include <cmath>
#include <filesystem>

#include "app/state/commands.h"
#include "app/state/fbx_importer_state.h"
#include "app/panels/panels.h"
#include "app/state/session.h"

namespace cagelab::app {

namespace {

void draw_reading(const AppState& s) {
  const double t = scene_read_seconds(s);
  static const char spinner[] = "|/-\\";
  ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1), "%c Reading %s... %.1f s", spinner[static_cast<int>(t * 8.0) % 4],
                     file_name(s.ui.fbx.reading).c_str(), t);
  // No progress comes out of the importer: a bar sweeping back and forth says it is alive.
  const float f = static_cast<float>(0.5 + 0.5 * std::sin(t * 3.0));
  ImGui::ProgressBar(f, ImVec2(-1, ImGui::GetFontSize() * 0.4f), "");
}

/// The scene's meshes with a character column and a cage column of radio buttons.
void draw_mesh_table(AppState& s) {
  FbxImporterState& f = s.ui.fbx;
  const SceneFile& scene = *f.scene;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_NoPadOuterX;
  const float row = ImGui::GetFrameHeightWithSpacing();
  const float h = row * static_cast<float>(std::min<size_t>(scene.meshes.size(), 6) + 1);
  if (!ImGui::BeginTable("meshes", 5, flags, ImVec2(0, h))) return;
  ImGui::TableSetupColumn("Char");
  ImGui::TableSetupColumn("Cage");
  ImGui::TableSetupColumn("Node", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("Verts");
  ImGui::TableSetupColumn("Faces");
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableHeadersRow();
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMeshInfo& m = scene.meshes[i];
    const long k = static_cast<long>(i);
    ImGui::PushID(static_cast<int>(i));
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    if (ImGui::RadioButton("##character", f.character == k)) f.character = k;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Use this mesh as the character");
    ImGui::TableSetColumnIndex(1);
    if (ImGui::RadioButton("##cage", f.cage == k)) f.cage = k;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Use this mesh as the cage");
    ImGui::TableSetColumnIndex(2);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(m.node_name.empty() ? "(unnamed)" : m.node_name.c_str());
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("node %s\nmesh %s\n%ld triangles after the fan split%s", m.node_path.c_str(),
                        m.mesh_name.empty() ? "(unnamed)" : m.mesh_name.c_str(), m.triangles,
                        m.stored_order ? "" : "\nvertex order re-welded: it may differ from the file's");
    ImGui::TableSetColumnIndex(3);
    ImGui::Text("%ld", m.vertices);
    ImGui::TableSetColumnIndex(4);
    ImGui::Text("%ld", m.faces);
    ImGui::PopID();
  }
  ImGui::EndTable();
}

}  // namespace

void draw_fbx_importer_panel(AppState& s) {
  FbxImporterState& f = s.ui.fbx;
  if (f.reveal) {
    ImGui::SetNextItemOpen(true);
    f.reveal = false;
  }
  if (!ImGui::CollapsingHeader("FBX importer", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID("fbx");
  const bool reading = scene_read_running(s);
  ImGui::BeginDisabled(reading);
  if (ImGui::Button("Open scene...")) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenScene});
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("FBX, glTF / GLB or Collada; nodes named Character and Cage are picked by their names");
  if (f.scene && !reading) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s, %zu meshes", f.scene->format.c_str(), f.scene->meshes.size());
  }
  if (reading) draw_reading(s);
  if (!f.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", f.error.c_str());
    ImGui::PopStyleColor();
  }
  if (!f.scene) {
    if (!reading && f.error.empty()) ImGui::TextDisabled("A scene with meshes named Character and Cage");
    ImGui::PopID();
    return;
  }

  ImGui::TextWrapped("%s", file_name(f.scene->path).c_str());
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.scene->path.c_str());
  std::string why;
  const bool ok = can_import_picks(f, &why);
  const bool in_document = ok && s.document.character_path == scene_entry_path(*f.scene, f.character, "Character") &&
                           s.document.cage_path == scene_entry_path(*f.scene, f.cage, "Cage");
  if (in_document) {
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "In the document (Import again to reload)");
  } else if (f.names_decide) {
    ImGui::TextDisabled("Picked by the node names");
  } else {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.35f, 1), "The names do not decide: pick both");
    if (ImGui::IsItemHovered()) {
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
      ImGui::TextUnformatted(f.pick_problem.c_str());
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
  }
  draw_mesh_table(s);

  ImGui::BeginDisabled(!ok || reading);
  if (ImGui::Button("Import", ImVec2(-1, 0))) import_picked_meshes(s);
  ImGui::EndDisabled();
  if (!ok && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", why.c_str());
  // A scene without a cage: the character alone, then Generate cage.
  const bool character_picked = f.character >= 0 && f.character < static_cast<long>(f.scene->meshes.size());
  ImGui::BeginDisabled(!character_picked || reading);
  if (ImGui::Button("Import the character alone", ImVec2(-1, 0))) import_picked_character(s);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Without a cage (the document's cage closes); Generate cage in the Cage panel makes one");
  ImGui::PopID();
}

}  // namespace cagelab::app
