#pragma once
// Everything the viewer knows, in three parts:
//   - Document: what the user edits and undo / redo restores (meshes, cage pose, coordinate kind);
//   - View: how it is shown (camera, render options, handle size), saved with sessions;
//   - Ui: what the interface is doing right now (mode, selection, dialogs, messages, drags).
// Plus what is derived from the document (the active binding, the posed character) and the
// bindings computed so far. No OpenGL here: the command functions and the tests use it headless.
//
// Every document change goes through apply() (commands.h), which records undo and marks the
// document dirty; widgets never write Document fields directly.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/state/animation_state.h"
#include "app/state/cage_gen_state.h"
#include "app/state/compare_view.h"
#include "app/state/fbx_importer_state.h"
#include "app/state/file_browser.h"
#include "app/state/weights_worker.h"
#include "cagelab/cage_check.h"
#include "cagelab/coord_types.h"
#include "cagelab/mesh.h"
#include "cagelab/pose_pin.h"
#include "cagelab/symmetry.h"
#include "render/camera.h"
#include "render/front_face.h"
#include "render/render_options.h"

namespace cagelab {
class Binding;
class PosedCharacter;
}  // namespace cagelab

namespace cagelab::app {

/// How the selection's edits are made (Tools > Posing); part of the document, so undo and the session
/// file keep it.
struct PosingTools {
  enum class Pivot { Selection, Point, Cursor };
  Pivot pivot = Pivot::Selection;                          ///< rotations and scalings turn about this
  Eigen::RowVector3d point = Eigen::RowVector3d::Zero();   ///< a picked point (Pivot::Point)
  Eigen::RowVector3d cursor = Eigen::RowVector3d::Zero();  ///< the 3D cursor (Pivot::Cursor)
  bool symmetry = false;  ///< edits of the selection are mirrored about `plane` to the partners
  MirrorPlane plane;      ///< x = 0 until detected or set
  double falloff = 0.0;   ///< soft selection radius in world units (0: off)
};

/// Undoable state. Meshes are shared and immutable, so a snapshot costs the cage pose only.
struct Document {
  std::shared_ptr<const Mesh> character;  ///< rest pose
  std::string character_path;
  std::shared_ptr<const Mesh> cage;  ///< rest cage
  std::string cage_path;
  Eigen::MatrixXd cage_pose;  ///< #C×3 current cage vertex positions
  CoordKind coords = CoordKind::MeanValue;
  /// The animator's keyframes (never null; shared and immutable like the meshes, so edits are undone
  /// as cheaply as poses: see animation_state.h).
  std::shared_ptr<const KeyframeTrack> track = std::make_shared<const KeyframeTrack>();
  /// Pins on the character (posing by the character, fit_pose.h): each character vertex's target. A pin
  /// drag solves the cage pose that brings the pinned vertices to their targets; every other pose edit
  /// moves the targets with the character.
  std::vector<PosePin> pins;
  PosingTools tools;
};

/// A computed (or loaded) binding, valid for exactly this character and rest cage.
struct CachedBinding {
  std::shared_ptr<const Mesh> character;
  std::shared_ptr<const Mesh> cage;
  CoordKind kind = CoordKind::None;
  std::shared_ptr<const Binding> binding;
  std::string origin;    ///< "computed in 1.2 s" or the weights file it came from
  double seconds = 0.0;  ///< bind time (0 for weights read from a file)
};

/// Derived from the document and the binding cache by refresh_scene().
struct Scene {
  Scene();
  ~Scene();  // out of line: PosedCharacter is complete only there (derived_state.cpp)
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  std::shared_ptr<const Binding> binding;  ///< for document.coords, or null (no coords / not computed)
  std::unique_ptr<PosedCharacter> posed;   ///< follows document.cage_pose while `binding` (or a stand-in) is set
  /// The binding `posed` deforms with: `binding`, or while the document's type binds in the background,
  /// the previous type's, so that the pose stays on screen until the new one is ready.
  std::shared_ptr<const Binding> posed_binding;
  CageReport cage_report;
  render::FrontFace character_front = render::FrontFace::None;  ///< of document.character, for the canvases
  std::weak_ptr<const Mesh> character_front_of;                 ///< the character character_front is for
  long vertices_outside = -1;  ///< character vertices outside the rest cage (-1: not checked)
  /// The rest cage's mirror partners about document.tools.plane (empty, with the reason in
  /// mirror_problem, when the cage is not symmetric about it); see mirror_partners_for().
  std::vector<int> mirror_partner;
  std::string mirror_problem;
  std::weak_ptr<const Mesh> mirror_of;  ///< the cage they were found for
  MirrorPlane mirror_plane;             ///< and the plane
  double cage_diagonal = 0.0;           ///< bounding-box diagonal of the rest cage
};

/// Counters the canvas compares to know what to upload.
struct Revisions {
  std::uint64_t character_mesh = 1;  ///< a different character (topology)
  std::uint64_t character_pose = 1;  ///< new character positions
  std::uint64_t cage_mesh = 1;       ///< a different cage (topology)
  std::uint64_t cage_pose = 1;       ///< new cage positions
  std::uint64_t selection = 1;
  std::uint64_t weight_field = 1;  ///< the weight view's values (selection or binding changed)
};

struct ViewState {
  render::Camera camera;
  render::RenderOptions render;
  double handle_size_percent = 0.5;            ///< sphere radius, % of the cage bounding-box diagonal
  bool normalise_weights = false;              ///< weight view scaled to the field's maximum
  bool weight_probe = true;                    ///< tooltip with the weight under the mouse
  std::optional<render::Camera> saved_camera;  ///< the Tools sidebar's one in-memory slot
};

enum class Mode { Camera, Select, Deselect, Deform, Pin };
/// The transform gizmo drawn on the selection (gizmo.h).
enum class GizmoKind { Off, Move, Rotate, Scale };
const char* mode_name(Mode m);  ///< "Camera", "Select", ...

enum class MessageLevel { Info, Warning, Error };
struct Message {
  MessageLevel level = MessageLevel::Info;
  std::string text;
};

/// What an open file browser is for.
enum class FileAction {
  None,
  OpenCharacter,
  OpenCage,
  SaveCharacter,
  SaveCage,
  LoadWeights,
  SaveWeights,
  LoadCamera,
  SaveCamera,
  OpenScene,
  LoadPose,
  SnapshotFolder,
  LoadAnimation,
  SaveAnimation,
  OpenSession,
  SaveSession,     ///< Save session as...
  OpenSecondCage,  ///< the comparison view's second cage
};

/// Something that would replace or close the document, waiting for Save / Don't save / Cancel.
struct PendingAction {
  enum class Kind { None, Quit, New, OpenDialog, OpenFile };
  PendingAction() = default;
  PendingAction(Kind k, FileAction d = FileAction::None, std::string p = {}) : kind(k), dialog(d), path(std::move(p)) {}
  Kind kind = Kind::None;
  FileAction dialog = FileAction::None;  ///< OpenDialog: the file browser to open
  std::string path;                      ///< OpenFile: the file (a mesh, a scene or a session)
};

/// The session file and the safety net around it (session.h): the unsaved-changes question,
/// autosave and recovery.
struct SessionState {
  std::string path;                  ///< the .cagelab file the document was opened from or saved to ("": untitled)
  PendingAction pending;             ///< asked about in the "Unsaved changes" modal while kind != None
  bool continue_after_save = false;  ///< Save chosen for an untitled session: run `pending` once saved
  bool quit_confirmed = false;       ///< the user chose to close with unsaved changes (or saved them)
  bool camera_restored = false;      ///< a session set the camera: the viewer does not frame its character
  // Autosave (every `autosave_seconds` while unsaved) into the state folder; "" disables it.
  std::string state_folder;
  double autosave_seconds = 120.0;
  double dirty_since = -1.0;  ///< clock seconds of the first unsaved change after a save or autosave
  std::uint64_t autosaved_revision = 0;
  std::string recovery_path;  ///< an autosave left by a session that did not close cleanly, offered at start
};

/// A mouse drag on the canvas, latched at the press.
struct CanvasDrag {
  bool active = false;
  int button = 0;  ///< 0 left, 1 right, 2 middle
  Mode mode = Mode::Camera;
  double start_x = 0, start_y = 0;  ///< framebuffer pixels, canvas top-left origin
  double last_x = 0, last_y = 0;
  bool moved = false;         ///< beyond the click threshold
  std::uint64_t gesture = 0;  ///< undo merge id of a deformation drag
  int pin = -1;               ///< Pin mode: the pin being dragged (-1: none, the drag orbits)
  bool placing = false;       ///< the press placed the pivot or the 3D cursor (UiState::place_next)
  int gizmo_part = 0;         ///< the gizmo handle the press grabbed (GizmoPart::Kind; 0: none)
  int gizmo_axis = -1;
};

struct PinSolverCache;  // character_pins.cpp: the set-up solver of the current pins, locks and binding

/// The radius a pin is drawn with over the canvas (ImGui units); a click that near picks it.
constexpr double kPinRadiusPixels = 6.0;

/// How pin drags solve (posing by the character); not part of the document.
struct PinSettings {
  bool hold_selection = false;  ///< the selected cage vertices stay put while a pin is dragged
  bool arap = true;             ///< as-rigid-as-possible prior (false: Laplacian)
  double stiffness = 1e-3;      ///< FitPoseOptions::stiffness
  std::shared_ptr<PinSolverCache> cache;
};

/// A key press from GLFW's key events: `key` a GLFW_KEY_* code, `mods` its GLFW_MOD_* bits (Shift 1,
/// Ctrl 2, Alt 4). Shortcuts read these rather than the key state polled once a frame, which misses a
/// key pressed and released between two frames (a quick tap on a slow frame, `xdotool key`).
struct KeyPress {
  int key = 0;
  int mods = 0;
};

struct SnapshotSettings {
  std::string folder = ".";
  int scale = 1;  ///< 1, 2 or 4 times the canvas size
  bool transparent = false;
};

struct UiState {
  Mode mode = Mode::Camera;  ///< chosen with C / S / R / D or the Tools buttons
  bool cage_locked = false;
  std::vector<std::uint8_t> selected;  ///< one flag per cage vertex
  CoordParams coord_params;            ///< the parameters of the coordinate types (the harmonic grid)

  // Panels and windows
  bool show_left_column = true;
  bool show_tools = true;
  bool show_help = false;
  bool show_fbx_importer = true;
  bool show_animator = true;

  // Canvas, in framebuffer pixels (set by the viewer every frame)
  int canvas_x = 0, canvas_y = 0, canvas_width = 1, canvas_height = 1;
  double pixel_scale = 1.0;  ///< framebuffer pixels per ImGui unit
  CanvasDrag drag;
  std::uint64_t next_gesture = 1;
  PinSettings pins;
  GizmoKind gizmo = GizmoKind::Move;  ///< G cycles Move, Rotate, Scale, Off
  /// The next left click on the character or the cage places the pivot point or the 3D cursor.
  enum class Place { Nothing, Pivot, Cursor } place_next = Place::Nothing;
  std::uint64_t tools_gesture = 0;    ///< a Posing slider being dragged: its edits are one undo step
  std::vector<KeyPress> key_presses;  ///< since the last frame, in order (the viewer's key callback)
  bool mouse_in_canvas = false;
  double mouse_x = 0, mouse_y = 0;  ///< framebuffer pixels, canvas top-left origin
  int probe_vertex = -1;            ///< character vertex under the mouse (weight probe)

  // Messages: errors and warnings open a modal; everything is also logged to stderr.
  std::deque<Message> messages;
  std::string status_line;

  // Files
  FileBrowser browser;
  FileAction browser_action = FileAction::None;
  /// A file dialog asked for by state code (a session's "Save as"), opened by the panels' next draw.
  FileAction dialog_request = FileAction::None;
  std::vector<std::string> recent_files;
  std::string pending_drop;  ///< a dropped mesh waiting for "character or cage?"
  FbxImporterState fbx;      ///< the FBX importer panel's scene and picks (fbx_importer_state.h)

  // Background binding
  WeightsWorker worker;
  std::vector<CoordKind> worker_kinds;  ///< what the running job computes
  bool auto_bind = true;                ///< bind in the background after loading a character or a cage
  std::vector<char> compute_several;    ///< the Cage panel's "Compute Several" choices, by coord_types() row
  CageGenUi cage_gen;                   ///< Generate cage… (cage_gen_state.h)

  // Snapshots
  SnapshotSettings snapshot;
  bool snapshot_requested = false;
  std::string last_snapshot;

  bool quit_requested = false;  ///< File > Quit (the viewer closes the window)
  float left_width = 0.0f;      ///< left column / Tools sidebar widths of the last frame (ImGui units)
  float right_width = 0.0f;
};

/// True when `key` was pressed since the last frame with exactly the modifiers `mods` among Shift,
/// Ctrl and Alt (GLFW_MOD_* bits; Caps Lock and the like are ignored).
inline bool key_pressed(const UiState& ui, int key, int mods = 0) {
  for (const KeyPress& k : ui.key_presses)
    if (k.key == key && (k.mods & 7) == mods) return true;
  return false;
}

struct UndoEntry {
  Document before;
  std::uint64_t gesture = 0;  ///< consecutive applies with the same non-zero gesture merge
};

struct AppState {
  Document document;
  Scene scene;
  ViewState view;
  UiState ui;
  Revisions revisions;
  std::vector<CachedBinding> bindings;  ///< most recently used last
  std::vector<UndoEntry> undo_stack, redo_stack;
  bool dirty = false;                   ///< changed since loaded / saved
  std::uint64_t document_revision = 0;  ///< bumped by every apply() and keyframe edit
  AnimationState animation;             ///< keyframes, playhead, exports (animation_state.h)
  SessionState session;                 ///< session file, autosave, recovery (session.h)
  CompareState compare;                 ///< split views and the Metrics window (compare_view.h)

  AppState() = default;
  AppState(const AppState&) = delete;
  AppState& operator=(const AppState&) = delete;

  bool has_character() const { return document.character && !document.character->empty(); }
  bool has_cage() const { return document.cage && !document.cage->empty(); }
  long cage_vertex_count() const { return document.cage ? document.cage->vertex_count() : 0; }
};

}  // namespace cagelab::app
