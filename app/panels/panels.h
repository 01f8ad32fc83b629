#pragma once
// The viewer's panels, one file each. Each draws into the current ImGui window (the left column or
// the Tools sidebar) or opens its own, reads the state, and changes the document only through the
// commands of commands.h.
#include <imgui.h>

#include "app/state/app_state.h"

namespace cagelab::app {

// Left column, top to bottom.
void draw_fbx_importer_panel(AppState& s);  ///< panels/fbx_importer_panel.cpp
void draw_character_panel(AppState& s);     ///< panels/character_panel.cpp
void draw_cage_panel(AppState& s);          ///< panels/cage_panel.cpp
void draw_animator_panel(AppState& s);      ///< panels/animator_panel.cpp

// Right sidebar.
void draw_tools_panel(AppState& s);  ///< panels/tools_panel.cpp

// Around the canvas.
void draw_menu_bar(AppState& s);  ///< panels/menu_bar.cpp
/// The hint line at the bottom of the canvas and the weight legend in its top-right corner; the
/// rectangle is the canvas in ImGui units.
void draw_canvas_overlay(AppState& s, ImVec2 canvas_min, ImVec2 canvas_max,
                         Mode effective_mode);  ///< panels/canvas_overlay.cpp
void draw_help_window(AppState& s);             ///< panels/help_window.cpp: the shortcuts table
/// Modals: messages, the file browser (and the one UiState::dialog_request asks for), the "character or
/// cage?" question for a dropped mesh.
void draw_dialogs(AppState& s);  ///< panels/dialogs.cpp
/// Draws the file dialog while it is open; true once, in the frame the user confirms a path
/// (then b.chosen()). panels/file_browser.cpp
bool draw_file_browser(FileBrowser& b, const std::vector<std::string>& recent_files = {});

/// Opens the file browser for an action (the right title, filters and folder).
void open_file_dialog(AppState& s, FileAction action);
/// Runs a confirmed file dialog's action on its path.
void run_file_action(AppState& s, FileAction action, const std::string& path);

/// A horizontal jet-map bar with 0 / 0.5 / 1 labels (scaled by 1 / value_scale) and, when
/// `show_negative`, a swatch for negative weights.
void draw_weight_legend(AppState& s, ImDrawList* dl, ImVec2 pos, float width);
/// A horizontal jet-map bar labelled 0, top / 2 and top (followed by `unit`).
void draw_jet_bar(ImDrawList* dl, ImVec2 pos, float width, double top, const char* unit);

// The comparison view (panels/compare_panel.cpp) and the Metrics window (panels/metrics_panel.cpp).
/// View > Comparison and View > Metrics.
void draw_compare_menu(AppState& s);
/// The comparison toolbar over the canvas and each view's caption (its coordinates, binding progress,
/// the heat map's numbers and legend); the rectangle is the whole canvas in ImGui units.
void draw_compare_overlay(AppState& s, ImVec2 canvas_min, ImVec2 canvas_max, Mode effective_mode);
void draw_metrics_window(AppState& s);

/// The shortcuts, as rows of (keys, action), for the Help window and the README.
struct Shortcut {
  const char* keys;
  const char* action;
};
const Shortcut* shortcuts(int* count);

}  // namespace cagelab::app
