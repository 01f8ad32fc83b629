#include "app/animation_state.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "app/app_state.h"
#include "app/commands.h"
#include "app/video_export.h"
#include "cagelab/animation_io.h"
#include "render/canvas.h"

namespace cagelab::app {

struct AnimationJob {
  enum class Kind { Export, Record } kind = Kind::Export;
  std::atomic<double> progress{0.0};
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};

  // Export (worker thread)
  std::thread worker;
  std::mutex mutex;
  Status result;  ///< guarded by mutex until done
  long files = 0;

  // Record (GL thread)
  std::unique_ptr<render::Canvas> canvas;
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
    if (canvas) (void)canvas.release();
  }
};

namespace {

bool track_matches_cage(AppState& s) {
  const long n = s.animation.track.cage_vertex_count();
  if (n != 0 && n != s.cage_vertex_count() && !s.animation.track.empty()) {
    report_error(s, "the animation is for a cage of " + std::to_string(n) + " vertices, the cage has " +
                        std::to_string(s.cage_vertex_count()) + ": load or clear the animation first");
    return false;
  }
  return true;
}

}  // namespace

void mark_animation_changed(AppState& s) {
  s.dirty = true;
  ++s.document_revision;
}

double default_keyframe_time(const AppState& s) {
  return s.animation.track.empty() ? 0.0 : s.animation.track.duration() + 1.0;
}

bool add_keyframe(AppState& s, double time) {
  if (!s.has_cage()) {
    report_error(s, "load a cage before adding keyframes");
    return false;
  }
  AnimationState& a = s.animation;
  if (a.track.empty()) {  // a fresh track for this cage, keeping the chosen interpolation
    const Interpolation interp = a.track.interpolation();
    a.track = KeyframeTrack(s.cage_vertex_count());
    a.track.set_interpolation(interp);
  }
  if (!track_matches_cage(s)) return false;
  size_t i = 0;
  const Status st = a.track.add(time, s.document.cage_pose, &i);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  a.selected = static_cast<long>(i);
  a.time = time;
  mark_animation_changed(s);
  return true;
}

bool remove_keyframe(AppState& s, size_t i) {
  AnimationState& a = s.animation;
  if (!a.track.remove(i)) return false;
  if (a.selected >= static_cast<long>(a.track.size())) a.selected = static_cast<long>(a.track.size()) - 1;
  a.time = std::min(a.time, a.track.duration());
  mark_animation_changed(s);
  return true;
}

bool set_keyframe_time(AppState& s, size_t i, double time) {
  size_t j = 0;
  const Status st = s.animation.track.set_time(i, time, &j);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.animation.selected = static_cast<long>(j);
  mark_animation_changed(s);
  return true;
}

bool update_keyframe_pose(AppState& s, size_t i) {
  if (!track_matches_cage(s)) return false;
  const Status st = s.animation.track.set_pose(i, s.document.cage_pose);
  if (!st) report_error(s, st.message);
  else
    mark_animation_changed(s);
  return st.ok;
}

bool seek_animation(AppState& s, double t, std::uint64_t gesture) {
  AnimationState& a = s.animation;
  if (a.track.empty() || !s.has_cage() || a.track.cage_vertex_count() != s.cage_vertex_count()) return false;
  if (!std::isfinite(t)) return false;
  a.time = std::clamp(t, 0.0, a.track.duration());
  Eigen::MatrixXd pose = a.track.sample(a.time);
  if (pose == s.document.cage_pose) return true;
  return apply(s, SetCagePose{std::move(pose)}, gesture);
}

bool jump_to_keyframe(AppState& s, size_t i) {
  if (i >= s.animation.track.size()) return false;
  s.animation.selected = static_cast<long>(i);
  return seek_animation(s, s.animation.track.keyframe(i).time);
}

bool next_keyframe(AppState& s) {
  const auto& keys = s.animation.track.keyframes();
  for (size_t i = 0; i < keys.size(); ++i)
    if (keys[i].time > s.animation.time + kMinKeyframeGap) return jump_to_keyframe(s, i);
  return false;
}

bool previous_keyframe(AppState& s) {
  const auto& keys = s.animation.track.keyframes();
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
  if (a.track.size() < 2) {
    report(s, MessageLevel::Info, "add at least two keyframes to play the animation");
    return;
  }
  if (a.time >= a.track.duration()) a.time = 0.0;
  a.gesture = begin_gesture(s);
  a.playing = true;
  seek_animation(s, a.time, a.gesture);
}

bool advance_playback(AppState& s, double dt) {
  AnimationState& a = s.animation;
  if (!a.playing) return false;
  const double d = a.track.duration();
  if (a.track.size() < 2 || !(d > 0)) {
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
  KeyframeTrack track(s.cage_vertex_count());
  track.set_interpolation(s.animation.track.interpolation());
  const Status st = read_animation(path, s.document.cage->V, track);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  for (const std::string& w : st.warnings) report(s, MessageLevel::Warning, w);
  AnimationState& a = s.animation;
  a.track = std::move(track);
  a.playing = false;
  a.selected = a.track.empty() ? -1 : 0;
  a.path = path;
  a.time = 0.0;
  seek_animation(s, 0.0);
  mark_animation_changed(s);
  report(s, MessageLevel::Info,
         path + ": " + std::to_string(a.track.size()) + " keyframes over " + std::to_string(a.track.duration()) + " s");
  return true;
}

bool save_animation(AppState& s, const std::string& path) {
  if (!s.has_cage() || s.animation.track.empty()) {
    report_error(s, "no keyframes to save");
    return false;
  }
  if (!track_matches_cage(s)) return false;
  const Status st = write_animation(path, s.animation.track, s.document.cage->V);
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
    else
      *label = "recording frame " + std::to_string(j->frame) + "/" + std::to_string(j->frames);
  }
  return j->progress.load();
}

void cancel_animation_job(AppState& s) {
  if (s.animation.job) s.animation.job->cancel = true;
}

bool start_export_frames(AppState& s) {
  AnimationState& a = s.animation;
  if (a.job) return false;
  if (a.track.empty() || !s.has_cage()) {
    report_error(s, "no keyframes to export");
    return false;
  }
  if (!track_matches_cage(s)) return false;
  FrameExportOptions opt = a.export_options;
  if (opt.character && !s.scene.binding) {
    report_error(s, "exporting the character needs weights: compute them first, or export the cage only");
    return false;
  }
  auto job = std::make_shared<AnimationJob>();
  job->kind = AnimationJob::Kind::Export;
  // Copies: the document may change while the worker runs.
  auto track = std::make_shared<KeyframeTrack>(a.track);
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

bool start_recording(AppState& s) {
  AnimationState& a = s.animation;
  if (a.job) return false;
  if (a.track.empty() || !s.has_cage()) {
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
  job->track = a.track;
  job->fps = a.record_fps;
  job->frames = a.track.frame_count(a.record_fps);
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
    j.canvas.reset();
    finish_job(s, Status::success(), "recording cancelled after " + std::to_string(j.frame) + " frames");
    return;
  }
  try {
    if (!j.canvas) {
      j.canvas = std::make_unique<render::Canvas>();
      j.canvas->set_character(character_vertices(s), s.document.character->F);
      j.canvas->set_cage(s.document.cage_pose, s.document.cage->F);
      j.canvas->set_selection(s.ui.selected);
    }
    const double t = frame_time(j.frame, j.fps);
    s.animation.time = t;
    Eigen::MatrixXd pose = j.track.sample(t);
    if (pose != s.document.cage_pose) apply(s, SetCagePose{std::move(pose)}, j.gesture);
    j.canvas->update_character(character_vertices(s));
    j.canvas->update_cage(s.document.cage_pose);
    const render::Image img = j.canvas->render_image(s.view.camera, s.view.render, j.width, j.height);
    const Status st = j.writer.write(img);
    if (!st) {
      j.writer.cancel();
      j.canvas.reset();
      finish_job(s, st, "");
      return;
    }
  } catch (const std::exception& e) {
    j.writer.cancel();
    j.canvas.reset();
    finish_job(s, Status::error(e.what()), "");
    return;
  }
  ++j.frame;
  j.progress = j.frames > 0 ? double(j.frame) / double(j.frames) : 1.0;
  if (j.frame >= j.frames) {
    j.canvas.reset();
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
  const std::string folder = s.animation.export_options.directory;
  if (j.cancel) {
    finish_job(s, Status::success(), "export cancelled after " + std::to_string(files) + " files");
    return;
  }
  finish_job(s, st, "exported " + std::to_string(files) + " files to " + folder);
}

}  // namespace cagelab::app
