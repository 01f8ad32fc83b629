// FBX importer panel: opens a scene file holding a character and a cage.
#include "app/commands.h"
#include "app/panels/panels.h"
#include "app/session.h"

namespace cagelab::app {

void draw_fbx_importer_panel(AppState& s) {
  if (!ImGui::CollapsingHeader("FBX importer")) return;
  ImGui::PushID("fbx");
  ImGui::TextWrapped("A scene with meshes named Character and Cage (FBX, glTF, Collada).");
  if (ImGui::Button("Open scene...")) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenScene});
  ImGui::PopID();
}

}  // namespace cagelab::app
