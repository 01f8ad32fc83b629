#pragma once
// Sessions: the whole piece of work in one `.cagelab` file (character and cage files, or the scene
// they came from, coordinates, the cage pose, the keyframes, the camera and the view options), and
// the safety net that keeps it: the "Save / Don't save / Cancel" question before anything replaces
// or closes an unsaved document, autosave into the user's state folder, and recovery after a crash.
// The file format itself is in session_file.h.
#include <cstdint>
#include <string>

#include "app/state/app_state.h"
#include "app/io/session_file.h"
#include "cagelab/status.h"

namespace cagelab::app {

/// True for the `.cagelab` extension (any case).
bool is_session_file(const std::string& path);

// ---- Opening and saving ----

/// The document, animation, camera and view as session data. Fails without a character and a cage.
Status session_from_state(const AppState& s, SessionData& out);
/// Replaces the document (one undo step), the animation, the camera and the view by the session's:
/// reads its meshes and checks the pose and keyframes against the cage. On failure (a message naming
/// `name`) nothing changes. Does not touch the session path or the dirty flag.
Status apply_session(AppState& s, const SessionData& d, const std::string& name);
/// Opens a session file: afterwards the document is clean and `session.path` is the file. Errors are
/// reported (report_error) and change nothing.
bool open_session(AppState& s, const std::string& path);
/// Saves atomically; afterwards the document is clean, `session.path` is the file and the autosave is
/// gone. A failed save leaves the old file as it was and the document unsaved.
bool save_session(AppState& s, const std::string& path);
/// Ctrl+S: saves to `session.path`, or asks for "Save session as" (UiState::dialog_request) for an
/// untitled session.
void save_session_or_ask(AppState& s);

// ---- Unsaved changes ----

/// Runs `a` now when there is nothing unsaved (or no character and cage a session could keep);
/// otherwise keeps it in `session.pending` for the "Unsaved changes" modal (Save / Don't save /
/// Cancel). A second request while one waits is ignored.
void request(AppState& s, const PendingAction& a);
/// Runs an action (the modal's Save / Don't save): quits, clears, asks for a file dialog or opens a file.
void run_pending_action(AppState& s, const PendingAction& a);
/// The user's answers to the modal.
void answer_save(AppState& s);
void answer_dont_save(AppState& s);
void answer_cancel(AppState& s);
/// File > New: an empty, untitled document (one undo step) without keyframes.
void new_document(AppState& s);
/// The window is asked to close: true when it may (nothing unsaved, or the user already answered);
/// otherwise the question is asked and the close must be cancelled.
bool close_allowed(AppState& s);

// ---- Autosave and recovery ----

/// $XDG_STATE_HOME/cagelab, else ~/.local/state/cagelab; "" when neither variable is usable.
std::string state_folder();
/// The autosave file and the clean-exit marker in a state folder.
std::string autosave_path(const std::string& folder);
std::string clean_exit_path(const std::string& folder);
/// CAGELAB_AUTOSAVE_SECONDS when it is a positive number, else 120.
double autosave_interval_seconds();
/// Sets up autosave in `folder` (creating it) and looks for an autosave left by an unclean exit.
void start_autosave(AppState& s, const std::string& folder, double interval_seconds);
/// Call every frame with a clock in seconds: writes the autosave (atomically) once the document has
/// been unsaved for the interval and changed since the last autosave. True when one was written.
bool autosave_if_due(AppState& s, double now_seconds);
/// Writes the autosave now (no-op without a state folder, a character or a cage).
Status write_autosave(AppState& s);
void remove_autosave(const AppState& s);
/// Opens the offered autosave (the document stays unsaved, under the session it was autosaved for).
bool recover_autosave(AppState& s);
/// Declines the offered autosave and deletes it.
void discard_autosave(AppState& s);
/// At a clean exit: removes the autosave and records the time (unless a recovery offer is still open).
void note_clean_exit(AppState& s);

}  // namespace cagelab::app
