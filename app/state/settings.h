#pragma once
// Settings that persist between runs, in the user's config folder ($XDG_CONFIG_HOME/cagelab or
// ~/.config/cagelab), never the working directory: recent files, snapshot options, which panels
// are shown, view preferences. The ImGui layout goes to imgui.ini in the same folder.
#include <string>

#include "app/state/app_state.h"
#include "cagelab/status.h"

namespace cagelab::app {

/// The config folder, or "" when neither XDG_CONFIG_HOME nor HOME is set.
std::string config_folder();

/// Reads settings.json from `folder` into the state; missing file = defaults. Each value is range-
/// checked and a bad one is ignored (with a warning in the returned status).
Status load_settings(const std::string& folder, AppState& s);
/// Writes settings.json atomically (creating the folder).
Status save_settings(const std::string& folder, const AppState& s);

/// The settings as JSON text / from JSON text (for tests and the files above).
std::string settings_to_json(const AppState& s);
Status settings_from_json(const std::string& text, const std::string& name, AppState& s);

}  // namespace cagelab::app
