// The message channel (stderr, the status line, the message modal) and the hint line.
#include <iostream>

#include "app/state/commands.h"

namespace cagelab::app {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Select:
      return "Select";
    case Mode::Deselect:
      return "Deselect";
    case Mode::Deform:
      return "Deform";
    case Mode::Pin:
      return "Pin";
    default:
      return "Camera";
  }
}

void report(AppState& s, MessageLevel level, const std::string& text) {
  const char* tag = level == MessageLevel::Error ? "error: " : level == MessageLevel::Warning ? "warning: " : "";
  std::cerr << "cagelab: " << tag << text << "\n";
  if (level == MessageLevel::Info)
    s.ui.status_line = text;
  else
    s.ui.messages.push_back({level, text});
}

std::string mode_hint(const AppState& s, Mode m) {
  std::string h;
  switch (m) {
    case Mode::Camera:
      h = "Camera: left drag orbits, right drag pans, wheel zooms, F frames everything";
      break;
    case Mode::Select:
      h = "Select: click a handle or drag a rectangle to add handles to the selection";
      break;
    case Mode::Deselect:
      h = "Deselect: click a handle or drag a rectangle to remove handles from the selection";
      break;
    case Mode::Deform:
      if (s.ui.cage_locked)
        h = "Deform: the cage is locked (unlock it in Tools)";
      else if (selected_handles(s).empty())
        h = "Deform: select handles first (hold Shift and click or drag)";
      else
        h = "Deform: right drag moves the selection, left drag rotates it, wheel scales it; hold X / Y / Z for one "
            "axis; or drag the gizmo's arrows, rings and boxes (G)";
      if (s.document.coords == CoordKind::None && !s.ui.cage_locked) h += " (No coords: editing the cage)";
      break;
    case Mode::Pin:
      if (s.document.coords == CoordKind::None)
        h = "Pin: choose coordinates first: pins pose the character through them";
      else
        h = "Pin: click the character to pin it there, drag a pin (or any point) and the cage follows, right-click a "
            "pin to remove it; hold X / Y / Z for one axis";
      break;
  }
  h += "   |   C camera, S select, R deselect, D deform, H pin; Shift / Alt / Ctrl held: select / deselect / deform; "
       "Ctrl+Z undo, Ctrl+Shift+Z redo, P snapshot";
  return h;
}

}  // namespace cagelab::app
