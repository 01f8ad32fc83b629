#include "app/state/animation_state.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "app/state/app_state.h"
#include "app/state/commands.h"
#include "app/io/gltf_export.h"
#include "app/io/video_export.h"
#include "cagelab/animation_io.h"

namespace cagelab::app {

struct AnimationJob {
  enum class Kind { Export, Gltf, Record } kind = Kind::Export;
  std::atomic<double> progress{0.0};
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};

  // Export (worker thread)
  std::thread worker;
  std::mutex mutex;
  Status result;  ///< guarded by mutex until done
  long files = 0;

  // Record (GL thread)
  std::unique_ptr<FrameRenderer> renderer;
  FrameWriter writer;
  KeyframeTrack track;
  long frame = 0, frames = 0;
  double fps = 30;
  int width = 0, height = 0;
  std::uint64_t gesture = 0;
  std::string target;

  ~AnimationJob() {
    cancel = true;
    if (worker.joinable()) worker.join();
    // The GL context may already be gone when the application closes mid-recording: the GPU objects
    // are left to the driver rather than deleted without a context.
    if (renderer) (void)renderer.release();
  }
};

namespace {

bool track_matches_cage(AppState& s) {
  const KeyframeTrack& track = animation_track(s);
  const long n = track.cage_vertex_count();
  if (n != 0 && n != s.cage_vertex_count() && !track.empty()) {
    report_error(s, "the animation is for a cage of " + std::to_string(n) + " vertices, the cage has " +
                        std::to_string(s.cage_vertex_count()) + ": load or clear the animation first");
    return false;
  }
  return true;
}

/// Applies an edited copy of the document's track as one undo step (merged into `gesture` when
/// non-zero). `edit` changes the copy and returns its Status; a failure is reported and changes nothing.
template <class Edit>
bool edit_track(AppState& s, Edit edit, std::uint64_t gesture = 0) {
  auto track = std::make_shared<KeyframeTrack>(animation_track(s));
  const Status st = edit(*track);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  return apply(s, SetAnimation{std::move(track)}, gesture);
}

}  // namespace

const KeyframeTrack& animation_track(const AppState& s) {
  static const KeyframeTrack empty;
  return s.document.track ? *s.document.track : empty;
}

void follow_animation_track(AppState& s) {
  AnimationState& a = s.animation;
  const KeyframeTrack& track = animation_track(s);
  if (a.selected >= static_cast<long>(track.size())) a.selected = static_cast<long>(track.size()) - 1;
  a.time = std::clamp(a.time, 0.0, track.duration());
  if (track.size() < 2) a.playing = false;
  a.new_key_time = -1;  // "Add keyframe" proposes last + 1 s again
}

double default_keyframe_time(const AppState& s) {
  const KeyframeTrack& track = animation_track(s);
  return track.empty() ? 0.0 : track.duration() + 1.0;
}

bool add_keyframe(AppState& s, double time) {
  if (!s.has_cage()) {
    report_error(s, "load a cage before adding keyframes");
    return false;
  }
  if (!track_matches_cage(s)) return false;
  size_t i = 0;
  const long n = s.cage_vertex_count();
  const Eigen::MatrixXd& pose = s.document.cage_pose;
  const bool added = edit_track(s, [&](KeyframeTrack& t) {
    if (t.empty()) {  // a fresh track for this cage, keeping the chosen interpolation
      const Interpolation interp = t.interpolation();
      t = KeyframeTrack(n);
      t.set_interpolation(interp);
    }
    return t.add(time, pose, &i);
  });
  if (!added) return false;
  s.animation.selected = static_cast<long>(i);
  s.animation.time = time;
  return true;
}

bool remove_keyframe(AppState& s, size_t i) {
  if (i >= animation_track(s).size()) return false;
  return edit_track(s, [&](KeyframeTrack& t) { return t.remove(i); });
}

bool set_keyframe_time(AppState& s, size_t i, double time) {
  const KeyframeTrack& track = animation_track(s);
  if (i < track.size() && track.keyframe(i).time == time) return true;  // unchanged: no undo step
  size_t j = 0;
  if (!edit_track(s, [&](KeyframeTrack& t) { return t.set_time(i, time, &j); })) return false;
  s.animation.selected = static_cast<long>(j);
  return true;
}

bool update_keyframe_pose(AppState& s, size_t i) {
  if (!track_matches_cage(s)) return false;
  const KeyframeTrack& track = animation_track(s);
  if (i < track.size() && track.keyframe(i).pose == s.document.cage_pose) return true;
  const Eigen::MatrixXd& pose = s.document.cage_pose;
  return edit_track(s, [&](KeyframeTrack& t) { return t.set_pose(i, pose); });
}

bool set_animation_interpolation(AppState& s, Interpolation interpolation) {
  if (animation_track(s).interpolation() == interpolation) return true;
  const std::uint64_t gesture = begin_gesture(s);
  if (!edit_track(
          s,
          [&](KeyframeTrack& t) {
            t.set_interpolation(interpolation);
            return Status::success();
          },
          gesture))
    return false;
  seek_animation(s, s.animation.time, gesture);
  return true;
}

bool clear_keyframes(AppState& s) {
  const KeyframeTrack& track = animation_track(s);
  if (track.empty()) return false;
  KeyframeTrack cleared;
  cleared.set_interpolation(track.interpolation());
  if (!apply(s, SetAnimation{std::make_shared<const KeyframeTrack>(std::move(cleared))})) return false;
  s.animation.selected = -1;
  s.animation.time = 0;
  return true;
}

bool seek_animation(AppState& s, double t, std::uint64_t gesture) {
  AnimationState& a = s.animation;
  const KeyframeTrack& track = animation_track(s);
  if (track.empty() || !s.has_cage() || track.cage_vertex_count() != s.cage_vertex_count()) return false;
  if (!std::isfinite(t)) return false;
  a.time = std::clamp(t, 0.0, track.duration());
  Eigen::MatrixXd pose = track.sample(a.time);
  if (pose == s.document.cage_pose) return true;
  return apply(s, SetCagePose{std::move(pose)}, gesture);
}

bool jump_to_keyframe(AppState& s, size_t i) {
  if (i >= animation_track(s).size()) return false;
  s.animation.selected = static_cast<long>(i);
  return seek_animation(s, animation_track(s).keyframe(i).time);
}

bool next_keyframe(AppState& s) {
  const auto& keys = animation_track(s).keyframes();
  for (size_t i = 0; i < keys.size(); ++i)
    if (keys[i].time > s.animation.time + kMinKeyframeGap) return jump_to_keyframe(s, i);
  return false;
}

bool previous_keyframe(AppState& s) {
  const auto& keys = animation_track(s).keyframes();
  for (size_t i = keys.size(); i-- > 0;)
    if (keys[i].time < s.animation.time - kMinKeyframeGap) return jump_to_keyframe(s, i);
  return false;
}

void toggle_playback(AppState& s) {
  AnimationState& a = s.animation;
  if (a.playing) {
    a.playing = false;
    return;
  }
  const KeyframeTrack& track = animation_track(s);
  if (track.size() < 2) {
    report(s, MessageLevel::Info, "add at least two keyframes to play the animation");
    return;
  }
  if (a.time >= track.duration()) a.time = 0.0;
  a.gesture = begin_gesture(s);
  a.playing = true;
  seek_animation(s, a.time, a.gesture);
}

bool advance_playback(AppState& s, double dt) {
  AnimationState& a = s.animation;
  if (!a.playing) return false;
  const KeyframeTrack& track = animation_track(s);
  const double d = track.duration();
  if (track.size() < 2 || !(d > 0)) {
    a.playing = false;
    return false;
  }
  double t = a.time + std::max(0.0, dt) * a.speed;
  if (t > d) {
    if (a.loop)
      t = std::fmod(t, d);
    else {
      t = d;
      a.playing = false;
    }
  }
  return seek_animation(s, t, a.gesture);
}

bool load_animation(AppState& s, const std::string& path) {
  if (!s.has_cage()) {
    report_error(s, path + ": load a cage before its animation");
    return false;
  }
  auto track = std::make_shared<KeyframeTrack>(s.cage_vertex_count());
  track->set_interpolation(animation_track(s).interpolation());
  const Status st = read_animation(path, s.document.cage->V, *track);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  for (const std::string& w : st.warnings) report(s, MessageLevel::Warning, w);
  // The new track and the cage at its start: one undo step.
  const std::uint64_t gesture = begin_gesture(s);
  apply(s, SetAnimation{track}, gesture);
  AnimationState& a = s.animation;
  a.playing = false;
  a.selected = track->empty() ? -1 : 0;
  a.path = path;
  a.time = 0.0;
  a.new_key_time = -1;
  seek_animation(s, 0.0, gesture);
  report(s, MessageLevel::Info,
         path + ": " + std::to_string(track->size()) + " keyframes over " + std::to_string(track->duration()) + " s");
  return true;
}

bool save_animation(AppState& s, const std::string& path) {
  if (!s.has_cage() || animation_track(s).empty()) {
    report_error(s, "no keyframes to save");
    return false;
  }
  if (!track_matches_cage(s)) return false;
  const Status st = write_animation(path, animation_track(s), s.document.cage->V);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.animation.path = path;
  report(s, MessageLevel::Info, "saved " + path);
  return true;
}

// ---- Jobs ----

bool animation_job_running(const AppState& s) { return s.animation.job != nullptr; }

double animation_job_progress(const AppState& s, std::string* label) {
  const AnimationJob* j = s.animation.job.get();
  if (!j) return 0.0;
  if (label) {
    if (j->kind == AnimationJob::Kind::Export)
      *label = "exporting frames";
    else if (j->kind == AnimationJob::Kind::Gltf)
      *label = "exporting glTF";
    else
      *label = "recording frame " + std::to_string(j->frame) + "/" + std::to_string(j->frames);
  }
  return j->progress.load();
}

void cancel_animation_job(AppState& s) {
  if (s.animation.job) s.animation.job->cancel = true;
}

namespace {

/// No job running, keyframes for this cage: else false (with a message for a missing track).
bool can_start_export(AppState& s) {
  if (s.animation.job) return false;
  if (animation_track(s).empty() || !s.has_cage()) {
    report_error(s, "no keyframes to export");
    return false;
  }
  return track_matches_cage(s);
}

}  // namespace

bool start_export_frames(AppState& s) {
  AnimationState& a = s.animation;
  if (!can_start_export(s)) return false;
  FrameExportOptions opt = a.export_options;
  if (opt.character && !s.scene.binding) {
    report_error(s, "exporting the character needs weights: compute them first, or export the cage only");
    return false;
  }
  auto job = std::make_shared<AnimationJob>();
  job->kind = AnimationJob::Kind::Export;
  // Copies: the document may change while the worker runs.
  std::shared_ptr<const KeyframeTrack> track = s.document.track;
  auto character = s.document.character ? s.document.character : std::make_shared<const Mesh>();
  auto cage = s.document.cage;
  auto binding = s.scene.binding;
  AnimationJob* j = job.get();
  job->worker = std::thread([j, track, character, cage, binding, opt] {
    std::vector<std::string> written;
    const Status st = export_frames(
        *track, *character, *cage, opt.character ? binding.get() : nullptr, opt,
        [j](double f) {
          j->progress = f;
          return !j->cancel.load();
        },
        &written);
    {
      std::lock_guard<std::mutex> lock(j->mutex);
      j->result = st;
      j->files = static_cast<long>(written.size());
    }
    j->done = true;
  });
  a.job = std::move(job);
  return true;
}

bool start_export_gltf(AppState& s) {
  AnimationState& a = s.animation;
  if (!can_start_export(s)) return false;
  if (!s.has_character() || !s.scene.binding) {
    report_error(s, "exporting glTF needs the character bound: compute the weights first");
    return false;
  }
  GltfExportOptions opt;
  opt.fps = a.gltf_every_frame ? a.gltf_fps : 0.0;
  opt.with_cage = a.gltf_with_cage;
  const std::string path = a.gltf_path;
  auto job = std::make_shared<AnimationJob>();
  job->kind = AnimationJob::Kind::Gltf;
  job->target = path;
  std::shared_ptr<const KeyframeTrack> track = s.document.track;
  auto character = s.document.character;
  auto binding = s.scene.binding;
  AnimationJob* j = job.get();
  job->worker = std::thread([j, track, character, binding, opt, path] {
    const Status st = export_animation_gltf(*character, *binding, *track, opt, path, [j](double f) {
      j->progress = f;
      return !j->cancel.load();
    });
    {
      std::lock_guard<std::mutex> lock(j->mutex);
      j->result = st;
    }
    j->done = true;
  });
  a.job = std::move(job);
  return true;
}

bool start_recording(AppState& s, std::unique_ptr<FrameRenderer> renderer) {
  AnimationState& a = s.animation;
  if (a.job || !renderer) return false;
  if (animation_track(s).empty() || !s.has_cage()) {
    report_error(s, "no keyframes to record");
    return false;
  }
  if (!track_matches_cage(s)) return false;
  if (!(a.record_fps > 0)) {
    report_error(s, "the frame rate must be positive");
    return false;
  }
  auto job = std::make_shared<AnimationJob>();
  job->kind = AnimationJob::Kind::Record;
  job->track = animation_track(s);
  job->fps = a.record_fps;
  job->frames = job->track.frame_count(a.record_fps);
  job->width = std::max(2, s.ui.canvas_width);
  job->height = std::max(2, s.ui.canvas_height);
  if (a.record_video) {
    job->width -= job->width % 2;
    job->height -= job->height % 2;
  }
  job->target = a.record_video ? a.record_video_path : a.record_folder;
  const Status st = a.record_video ? job->writer.open_video(a.record_video_path, job->width, job->height, job->fps)
                                   : job->writer.open_png_sequence(a.record_folder);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  a.playing = false;
  job->gesture = begin_gesture(s);
  job->renderer = std::move(renderer);
  a.job = std::move(job);
  return true;
}

namespace {

void finish_job(AppState& s, const Status& st, const std::string& done_text) {
  s.animation.job.reset();
  if (!st)
    report_error(s, st.message);
  else
    report(s, MessageLevel::Info, done_text);
}

void step_recording(AppState& s, AnimationJob& j) {
  if (j.cancel) {
    j.writer.cancel();
    j.renderer.reset();
    finish_job(s, Status::success(), "recording cancelled after " + std::to_string(j.frame) + " frames");
    return;
  }
  try {
    const double t = frame_time(j.frame, j.fps);
    s.animation.time = t;
    Eigen::MatrixXd pose = j.track.sample(t);
    if (pose != s.document.cage_pose) apply(s, SetCagePose{std::move(pose)}, j.gesture);
    const render::Image img = j.renderer->render(s, j.width, j.height);
    const Status st = j.writer.write(img);
    if (!st) {
      j.writer.cancel();
      j.renderer.reset();
      finish_job(s, st, "");
      return;
    }
  } catch (const std::exception& e) {
    j.writer.cancel();
    j.renderer.reset();
    finish_job(s, Status::error(e.what()), "");
    return;
  }
  ++j.frame;
  j.progress = j.frames > 0 ? double(j.frame) / double(j.frames) : 1.0;
  if (j.frame >= j.frames) {
    j.renderer.reset();
    const Status st = j.writer.finish();
    const long n = j.frame;
    const std::string target = j.target;
    finish_job(s, st, "recorded " + std::to_string(n) + " frames to " + target);
  }
}

}  // namespace

void step_animation_job(AppState& s) {
  if (!s.animation.job) return;
  AnimationJob& j = *s.animation.job;
  if (j.kind == AnimationJob::Kind::Record) {
    step_recording(s, j);
    return;
  }
  if (!j.done) return;
  j.worker.join();
  Status st;
  long files = 0;
  {
    std::lock_guard<std::mutex> lock(j.mutex);
    st = j.result;
    files = j.files;
  }
  if (j.kind == AnimationJob::Kind::Gltf) {
    const std::string target = j.target;
    if (j.cancel)
      finish_job(s, Status::success(), "glTF export cancelled; " + target + " is unchanged");
    else
      finish_job(s, st, "exported the animation to " + target);
    return;
  }
  const std::string folder = s.animation.export_options.directory;
  if (j.cancel) {
    finish_job(s, Status::success(), "export cancelled after " + std::to_string(files) + " files");
    return;
  }
  finish_job(s, st, "exported " + std::to_string(files) + " files to " + folder);
}

}  // namespace cagelab::app
