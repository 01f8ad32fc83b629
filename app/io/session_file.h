#pragma once
// The `.cagelab` session file as data: what a session holds, its JSON text, and the checks a read
// makes. No AppState, GL or ImGui here (standard library, Eigen, nlohmann-json and the core), so the
// fuzzer compiles this file alone; session.h turns it into and out of the viewer's state.
//
//   {
//     "cagelab_session": 1,
//     "character": "walk.obj",            // or "scene": {"path": "walk.fbx", "character": -1, "cage": -1}
//     "cage": "walk_cage.obj",            //   (-1 = the node named Character / Cage, else the entry number)
//     "coords": "mvc",                    // none or a token of the table (coord_types.h)
//     "coord_params": {"grid": 64},       // the types' parameters (optional)
//     "cage_vertex_count": 8,
//     "pose": [[x, y, z], ...],           // #C rows, full precision
//     "pins": [{"vertex": 12, "target": [x, y, z]}],   // pins on the character (optional)
//     "posing": {"pivot": "selection", "point": [x, y, z], "cursor": [x, y, z], "symmetry": false,
//                "plane": {"normal": [1, 0, 0], "offset": 0}, "falloff": 0},   // (optional)
//     "animation": {"interpolation": "linear", "time": 0.5, "keyframes": [{"time": 0, "pose": [[...]]}]},
//     "camera": {"target": [x, y, z], "distance": d, "rotation": [w, x, y, z], "fov_y_degrees": f},
//     "view": {"draw_character": true, ...}
//   }
//
// Paths are written relative to the session file's folder when they are inside it or near it, and
// read relative to it; a read returns them absolute.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "cagelab/coord_types.h"
#include "cagelab/keyframe_track.h"
#include "cagelab/pose_pin.h"
#include "cagelab/symmetry.h"
#include "cagelab/status.h"
#include "render/render_options.h"

namespace cagelab::app {

/// Largest session file read (bytes): a pose and keyframes of a large cage fit many times over.
constexpr std::size_t kMaxSessionBytes = std::size_t(512) << 20;

struct SessionCamera {
  std::array<double, 3> target{0.0, 0.0, 0.0};
  double distance = 3.0;
  std::array<double, 4> rotation{1.0, 0.0, 0.0, 0.0};  ///< w, x, y, z (camera-to-world)
  double fov_y_degrees = 35.0;
};

struct SessionView {
  render::RenderOptions render;
  double handle_size_percent = 0.5;
  bool normalise_weights = false;
  bool weight_probe = true;
};

struct SessionData {
  std::string character_path;  ///< absolute after a read; empty when the session comes from a scene
  std::string cage_path;
  std::string scene_path;     ///< a scene file (FBX, glTF, ...) holding both, or empty
  long scene_character = -1;  ///< entry of the scene (-1: the node named Character)
  long scene_cage = -1;       ///< entry of the scene (-1: the node named Cage)
  CoordKind coords = CoordKind::MeanValue;
  CoordParams coord_params;   ///< the parameters of the coordinate types (the harmonic grid)
  Eigen::MatrixXd cage_pose;  ///< #C×3
  std::vector<PosePin> pins;  ///< pins on the character (distinct vertices; checked against it when applied)
  /// The posing tools (app_state.h's PosingTools, as plain data here).
  int pivot = 0;  ///< 0 selection centre, 1 picked point, 2 3D cursor
  Eigen::RowVector3d pivot_point = Eigen::RowVector3d::Zero();
  Eigen::RowVector3d cursor = Eigen::RowVector3d::Zero();
  bool symmetry = false;
  MirrorPlane plane;
  double falloff = 0.0;
  Interpolation interpolation = Interpolation::Linear;
  std::vector<Keyframe> keyframes;  ///< sorted by time, each pose #C×3
  double animation_time = 0.0;
  SessionCamera camera;
  bool has_camera = true;  ///< false for a session file without "camera" (the viewer frames the scene)
  SessionView view;
  std::string autosave_of;  ///< in an autosave: the session file it stands in for ("" when untitled)
};

/// The session as JSON text; paths are written relative to `session_folder` where possible.
std::string session_to_json(const SessionData& d, const std::string& session_folder);

/// Parses a session's text. `name` names the file in messages (with the JSON line and byte when the
/// text is not JSON); relative paths are taken from `session_folder`. Checks every type and range,
/// that every pose has `cage_vertex_count` finite rows, that keyframe times are valid, and (when
/// `check_files`) that the referenced files exist and are files. `out` is untouched on failure.
Status session_from_json(const std::string& text, const std::string& name, const std::string& session_folder,
                         SessionData& out, bool check_files = true);

/// Reads a session file (see session_from_json): refuses folders, missing and unreadable files and
/// files over kMaxSessionBytes. `out` is untouched on failure.
Status read_session_file(const std::string& path, SessionData& out);
/// Writes a session file atomically (io/atomic_write.h).
Status write_session_file(const std::string& path, const SessionData& d);

}  // namespace cagelab::app
