#include "app/state/session.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "app/state/animation_state.h"
#include "app/state/commands.h"
#include "app/io/scene_import.h"
#include "cagelab/io/atomic_write.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"

namespace cagelab::app {

namespace fs = std::filesystem;

namespace {

/// A document path that names an entry of a scene file: "walk.fbx#Character" / "#Cage" (picked by
/// name) or "walk.fbx#3" (entry 3). False for plain mesh paths.
bool split_scene_path(const std::string& path, const char* by_name, std::string& file, long& entry) {
  const size_t hash = path.rfind('#');
  if (hash == std::string::npos || hash == 0) return false;
  const std::string tail = path.substr(hash + 1);
  file = path.substr(0, hash);
  if (!is_scene_file(file)) return false;
  if (tail == by_name) {
    entry = -1;
    return true;
  }
  if (tail.empty() || tail.size() > 9 ||
      !std::all_of(tail.begin(), tail.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  entry = std::stol(tail);
  return true;
}

std::string scene_entry_path(const std::string& file, long entry, const char* by_name) {
  return file + "#" + (entry < 0 ? std::string(by_name) : std::to_string(entry));
}

}  // namespace

bool is_session_file(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".cagelab";
}

// ---- Opening and saving ----

Status session_from_state(const AppState& s, SessionData& out) {
  if (!s.has_character() || !s.has_cage()) return Status::error("a session needs a character and a cage");
  const Document& doc = s.document;
  SessionData d;
  std::string character_scene, cage_scene;
  long character_entry = -1, cage_entry = -1;
  if (split_scene_path(doc.character_path, "Character", character_scene, character_entry) &&
      split_scene_path(doc.cage_path, "Cage", cage_scene, cage_entry) && character_scene == cage_scene) {
    d.scene_path = character_scene;
    d.scene_character = character_entry;
    d.scene_cage = cage_entry;
  } else {
    d.character_path = doc.character_path;
    d.cage_path = doc.cage_path;
  }
  d.coords = doc.coords;
  d.coord_params = s.ui.coord_params;
  d.cage_pose = doc.cage_pose;
  d.pins = doc.pins;
  d.pivot = static_cast<int>(doc.tools.pivot);
  d.pivot_point = doc.tools.point;
  d.cursor = doc.tools.cursor;
  d.symmetry = doc.tools.symmetry;
  d.plane = doc.tools.plane;
  d.falloff = doc.tools.falloff;
  const KeyframeTrack& track = animation_track(s);
  d.interpolation = track.interpolation();
  if (track.cage_vertex_count() == s.cage_vertex_count()) d.keyframes = track.keyframes();
  d.animation_time = std::max(0.0, std::isfinite(s.animation.time) ? s.animation.time : 0.0);
  const render::Camera& c = s.view.camera;
  d.camera.target = {c.target.x, c.target.y, c.target.z};
  d.camera.distance = c.distance;
  d.camera.rotation = {c.rotation.w, c.rotation.x, c.rotation.y, c.rotation.z};
  d.camera.fov_y_degrees = c.fov_y_degrees;
  d.view.render = s.view.render;
  d.view.handle_size_percent = s.view.handle_size_percent;
  d.view.normalise_weights = s.view.normalise_weights;
  d.view.weight_probe = s.view.weight_probe;
  out = std::move(d);
  return Status::success();
}

Status apply_session(AppState& s, const SessionData& d, const std::string& name) {
  // Everything is read and checked before the first change.
  auto character = std::make_shared<Mesh>();
  auto cage = std::make_shared<Mesh>();
  Document doc;
  Status st;
  if (!d.scene_path.empty()) {
    SceneChoice choice;
    choice.character = d.scene_character;
    choice.cage = d.scene_cage;
    st = import_scene(d.scene_path, *character, *cage, choice);
    doc.character_path = scene_entry_path(d.scene_path, d.scene_character, "Character");
    doc.cage_path = scene_entry_path(d.scene_path, d.scene_cage, "Cage");
  } else {
    st = read_mesh(d.character_path, *character);
    if (st) {
      Status sc = read_mesh(d.cage_path, *cage);
      sc.warnings.insert(sc.warnings.begin(), st.warnings.begin(), st.warnings.end());
      st = sc;
    }
    doc.character_path = d.character_path;
    doc.cage_path = d.cage_path;
  }
  if (!st) return Status::error(name + ": " + st.message);
  if (character->empty() || cage->empty()) return Status::error(name + ": the character or the cage is empty");
  const std::string cage_name = file_name(doc.cage_path);
  if (d.cage_pose.rows() != cage->vertex_count() || d.cage_pose.cols() != 3)
    return Status::error(name + ": the pose has " + std::to_string(d.cage_pose.rows()) + " vertices, " + cage_name +
                         " has " + std::to_string(cage->vertex_count()));
  KeyframeTrack track(cage->vertex_count());
  track.set_interpolation(d.interpolation);
  for (const Keyframe& k : d.keyframes) {
    const Status kst = track.add(k.time, k.pose);
    if (!kst) return Status::error(name + ": keyframe at " + std::to_string(k.time) + " s: " + kst.message);
  }
  doc.character = character;
  doc.cage = cage;
  for (const PosePin& p : d.pins)
    if (p.vertex >= character->vertex_count())
      return Status::error(name + ": pinned vertex " + std::to_string(p.vertex) + " is beyond the character's " +
                           std::to_string(character->vertex_count()) + " vertices");
  doc.cage_pose = d.cage_pose;
  doc.pins = d.pins;
  doc.tools.pivot = static_cast<PosingTools::Pivot>(std::clamp(d.pivot, 0, 2));
  doc.tools.point = d.pivot_point;
  doc.tools.cursor = d.cursor;
  doc.tools.symmetry = d.symmetry;
  doc.tools.plane = d.plane;
  doc.tools.falloff = d.falloff;
  doc.coords = d.coords;
  doc.track = std::make_shared<const KeyframeTrack>(std::move(track));

  if (s.ui.worker.busy()) cancel_compute_weights(s);
  s.ui.worker.wait();
  poll_weights(s);
  if (s.ui.coord_params != d.coord_params) {
    s.ui.coord_params = d.coord_params;
    // Weights computed with other parameters no longer stand for this session.
    s.bindings.erase(std::remove_if(s.bindings.begin(), s.bindings.end(),
                                    [](const CachedBinding& b) {
                                      const CoordType* t = find_coord_type(b.kind);
                                      return t && t->params != 0;
                                    }),
                     s.bindings.end());
  }
  if (!apply(s, ReplaceDocument{std::move(doc)})) return Status::error(name + ": the pose does not fit the cage");

  AnimationState& a = s.animation;
  a.playing = false;
  a.selected = -1;
  a.gesture = 0;
  a.path.clear();
  a.time = std::min(d.animation_time, animation_track(s).duration());

  if (d.has_camera) {
    render::Camera& c = s.view.camera;
    c.target = {d.camera.target[0], d.camera.target[1], d.camera.target[2]};
    c.distance = d.camera.distance;
    const auto& q = d.camera.rotation;
    const glm::dquat r(q[0], q[1], q[2], q[3]);
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    c.rotation = std::abs(n - 1.0) > 1e-12 ? glm::normalize(r) : r;  // a saved unit quaternion stays bit-exact
    c.fov_y_degrees = d.camera.fov_y_degrees;
    s.session.camera_restored = true;
  }

  // The view, except what is derived every frame.
  render::RenderOptions o = d.view.render;
  o.handle_radius = s.view.render.handle_radius;
  o.weight_scale = s.view.render.weight_scale;
  o.transparent_background = s.view.render.transparent_background;
  s.view.render = o;
  s.view.handle_size_percent = d.view.handle_size_percent;
  s.view.normalise_weights = d.view.normalise_weights;
  s.view.weight_probe = d.view.weight_probe;
  ++s.revisions.weight_field;

  for (const std::string& w : st.warnings) report(s, MessageLevel::Warning, name + ": " + w);
  maybe_auto_bind(s);
  return Status::success();
}

namespace {

/// Reads a session file and applies it (see apply_session); `d` receives what was read.
Status read_and_apply(AppState& s, const std::string& path, SessionData& d) {
  Status st = read_session_file(path, d);
  if (st) st = apply_session(s, d, path);
  return st;
}

/// A generated cage lives in the state folder (cage_gen_state.h): a saved session gets its own copy
/// beside it, in a file no other holds, and the document refers to that copy from now on.
Status keep_generated_cage(AppState& s, const std::string& session_path) {
  if (!s.has_cage() || !is_generated_cage_path(s, s.document.cage_path)) return Status::success();
  const fs::path folder = fs::path(session_path).parent_path();
  const std::string stem = fs::path(session_path).stem().string();
  fs::path copy;
  for (int k = 1;; ++k) {
    copy = folder / (stem + "-generated-cage" + (k > 1 ? "-" + std::to_string(k) : std::string()) + ".obj");
    std::error_code ec;
    if (!fs::exists(copy, ec)) break;
  }
  const Status st = write_mesh(copy.string(), *s.document.cage);
  if (st) s.document.cage_path = copy.string();
  return st;
}

/// The document is now what `path` holds: clean, titled by it, listed in the recent files.
void now_in_file(AppState& s, const std::string& path) {
  s.session.path = path;
  s.dirty = false;
  s.session.dirty_since = -1.0;
  add_recent_file(s, path);
}

}  // namespace

bool open_session(AppState& s, const std::string& path) {
  SessionData d;
  const Status st = read_and_apply(s, path, d);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  now_in_file(s, path);
  s.session.quit_confirmed = false;
  report(s, MessageLevel::Info, "opened the session " + file_name(path));
  return true;
}

bool save_session(AppState& s, const std::string& path) {
  SessionData d;
  Status st = keep_generated_cage(s, path);
  if (st) st = session_from_state(s, d);
  if (st) st = write_session_file(path, d);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  now_in_file(s, path);
  remove_autosave(s);
  report(s, MessageLevel::Info, "saved the session to " + path);
  return true;
}

void save_session_or_ask(AppState& s) {
  if (!s.has_character() || !s.has_cage()) {
    report_error(s, "nothing to save: open a character and a cage first");
    return;
  }
  if (s.session.path.empty())
    s.ui.dialog_request = FileAction::SaveSession;
  else
    save_session(s, s.session.path);
}

// ---- Unsaved changes ----

void request(AppState& s, const PendingAction& a) {
  if (!s.dirty || !s.has_character() || !s.has_cage()) {  // nothing a session could keep is at stake
    run_pending_action(s, a);
    return;
  }
  if (s.session.pending.kind != PendingAction::Kind::None) return;
  s.session.pending = a;
  s.session.continue_after_save = false;
}

void run_pending_action(AppState& s, const PendingAction& a) {
  switch (a.kind) {
    case PendingAction::Kind::Quit:
      s.session.quit_confirmed = true;
      s.ui.quit_requested = true;
      break;
    case PendingAction::Kind::New:
      new_document(s);
      break;
    case PendingAction::Kind::OpenDialog:
      s.ui.dialog_request = a.dialog;
      break;
    case PendingAction::Kind::OpenFile:
      open_file(s, a.path);
      break;
    case PendingAction::Kind::None:
      break;
  }
}

void answer_save(AppState& s) {
  if (s.session.path.empty()) {
    s.session.continue_after_save = true;  // dialogs.cpp runs the action once "Save as" succeeds
    s.ui.dialog_request = FileAction::SaveSession;
    return;
  }
  if (save_session(s, s.session.path))
    answer_dont_save(s);
  else
    answer_cancel(s);  // the error is shown; the document stays
}

void answer_dont_save(AppState& s) {
  const PendingAction a = s.session.pending;
  s.session.pending = {};
  s.session.continue_after_save = false;
  run_pending_action(s, a);
}

void answer_cancel(AppState& s) {
  s.session.pending = {};
  s.session.continue_after_save = false;
}

void new_document(AppState& s) {
  Document empty;
  empty.coords = s.document.coords;
  if (s.ui.worker.busy()) cancel_compute_weights(s);
  s.ui.worker.wait();
  poll_weights(s);
  apply(s, ReplaceDocument{std::move(empty)});
  s.animation.time = 0.0;
  s.animation.playing = false;
  s.animation.selected = -1;
  s.animation.path.clear();
  s.session.path.clear();
  s.dirty = false;
  s.session.dirty_since = -1.0;
  remove_autosave(s);
}

bool close_allowed(AppState& s) {
  if (!s.dirty || s.session.quit_confirmed || !s.has_character() || !s.has_cage()) return true;
  request(s, {PendingAction::Kind::Quit});
  return false;
}

// ---- Autosave and recovery ----

std::string state_folder() {
  const char* xdg = std::getenv("XDG_STATE_HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) return (fs::path(xdg) / "cagelab").string();
  const char* home = std::getenv("HOME");
  if (home && *home) return (fs::path(home) / ".local" / "state" / "cagelab").string();
  return "";
}

std::string autosave_path(const std::string& folder) { return (fs::path(folder) / "autosave.cagelab").string(); }
std::string clean_exit_path(const std::string& folder) { return (fs::path(folder) / "clean_exit").string(); }

double autosave_interval_seconds() {
  const char* v = std::getenv("CAGELAB_AUTOSAVE_SECONDS");
  if (v && *v) {
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end && *end == '\0' && std::isfinite(x) && x > 0.0) return x;
  }
  return 120.0;
}

void start_autosave(AppState& s, const std::string& folder, double interval_seconds) {
  s.session.state_folder = folder;
  s.session.autosave_seconds = interval_seconds;
  s.session.recovery_path.clear();
  if (folder.empty()) return;
  std::error_code ec;
  fs::create_directories(folder, ec);
  const std::string autosave = autosave_path(folder);
  if (!fs::is_regular_file(autosave, ec)) return;
  // An autosave older than the last clean exit was already dealt with (e.g. by another instance).
  const auto saved = fs::last_write_time(autosave, ec);
  if (ec) return;
  std::error_code ec2;
  const auto clean = fs::last_write_time(clean_exit_path(folder), ec2);
  if (!ec2 && clean > saved) return;
  s.session.recovery_path = autosave;
}

Status write_autosave(AppState& s) {
  if (s.session.state_folder.empty() || !s.has_character() || !s.has_cage()) return Status::success();
  SessionData d;
  Status st = session_from_state(s, d);
  if (!st) return st;
  d.autosave_of = s.session.path;
  std::error_code ec;
  fs::create_directories(s.session.state_folder, ec);
  // Absolute paths: the autosave lives away from the files it refers to.
  return write_file_atomically(autosave_path(s.session.state_folder), session_to_json(d, ""));
}

bool autosave_if_due(AppState& s, double now_seconds) {
  SessionState& ss = s.session;
  if (ss.state_folder.empty() || !ss.recovery_path.empty()) return false;  // never over an offered autosave
  if (!s.dirty) {
    ss.dirty_since = -1.0;
    return false;
  }
  if (ss.dirty_since < 0.0) ss.dirty_since = now_seconds;
  if (now_seconds - ss.dirty_since < ss.autosave_seconds || ss.autosaved_revision == s.document_revision + 1)
    return false;
  const Status st = write_autosave(s);
  ss.dirty_since = now_seconds;
  if (!st) {
    report(s, MessageLevel::Warning, "autosave: " + st.message);
    return false;
  }
  // Stored plus one, so that revision 0 (nothing applied yet) still counts as "not autosaved".
  ss.autosaved_revision = s.document_revision + 1;
  return true;
}

void remove_autosave(const AppState& s) {
  if (s.session.state_folder.empty()) return;
  std::error_code ec;
  fs::remove(autosave_path(s.session.state_folder), ec);
}

bool recover_autosave(AppState& s) {
  const std::string path = s.session.recovery_path;
  s.session.recovery_path.clear();
  SessionData d;
  const Status st = read_and_apply(s, path, d);
  if (!st) {
    report_error(s, "cannot recover the autosave: " + st.message);
    return false;
  }
  s.session.path = d.autosave_of;
  s.dirty = true;  // recovered work is saved nowhere yet
  s.session.dirty_since = -1.0;
  s.session.autosaved_revision = 0;
  report(s, MessageLevel::Info,
         "recovered the autosaved session" + (d.autosave_of.empty() ? std::string() : " of " + d.autosave_of));
  return true;
}

void discard_autosave(AppState& s) {
  s.session.recovery_path.clear();
  remove_autosave(s);
}

void note_clean_exit(AppState& s) {
  const SessionState& ss = s.session;
  if (ss.state_folder.empty() || !ss.recovery_path.empty()) return;
  remove_autosave(s);
  const Status st = write_file_atomically(clean_exit_path(ss.state_folder), std::string("clean exit\n"));
  (void)st;  // best effort: without the marker an old autosave is simply offered again
}

}  // namespace cagelab::app
