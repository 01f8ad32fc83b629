#pragma once
// The named commands of the viewer, shared by buttons, shortcuts, menus, the command line and the
// tests. Document changes are Command values given to apply(), which records undo (two stacks of
// document snapshots), clears redo, marks the document dirty and updates what is derived from it
// (the posed character follows through PosedCharacter::move_handles). Selection, camera and view
// changes are plain functions: they are not undone.
//
// Defined by concern in app/state/: document.cpp (apply, undo, redo), selection.cpp, mesh_files.cpp
// (opening, loading and saving), binding_cache.cpp (the bindings and their background jobs),
// derived_state.cpp (what refresh_scene() derives and the view's framing) and messages.cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "app/state/app_state.h"

namespace cagelab::app {

// ---- Document commands ----

// Edits of the selection follow document.tools: rotations and scalings turn about its pivot; with a
// falloff radius, unselected handles nearby follow with a smooth falloff; with symmetry on, each
// handle's mirror partner takes the mirrored edit (when the cage is symmetric about the plane).

/// Moves the selected handles by d (world units).
struct TranslateSelection {
  Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
};
/// Rotates the selected handles by `angle` radians about `axis` (need not be unit) through the pivot
/// (their barycentre by default).
struct RotateSelection {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double angle = 0.0;
};
/// Scales the selected handles about the pivot (their centroid by default) by `factor`: uniformly
/// when `axis` is zero, otherwise only along `axis`.
struct ScaleSelection {
  double factor = 1.0;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
};
/// Sets the positions (#handles×3) of the listed handles ("set coords" of a handle).
struct SetHandlePositions {
  std::vector<int> handles;
  Eigen::MatrixXd positions;
};
/// Replaces the whole cage pose (#C×3), e.g. from a posed cage file or a keyframe.
struct SetCagePose {
  Eigen::MatrixXd pose;
};
/// Back to the rest cage.
struct ResetPose {};
/// Chooses the coordinates that deform the character (None: the cage moves alone and edits the cage).
struct SetCoords {
  CoordKind kind = CoordKind::MeanValue;
};
/// A new character (keeps the cage and its pose, unless `without_cage`: a character imported alone,
/// whose old cage would not fit it, closes the cage and its keyframes too).
struct ReplaceCharacter {
  std::shared_ptr<const Mesh> mesh;
  std::string path;
  bool without_cage = false;
};
/// A new cage: its pose starts at rest and the selection is cleared.
struct ReplaceCage {
  std::shared_ptr<const Mesh> mesh;
  std::string path;
};
/// Character and cage together (one undo step).
struct ReplaceScene {
  std::shared_ptr<const Mesh> character;
  std::string character_path;
  std::shared_ptr<const Mesh> cage;
  std::string cage_path;
};
/// Reverses the orientation of every cage face (for inward-facing cages).
struct FlipCageOrientation {};
/// Replaces the animator's keyframe track (an edited copy: added, removed or moved keyframes, a new
/// pose or interpolation, a loaded file). The animation_state.h functions build these.
struct SetAnimation {
  std::shared_ptr<const KeyframeTrack> track;
};
/// Replaces the pins on the character (an edited copy: added, removed or cleared pins). Every vertex
/// must be a character vertex and every target finite.
struct SetPins {
  std::vector<PosePin> pins;
};
/// One step of a pin drag: the pins with the dragged pin's new target, and the cage pose solved for
/// them (#C×3). The targets are kept as given (other pose edits move them with the character).
struct PoseByPins {
  std::vector<PosePin> pins;
  Eigen::MatrixXd pose;
};
/// Replaces the posing tools' settings (pivot, 3D cursor, symmetry plane, falloff).
struct SetPosingTools {
  PosingTools tools;
};
/// The pose mirrored left ↔ right about the symmetry plane (each handle takes its partner's mirrored
/// position). Refused when the cage is not symmetric about the plane.
struct MirrorPose {};
/// A whole document at once (an opened session: meshes, paths, pose and coordinates in one undo step),
/// or an empty one (File > New). The pose must match the cage.
struct ReplaceDocument {
  Document document;
};

using Command = std::variant<TranslateSelection, RotateSelection, ScaleSelection, SetHandlePositions, SetCagePose,
                             ResetPose, SetCoords, ReplaceCharacter, ReplaceCage, ReplaceScene, FlipCageOrientation,
                             SetAnimation, SetPins, PoseByPins, SetPosingTools, MirrorPose, ReplaceDocument>;

/// Applies a document change. Consecutive applies with the same non-zero `gesture` (one mouse drag)
/// make one undo step. Returns false, changing nothing, when the command cannot apply: pose edits
/// with the cage locked, no selection or no cage; shapes that do not match; empty meshes.
///
/// With coordinates None, pose edits move the cage alone and edit it: the rest cage moves with the
/// pose, and weights have to be computed again for the edited cage.
bool apply(AppState& s, const Command& c, std::uint64_t gesture = 0);
bool undo(AppState& s);
bool redo(AppState& s);
bool can_undo(const AppState& s);
bool can_redo(const AppState& s);
/// A new gesture id for apply() (one per drag).
std::uint64_t begin_gesture(AppState& s);

// ---- Selection (not undone) ----

enum class SelectOp { Add, Remove, Replace, Toggle };
/// Sizes the selection flags to the cage, clearing them when the vertex count changed.
void fit_selection(AppState& s);
/// Selects / deselects handle k (ignored when out of range).
void select_handle(AppState& s, int k, SelectOp op = SelectOp::Add);
void select_handles(AppState& s, const std::vector<int>& handles, SelectOp op = SelectOp::Add);
void select_all(AppState& s);
void deselect_all(AppState& s);
std::vector<int> selected_handles(const AppState& s);
/// Mean of the selected handles' current positions (zero when none).
Eigen::RowVector3d selection_centroid(const AppState& s);
/// The rows p of P mapped by p -> c + M (p - c), c their mean.
Eigen::MatrixXd transform_about_centroid(const Eigen::MatrixXd& P, const Eigen::Matrix3d& M);

// ---- Posing tools (posing_tools.cpp) ----

/// Where rotations and scalings of the selection turn: the selection's centroid, the picked point or
/// the 3D cursor (document.tools.pivot).
Eigen::RowVector3d pivot_point(const AppState& s);
/// The rest cage's mirror partners about document.tools.plane, found once per cage and plane; empty
/// when the cage is not symmetric about it (`problem` then says which vertex has no partner).
const std::vector<int>& mirror_partners_for(AppState& s, std::string* problem = nullptr);
/// Detects the character's mirror plane and checks the cage against it; on success sets it (one undo
/// step, symmetry on) and returns true; otherwise reports why (not symmetric, or the cage is not).
bool detect_symmetry(AppState& s);
/// Per handle, how much of an edit of the selection it takes: 1 selected, the falloff near it, 0 beyond.
Eigen::VectorXd edit_weights(const AppState& s);

// ---- Pins on the character (character_pins.cpp): posing by the character ----

/// Pins character vertex `vertex` where it is shown now (one undo step, or part of `gesture`); the
/// pin's index, that of the vertex's pin when it has one already, or -1 when it cannot (no character,
/// out of range).
int add_pin(AppState& s, long vertex, std::uint64_t gesture = 0);
bool remove_pin(AppState& s, int pin);
bool clear_pins(AppState& s);
/// Where the pinned vertices are shown now (#pins×3).
Eigen::MatrixXd pinned_vertex_positions(const AppState& s);
/// Moves pin `pin`'s target and poses the cage so that every pin follows (FitPoseSolver, set up once
/// per binding, pin set and hold set, and warm-started from the current pose). `final` false: the few
/// iterations of a drag step; true: the solve to convergence that ends a drag. Reports why and
/// returns false when it cannot: no binding, the cage locked, a failed solve.
bool move_pin(AppState& s, int pin, const Eigen::RowVector3d& target, bool final, std::uint64_t gesture = 0);
/// The cage vertices a pin drag keeps in place: the selected ones with PinSettings::hold_selection.
std::vector<int> pin_holds(const AppState& s);

// ---- Files (errors go to report(); a failed load changes nothing) ----

/// Reads a mesh file, reporting its warnings; null (with the error reported) when it cannot.
std::shared_ptr<const Mesh> read_mesh_file(AppState& s, const std::string& path);
bool load_character(AppState& s, const std::string& path);
bool load_cage(AppState& s, const std::string& path);
/// Both files at once (one undo step); used at start-up and by `view --mesh --cage`.
bool load_scene(AppState& s, const std::string& character_path, const std::string& cage_path);
/// A character and a cage already read (both files, or two meshes of a scene file) into the document
/// as one undo step: recent files, the cage check's warning, the status line and the background
/// binding as when opening them one by one. `recent` is the file to remember ("" for the two paths).
bool open_character_and_cage(AppState& s, std::shared_ptr<const Mesh> character, const std::string& character_path,
                             std::shared_ptr<const Mesh> cage, const std::string& cage_path,
                             const std::string& recent = "");
/// Writes the character as shown (deformed) / the cage in its current pose.
bool save_character(AppState& s, const std::string& path);
bool save_cage(AppState& s, const std::string& path);
/// Weights in the core's formats (weights_io.h) for the current character and cage.
bool load_weights(AppState& s, const std::string& path);
bool save_weights(AppState& s, const std::string& path);
bool load_camera(AppState& s, const std::string& path);
bool save_camera(AppState& s, const std::string& path);
/// Camera JSON through text (the clipboard).
std::string camera_text(const AppState& s);
bool paste_camera(AppState& s, const std::string& text);
/// A posed cage file (same vertex count) as the current pose.
bool load_pose(AppState& s, const std::string& path);
void add_recent_file(AppState& s, const std::string& path);
/// Opens a dropped or recent file by its kind: a mesh with more vertices than the current cage
/// becomes the character (so does any mesh without a character, and a smaller one without a cage
/// becomes the cage); otherwise `ui.pending_drop` asks which it is. `.txt` loads weights, `.json`
/// a camera, `.cagelab` a session (open_session).
void open_file(AppState& s, const std::string& path);

// ---- Weights ----

/// Changes a parameter of the coordinate types (coord_types.h; e.g. the grid of harmonic
/// coordinates), clamped to its range: forgets the weights of the types that take it and, when such a
/// type is shown, computes it again in the background. Ignored while a binding runs.
void set_coord_param(AppState& s, CoordParamId id, double value);
/// Computes the given kinds in the background for the current character and cage (kinds already
/// cached are skipped). False when there is nothing to bind, a job already runs, or all are cached.
bool start_compute_weights(AppState& s, std::vector<CoordKind> kinds);
void cancel_compute_weights(AppState& s);
/// Collects finished background results (call once a frame); true when the scene changed.
bool poll_weights(AppState& s);
/// With `ui.auto_bind` on, starts binding the document's coordinates in the background unless they are
/// cached (a running job for an older document is cancelled first).
void maybe_auto_bind(AppState& s);
/// Blocks until the background job ends, then polls (tests, batch runs).
void wait_for_weights(AppState& s);
/// The cached binding of `kind` for the current character and cage, or null.
std::shared_ptr<const Binding> cached_binding(const AppState& s, CoordKind kind);
/// The same for another rest cage (the comparison view's second cage).
std::shared_ptr<const Binding> cached_binding(const AppState& s, CoordKind kind,
                                              const std::shared_ptr<const Mesh>& cage);
/// Caches a binding read from a file for the current character and cage, in place of a cached one of
/// the same kind; `origin` names where it came from.
void replace_cached_binding(AppState& s, std::shared_ptr<const Binding> b, const std::string& origin);
/// Where the cached binding came from ("computed in 0.8 s", a file name), or "".
std::string binding_origin(const AppState& s, CoordKind kind);

// ---- Derived state ----

/// The last part of a path ("cage.obj"), as messages name files.
std::string file_name(const std::string& path);

/// Rebuilds the scene (binding lookup, pose, cage check) from the document.
void refresh_scene(AppState& s);
/// Looks up the binding of the document's coordinates again and poses the character with it (after the
/// coordinates or the cached bindings changed).
void rebuild_pose(AppState& s);
/// The character as shown: posed when bound, at rest otherwise (empty without a character).
const Eigen::MatrixXd& character_vertices(const AppState& s);
/// Per character vertex, the summed weights of the selected handles (empty without a binding).
std::vector<float> weight_field(const AppState& s);
/// The summed weight of the selected handles at one character vertex (0 without a binding).
double probe_weight(const AppState& s, int vertex);
/// The kind of the active binding (None when the character is not bound).
CoordKind bound_kind(const AppState& s);
/// Largest value of the weight field (for the normalised view), at least a tiny positive number.
float weight_field_max(const std::vector<float>& field);
/// Updates the "vertices outside the cage" count when the rest cage or character changed.
void update_cage_check(AppState& s);

// ---- View ----

/// Frames the character and the cage in the canvas.
void frame_all(AppState& s);
/// World radius of the handle spheres from the size slider.
double handle_radius(const AppState& s);

// ---- Messages ----

/// Logs to stderr; warnings and errors also open the message modal, info goes to the status line.
void report(AppState& s, MessageLevel level, const std::string& text);
inline void report_error(AppState& s, const std::string& text) { report(s, MessageLevel::Error, text); }

/// What the current mode does and which keys apply (the hint line).
std::string mode_hint(const AppState& s, Mode effective);
/// The canvas's hint line: what the mouse does in the active view (the second cage's handles in a
/// Second cage view, else mode_hint). Defined with the comparison views (app/state/compare_view.cpp).
std::string canvas_hint(const AppState& s, Mode effective);

}  // namespace cagelab::app
