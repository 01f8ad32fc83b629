#pragma once
// The animator: a keyframe track of cage poses, the playhead and playback, animation files, and the
// background jobs that export the frames as meshes (worker thread) or record them as images (on the
// GL thread, one frame per UI frame at a fixed time step, drawn by a FrameRenderer the viewer gives).
// Every pose change goes through apply(SetCagePose), so the posed character follows the same path as
// any other pose edit.
//
// The track itself is part of the document (Document::track, shared and immutable): every keyframe
// edit below builds an edited copy and applies it as SetAnimation, so Ctrl+Z / Ctrl+Y undo and redo
// it like a pose edit and it marks the document dirty. A playback or a scrub merges its pose changes
// into one undo step. The playhead, playback and selection here are view state, not undone.
#include <cstdint>
#include <memory>
#include <string>

#include "cagelab/frame_export.h"
#include "cagelab/keyframe_track.h"

namespace cagelab::render {
struct Image;
}

namespace cagelab::app {

struct AppState;
struct AnimationJob;  ///< an export or a recording in progress (animation_state.cpp)

/// Draws a recording's frames: the viewer's offscreen canvas (app/viewer/video_capture.h). The job
/// holds it and calls it on the GL thread, so the state itself needs no OpenGL.
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  /// The character and the cage as `s` shows them now, width × height pixels; throws on failure.
  virtual render::Image render(const AppState& s, int width, int height) = 0;
};

struct AnimationState {
  double time = 0.0;  ///< playhead, seconds
  bool playing = false;
  bool loop = true;
  double speed = 1.0;         ///< playback speed factor
  long selected = -1;         ///< keyframe highlighted in the list
  double new_key_time = -1;   ///< time for "Add keyframe" (negative: last + 1 s)
  std::uint64_t gesture = 0;  ///< undo merge id of the running playback / scrub
  std::string path;           ///< last animation file loaded or saved

  // Export frames (meshes)
  FrameExportOptions export_options;
  // Export glTF (morph targets, see gltf_export.h)
  bool gltf_every_frame = false;  ///< frames at gltf_fps instead of one sample per keyframe
  double gltf_fps = 30.0;
  bool gltf_with_cage = false;
  std::string gltf_path = "animation.glb";
  // Record (images)
  double record_fps = 30.0;
  bool record_video = false;  ///< MP4 through ffmpeg instead of a PNG sequence
  std::string record_folder = "frames";
  std::string record_video_path = "animation.mp4";
  /// Record was pressed: the viewer starts the recording with a renderer of its GL context.
  bool record_requested = false;

  std::shared_ptr<AnimationJob> job;
};

/// The document's keyframe track.
const KeyframeTrack& animation_track(const AppState& s);
/// Keeps the playhead, the selected keyframe and playback valid for the document's track (after an
/// edit, an undo or a redo).
void follow_animation_track(AppState& s);

/// Where "Add keyframe" puts a key by default: last keyframe + 1 s (0 for an empty track).
double default_keyframe_time(const AppState& s);
/// Adds the current cage pose as a keyframe at `time`; false (with a message) when the time is taken
/// or invalid, or the track belongs to another cage.
bool add_keyframe(AppState& s, double time);
bool remove_keyframe(AppState& s, size_t i);
/// Moves keyframe i to `time` (the list stays sorted; `selected` follows it).
bool set_keyframe_time(AppState& s, size_t i, double time);
/// Replaces keyframe i's pose by the current cage pose.
bool update_keyframe_pose(AppState& s, size_t i);
/// Linear or smooth in-betweens; the cage follows at the playhead (one undo step for both).
bool set_animation_interpolation(AppState& s, Interpolation interpolation);
/// Removes every keyframe (one undo step).
bool clear_keyframes(AppState& s);
/// Sets the playhead to t (clamped to the timeline) and the cage pose to the track's pose there.
/// Pose changes with the same non-zero gesture merge into one undo step.
bool seek_animation(AppState& s, double t, std::uint64_t gesture = 0);
/// The playhead to keyframe i and the cage to its pose.
bool jump_to_keyframe(AppState& s, size_t i);
/// Jumps to the first keyframe after / before the playhead; false when there is none.
bool next_keyframe(AppState& s);
bool previous_keyframe(AppState& s);
void toggle_playback(AppState& s);
/// Advances a running playback by dt seconds of wall time (× speed), looping or stopping at the end.
bool advance_playback(AppState& s, double dt);

/// Loads an animation file for the current cage; a file for another cage or a malformed one is
/// refused with an error message and changes nothing.
bool load_animation(AppState& s, const std::string& path);
bool save_animation(AppState& s, const std::string& path);

/// Starts writing the meshes of the animation on a worker thread (options from s.animation).
bool start_export_frames(AppState& s);
/// Starts writing the animation as glTF morph targets (gltf_export.h) to s.animation.gltf_path on a
/// worker thread: one sample per keyframe, or frames at gltf_fps; the cage too with gltf_with_cage.
bool start_export_gltf(AppState& s);
/// Starts recording the animation at s.animation.record_fps and the canvas size (rounded down to
/// even for a video), drawn by `renderer`; step_animation_job() renders one frame per call.
bool start_recording(AppState& s, std::unique_ptr<FrameRenderer> renderer);
/// Call once a UI frame (with the GL context current while recording): renders the next recorded
/// frame, collects a finished export and reports its outcome.
void step_animation_job(AppState& s);
void cancel_animation_job(AppState& s);
bool animation_job_running(const AppState& s);
/// Fraction done (0..1) and a label ("exporting frames", "recording 12/31").
double animation_job_progress(const AppState& s, std::string* label = nullptr);

}  // namespace cagelab::app
