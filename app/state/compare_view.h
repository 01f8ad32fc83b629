#pragma once
// The comparison view: the canvas split into two or four views of the same character, each deformed
// by its own binding, plus the Metrics window's table. No OpenGL or input here: the viewer lays the
// views out, compare_input.h routes the mouse and keys, compare_renderer.h draws them, and the tests
// drive the state directly.
//
// Modes:
//   - Deformation: the same cage with a different coordinate type per view;
//   - Weights: the same, with the weight view of the selected handles on in every view;
//   - Second cage: views 2–4 bind the character to a second cage that has its own pose.
// View 1 is always the document's view (its coordinates, its binding, ViewState::camera). In the
// first two modes the views share the cage, so selection and deformation show in every view.
//
// The bindings the views need are computed by the background worker (UiState::worker) and cached
// with the others (AppState::bindings); each view keeps its own PosedCharacter following the pose.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "cagelab/coord_types.h"
#include "cagelab/mesh.h"
#include "cagelab/metrics.h"
#include "render/camera.h"

namespace cagelab {
class Binding;
class PosedCharacter;
}  // namespace cagelab

namespace cagelab::app {

struct AppState;

enum class CompareLayout { Single, Two, Four };
enum class CompareMode { Deformation, Weights, SecondCage };
const char* compare_layout_label(CompareLayout l);  ///< "Single", "Two side by side", "Four"
const char* compare_mode_label(CompareMode m);      ///< "Coordinate types", "Handle weights", "Second cage"
int view_count(CompareLayout l);                    ///< 1, 2 or 4

constexpr int kMaxViews = 4;

/// One view of the split canvas.
struct CompareViewSlot {
  CoordKind kind = CoordKind::MeanValue;    ///< views 2–4; view 1 shows Document::coords
  render::Camera camera;                    ///< views 2–4 with unlinked cameras; view 1 uses ViewState::camera
  int x = 0, y = 0, width = 1, height = 1;  ///< framebuffer pixels, window top-left origin
};

/// The character deformed by one cached binding, following a cage pose.
struct ComparePose {
  ComparePose();
  ~ComparePose();
  ComparePose(ComparePose&&) noexcept;
  ComparePose& operator=(ComparePose&&) noexcept;
  std::shared_ptr<const Mesh> character, cage;
  CoordKind kind = CoordKind::None;
  std::shared_ptr<const Binding> binding;
  std::unique_ptr<PosedCharacter> posed;
  std::uint64_t revision = 1;  ///< bumped whenever the posed vertices change
  bool used = false;           ///< needed in the last update (the others are dropped)
};

/// The cage of the Second cage mode: its own rest mesh, pose and selection, and an undo history of
/// its poses apart from the document's (Ctrl+Z in a Second cage view undoes its last drag).
struct SecondCage {
  static constexpr size_t kUndoDepth = 200;
  std::shared_ptr<const Mesh> mesh;
  std::string path;
  Eigen::MatrixXd pose;  ///< #C×3
  std::vector<std::uint8_t> selected;
  std::uint64_t revision = 1;                           ///< pose or selection changed
  std::vector<Eigen::MatrixXd> undo_poses, redo_poses;  ///< poses before each drag / rest, newest last
};

/// One row of the Metrics window: the numbers of `cagelab compare` for one binding.
struct MetricsRow {
  CoordKind kind = CoordKind::None;
  double bind_seconds = 0;  ///< 0 when the weights came from a file
  long long weight_bytes = 0;
  WeightMetrics metrics;
  double rest_error = 0;
};

struct MetricsEntry {
  std::shared_ptr<const Binding> binding;
  std::shared_ptr<const Mesh> character, cage;
  std::future<MetricsRow> pending;  ///< valid while the row is computed in the background
  bool ready = false;
  MetricsRow row;
};

/// The current pose's difference of one coordinate type from the reference (the document's type).
struct PoseDifferenceRow {
  CoordKind kind = CoordKind::None;
  DeformationDifference difference;
};

struct CompareState {
  CompareState();
  ~CompareState();
  CompareState(const CompareState&) = delete;
  CompareState& operator=(const CompareState&) = delete;

  CompareLayout layout = CompareLayout::Single;
  CompareMode mode = CompareMode::Deformation;
  bool link_cameras = true;
  std::array<CompareViewSlot, kMaxViews> views;
  int active_view = 0;  ///< the view under the mouse, or of the running drag: it gets the input
  int canvas_x = 0, canvas_y = 0, canvas_width = 1, canvas_height = 1;  ///< the whole split canvas

  // Difference heat map, on the last view of the layout.
  bool show_difference = false;
  CoordKind difference_a = CoordKind::MeanValue, difference_b = CoordKind::Green;
  double difference_range = 0.02;  ///< distance (bbox diagonals) at the red end of the colour map
  std::vector<float> difference;   ///< per vertex: distance / bbox diagonal / difference_range
  bool has_difference = false;
  DeformationDifference difference_stats;
  std::uint64_t difference_revision = 1;

  SecondCage second;
  bool bind_requested = false;  ///< bind what the views miss when the worker is free
  std::vector<ComparePose> poses;
  std::uint64_t difference_inputs[2] = {0, 0};
  double difference_inputs_range = 0;
  std::uint64_t next_revision = std::uint64_t(1) << 32;  ///< pose revisions, apart from Revisions' counters
  bool second_drag = false;                              ///< a second-cage handle is being dragged
  double second_last_x = 0, second_last_y = 0;

  // Metrics window
  bool show_metrics = false;
  std::vector<MetricsEntry> metrics;
  std::vector<PoseDifferenceRow> pose_differences;  ///< against Document::coords, for the current pose
};

// ---- Layout ----

bool comparing(const AppState& s);  ///< more than one view
void set_compare_layout(AppState& s, CompareLayout layout);
void set_compare_mode(AppState& s, CompareMode mode);
/// Splits the canvas rectangle (framebuffer pixels, window top-left origin) into the views, picks the
/// view under the mouse (mx, my in the same frame) unless a drag runs, and narrows UiState's canvas to
/// it, so that picking, dragging and framing work in that view.
void layout_compare_views(AppState& s, int x, int y, int width, int height, double mx, double my);
/// The coordinate type that view k shows.
CoordKind view_kind(const AppState& s, int k);
/// The camera of view k (ViewState::camera when linked or k = 0).
const render::Camera& view_camera(const AppState& s, int k);
/// The rest cage (and its pose / selection) drawn in view k.
std::shared_ptr<const Mesh> view_cage(const AppState& s, int k);
const Eigen::MatrixXd& view_cage_pose(const AppState& s, int k);
const std::vector<std::uint8_t>& view_selection(const AppState& s, int k);
bool view_uses_second_cage(const AppState& s, int k);
/// The character as view k shows it: posed by the view's binding, or at rest until it is computed;
/// `revision` changes whenever the vertices do.
const Eigen::MatrixXd& view_vertices(const AppState& s, int k, std::uint64_t* revision = nullptr);
bool view_is_bound(const AppState& s, int k);
/// The view with the difference heat map, or -1.
int difference_view(const AppState& s);
/// Per-vertex values of view k (heat map or weights of the selected handles) and a key that changes
/// with them; empty when the view shows none.
std::vector<float> view_values(const AppState& s, int k);
std::uint64_t view_values_key(const AppState& s, int k);

/// Links or unlinks the cameras (unlinking starts every view at the linked camera).
void set_link_cameras(AppState& s, bool linked);

// ---- Second cage ----

/// Reads a cage for the Second cage mode (pose at rest, nothing selected) and binds it in the background.
bool load_second_cage(AppState& s, const std::string& path);
void reset_second_pose(AppState& s);
/// Remembers the second cage's pose before a change (a drag, the rest pose), for undo_second_pose.
void push_second_undo(AppState& s);
/// Undo / redo of the second cage's pose; false when there is nothing to undo / redo.
bool undo_second_pose(AppState& s);
bool redo_second_pose(AppState& s);
/// Moves the selected handles of the second cage by d (world units).
void translate_second_selection(AppState& s, const Eigen::RowVector3d& d);
/// Maps the selected handles of the second cage by p -> c + M (p - c), c their centroid; false when
/// nothing is selected or the result is not finite.
bool transform_second_selection(AppState& s, const Eigen::Matrix3d& M);

// ---- Per frame ----

/// Starts the bindings the views and the Metrics window need, follows the poses, rebuilds the heat map
/// and collects finished metrics rows. Once a frame, before drawing.
void update_compare(AppState& s);
/// Binds the coordinate types missing for the views (and, with `all_types`, every type) in the background.
void request_compare_bindings(AppState& s, bool all_types = false);

// ---- Metrics ----

/// The Metrics window's numbers for one binding of (character, cage): what `cagelab compare` prints.
MetricsRow compute_metrics_row(const Mesh& character, const Mesh& cage, const Binding& binding, double bind_seconds);
/// The finished metrics row of `kind` for the current character and cage, or null.
const MetricsRow* metrics_row(const AppState& s, CoordKind kind);
/// True while any row is computed in the background.
bool metrics_pending(const AppState& s);
/// Blocks until the pending rows are done, then collects them (tests).
void wait_for_metrics(AppState& s);

/// The coordinate types the comparison offers: every type of the table, in its order.
inline std::vector<CoordKind> compare_kinds() {
  std::vector<CoordKind> kinds;
  for (const CoordType& t : coord_types()) kinds.push_back(t.kind);
  return kinds;
}

}  // namespace cagelab::app
