// Help > Shortcuts: the table of keys and mouse actions.
#include "app/panels/panels.h"

namespace cagelab::app {

const Shortcut* shortcuts(int* count) {
  static const Shortcut table[] = {
      {"C", "Camera mode: left drag orbits, right drag pans, wheel zooms"},
      {"S", "Select mode: click a handle or drag a rectangle"},
      {"R", "Deselect mode: click a handle or drag a rectangle"},
      {"D", "Deform mode: right drag moves, left drag rotates, wheel scales the selection"},
      {"H", "Pin mode: click the character to pin a point, drag a pin and the cage follows"},
      {"Right click (Pin)", "Remove the pin under the mouse"},
      {"G", "Gizmo on the selection: move, rotate, scale, off (drag an axis, plane, ring or the centre)"},
      {"Esc", "Cancel Pick pivot / Place cursor, else deselect all"},
      {"Shift (held)", "Select from any mode; the previous mode returns on release"},
      {"Alt (held)", "Deselect from any mode"},
      {"Ctrl (held)", "Deform from any mode"},
      {"X / Y / Z (held)", "Deform along / about the camera's X, Y or Z axis only"},
      {"Middle drag", "Pan in every mode"},
      {"F", "Frame the character and the cage"},
      {"Ctrl+Z", "Undo"},
      {"Ctrl+Shift+Z, Ctrl+Y", "Redo"},
      {"Ctrl+A / Esc", "Select all handles / deselect all"},
      {"W", "Wireframe on / off"},
      {"V", "Cage weights view on / off"},
      {"P", "Snapshot of the canvas (PNG)"},
      {"Ctrl+O", "Open a character"},
      {"Ctrl+S / Ctrl+Shift+S", "Save the session / save it as"},
      {"Ctrl+N", "New session"},
      {"Ctrl+Q", "Quit"},
      {"F1", "This table"},
  };
  *count = static_cast<int>(sizeof table / sizeof table[0]);
  return table;
}

void draw_help_window(AppState& s) {
  if (!s.ui.show_help) return;
  ImGui::SetNextWindowSize(ImVec2(560, 470), ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Shortcuts", &s.ui.show_help)) {
    int n = 0;
    const Shortcut* t = shortcuts(&n);
    if (ImGui::BeginTable("##shortcuts", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      ImGui::TableSetupColumn("Keys", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 11.0f);
      ImGui::TableSetupColumn("Action");
      ImGui::TableHeadersRow();
      for (int i = 0; i < n; ++i) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(t[i].keys);
        ImGui::TableNextColumn();
        ImGui::TextWrapped("%s", t[i].action);
      }
      ImGui::EndTable();
    }
    ImGui::Spacing();
    ImGui::TextWrapped("Drop meshes, weights (.txt) or cameras (.json) on the window to open them.");
  }
  ImGui::End();
}

}  // namespace cagelab::app
