// Sessions: save → open gives back the same pose (bit for bit), keyframes, camera, coordinates and
// view; every session of tests/data/bad fails with a message naming the file and changes nothing; a
// failed save leaves the old file; autosave and recovery in a temporary state folder; the
// Save / Don't save / Cancel question; the viewer opening a session.
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/state/animation_state.h"
#include "app/panels/panels.h"
#include "app/io/scene_import.h"
#include "app/state/session.h"
#include "app/viewer/viewer.h"
#include "app_test_util.h"
#include "render/canvas.h"
#include <imgui.h>
#include <nlohmann/json.hpp>

using namespace cagelab;
using namespace cagelab::app;
using cagelab_test::asset;
using cagelab_test::listing;
using cagelab_test::open_default_scene;
using cagelab_test::slurp;
using cagelab_test::temp_folder;
namespace fs = std::filesystem;

namespace {

/// The default scene, posed, with two keyframes, a moved camera and changed view options.
void make_work(AppState& s) {
  open_default_scene(s);
  select_handles(s, {0, 3, 5}, SelectOp::Replace);
  REQUIRE(add_keyframe(s, 0.0));
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.1, 1.0 / 3.0, -0.07)}));
  REQUIRE(add_keyframe(s, 1.25));
  REQUIRE(apply(s, RotateSelection{Eigen::Vector3d(1, 2, 3), 0.3}));
  REQUIRE(set_animation_interpolation(s, Interpolation::Smooth));
  s.animation.time = 0.7;
  s.view.camera.orbit(37.0, -12.0, 600.0);
  s.view.camera.zoom(1.5);
  s.view.camera.fov_y_degrees = 41.5;
  s.view.render.wireframe = true;
  s.view.render.background = {0.1f, 0.2f, 0.3f};
  s.view.render.shading = render::Shading::Flat;
  s.view.handle_size_percent = 1.25;
  s.view.normalise_weights = true;
  REQUIRE(s.dirty);
}

/// make_work() saved as `work.cagelab` in a fresh temporary folder; returns the folder.
std::string saved_work(const std::string& name, AppState& s) {
  const std::string dir = temp_folder(name);
  make_work(s);
  REQUIRE(save_session(s, dir + "/work.cagelab"));
  return dir;
}

/// What a failed open must leave as it was.
struct Fingerprint {
  std::shared_ptr<const Mesh> character, cage;
  std::string character_path, cage_path, session_path;
  Eigen::MatrixXd pose;
  CoordKind coords;
  size_t keyframes;
  double time;
  glm::dvec3 target;
  glm::dquat rotation;
  double distance;
  bool wireframe, dirty;
  size_t undo;

  explicit Fingerprint(const AppState& s)
      : character(s.document.character),
        cage(s.document.cage),
        character_path(s.document.character_path),
        cage_path(s.document.cage_path),
        session_path(s.session.path),
        pose(s.document.cage_pose),
        coords(s.document.coords),
        keyframes(animation_track(s).size()),
        time(s.animation.time),
        target(s.view.camera.target),
        rotation(s.view.camera.rotation),
        distance(s.view.camera.distance),
        wireframe(s.view.render.wireframe),
        dirty(s.dirty),
        undo(s.undo_stack.size()) {}

  void check(const AppState& s) const {
    CHECK(s.document.character == character);
    CHECK(s.document.cage == cage);
    CHECK(s.document.character_path == character_path);
    CHECK(s.document.cage_path == cage_path);
    CHECK(s.session.path == session_path);
    CHECK(s.document.cage_pose == pose);
    CHECK(s.document.coords == coords);
    CHECK(animation_track(s).size() == keyframes);
    CHECK(s.animation.time == time);
    CHECK(s.view.camera.target == target);
    CHECK(s.view.camera.rotation == rotation);
    CHECK(s.view.camera.distance == distance);
    CHECK(s.view.render.wireframe == wireframe);
    CHECK(s.dirty == dirty);
    CHECK(s.undo_stack.size() == undo);
  }
};

/// XDG_STATE_HOME pointed at a temporary folder for one test.
struct StateHome {
  std::string folder;
  std::string old;
  bool had_old = false;
  explicit StateHome(const std::string& name) : folder(temp_folder(name)) {
    if (const char* v = std::getenv("XDG_STATE_HOME")) {
      had_old = true;
      old = v;
    }
    ::setenv("XDG_STATE_HOME", folder.c_str(), 1);
  }
  ~StateHome() {
    if (had_old)
      ::setenv("XDG_STATE_HOME", old.c_str(), 1);
    else
      ::unsetenv("XDG_STATE_HOME");
    std::error_code ec;
    fs::remove_all(folder, ec);
  }
};

}  // namespace

TEST_CASE("session: save then open gives back the pose bit for bit, keyframes, camera, coords, view", "[app][io]") {
  AppState a;
  const std::string dir = saved_work("session_round_trip", a);
  const std::string path = dir + "/work.cagelab";
  CHECK_FALSE(a.dirty);
  CHECK(a.session.path == path);
  CHECK(listing(dir) == std::vector<std::string>{"work.cagelab"});

  AppState b;
  b.ui.auto_bind = false;
  REQUIRE(open_session(b, path));
  CHECK_FALSE(b.dirty);
  CHECK(b.session.path == path);
  CHECK(b.document.character_path == fs::absolute(asset("character.obj")).lexically_normal().string());
  REQUIRE(b.has_character());
  REQUIRE(b.has_cage());
  CHECK(b.document.character->V == a.document.character->V);
  CHECK(b.document.cage->V == a.document.cage->V);
  CHECK(b.document.cage_pose == a.document.cage_pose);  // exact doubles
  CHECK(b.document.coords == CoordKind::MeanValue);
  REQUIRE(animation_track(b).size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    CHECK(animation_track(b).keyframe(k).time == animation_track(a).keyframe(k).time);
    CHECK(animation_track(b).keyframe(k).pose == animation_track(a).keyframe(k).pose);
  }
  CHECK(animation_track(b).interpolation() == Interpolation::Smooth);
  CHECK(b.animation.time == 0.7);
  CHECK(b.view.camera.target == a.view.camera.target);
  CHECK(b.view.camera.rotation == a.view.camera.rotation);
  CHECK(b.view.camera.distance == a.view.camera.distance);
  CHECK(b.view.camera.fov_y_degrees == 41.5);
  CHECK(b.view.render.wireframe);
  CHECK(b.view.render.background == a.view.render.background);
  CHECK(b.view.render.shading == render::Shading::Flat);
  CHECK(b.view.handle_size_percent == 1.25);
  CHECK(b.view.normalise_weights);

  // Saving the opened session again writes the same bytes.
  const std::string again = dir + "/again.cagelab";
  REQUIRE(save_session(b, again));
  CHECK(slurp(again) == slurp(path));
  fs::remove_all(dir);
}

TEST_CASE("session: paths are relative to the session file, so a moved folder still opens", "[app][io]") {
  const std::string dir = temp_folder("session_relative");
  fs::create_directories(dir + "/project");
  fs::copy_file(cagelab_test::test_data("tetra.obj"), dir + "/project/tetra.obj");
  fs::copy_file(cagelab_test::test_data("tetra.cagelab"), dir + "/project/tetra.cagelab");
  AppState s;
  s.ui.auto_bind = false;
  REQUIRE(open_session(s, dir + "/project/tetra.cagelab"));
  CHECK(s.document.coords == CoordKind::None);
  CHECK(s.document.cage_pose(1, 0) == 1.25);
  CHECK(s.document.cage_pose(3, 2) == 1.0000000000000002);
  CHECK(animation_track(s).size() == 2);
  CHECK(s.view.camera.distance == 4.0);
  REQUIRE(save_session(s, dir + "/project/saved.cagelab"));
  const std::string text = slurp(dir + "/project/saved.cagelab");
  CHECK_THAT(text, Catch::Contains("\"path\": \"tetra.obj\""));

  fs::rename(dir + "/project", dir + "/moved");
  fs::remove(dir + "/moved/tetra.cagelab");
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(open_session(t, dir + "/moved/saved.cagelab"));
  CHECK(t.document.cage_path == dir + "/moved/tetra.obj");
  CHECK(t.document.cage_pose == s.document.cage_pose);
  fs::remove_all(dir);
}

TEST_CASE("session: a scene file with its picks round-trips", "[app][io]") {
  const std::string dir = temp_folder("session_scene");
  const auto& d = cagelab_test::default_scene();
  REQUIRE(write_scene_file(dir + "/pair.glb", *d.character, *d.cage).ok);
  AppState s;
  s.ui.auto_bind = false;
  s.ui.canvas_width = 800;
  s.ui.canvas_height = 600;
  REQUIRE(read_scene_for_import(s, dir + "/pair.glb"));
  REQUIRE(s.has_character());
  REQUIRE(save_session(s, dir + "/pair.cagelab"));
  CHECK_THAT(slurp(dir + "/pair.cagelab"), Catch::Contains("\"scene\""));
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(open_session(t, dir + "/pair.cagelab"));
  CHECK(t.document.character_path == s.document.character_path);
  CHECK(t.document.cage_pose == s.document.cage_pose);
  CHECK(t.document.character->V == s.document.character->V);
  fs::remove_all(dir);
}

TEST_CASE("session: every session file of tests/data/bad fails cleanly and changes nothing", "[app][io]") {
  const fs::path dir = cagelab_test::test_data("bad");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("session_", 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 25);
  AppState s;
  make_work(s);
  s.session.path = "/somewhere/else.cagelab";
  const Fingerprint before(s);
  for (const fs::path& p : files) {
    const std::string name = p.filename().string();
    INFO(name);
    s.ui.messages.clear();
    CHECK_FALSE(open_session(s, p.string()));
    REQUIRE(s.ui.messages.size() == 1);
    const std::string& m = s.ui.messages.front().text;
    INFO(m);
    CHECK(s.ui.messages.front().level == MessageLevel::Error);
    CHECK_THAT(m, Catch::Contains(name));
    CHECK(m.find('\n') == std::string::npos);
    CHECK(m.size() < 400);
    before.check(s);
  }
  // Where nlohmann gives a place, the message has it.
  SessionData d;
  Status st = read_session_file((dir / "session_truncated.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("line") && Catch::Contains("byte"));
  st = read_session_file((dir / "session_nan_as_string.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("\"pose\"[1][0]: expected a number"));
  st = read_session_file((dir / "session_huge_number.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("number overflow parsing '1e999'"));
  st = read_session_file((dir / "session_pose_fewer_rows.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("has 3 vertices, the cage has 4"));
  st = read_session_file((dir / "session_character_is_folder.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("is a folder"));
  // A folder, a missing file.
  st = read_session_file(dir.string(), d);
  CHECK_FALSE(st.ok);
  CHECK_THAT(st.message, Catch::Contains("folder"));
  st = read_session_file((dir / "no_such.cagelab").string(), d);
  CHECK_THAT(st.message, Catch::Contains("no such file"));
}

TEST_CASE("session: a failed save leaves the old file byte-identical and no temporary", "[app][io]") {
  AppState s;
  const std::string dir = saved_work("session_failed_save", s);
  const std::string path = dir + "/work.cagelab";
  const std::string old = slurp(path);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.5, 0, 0)}));

  // A read-only folder (root ignores permissions: then only the file-size limit below applies).
  REQUIRE(::chmod(dir.c_str(), 0555) == 0);
  const bool enforced = ::access(dir.c_str(), W_OK) != 0;
  if (enforced) {
    s.ui.messages.clear();
    CHECK_FALSE(save_session(s, path));
    CHECK(s.dirty);
    CHECK_FALSE(s.ui.messages.empty());
  }
  ::chmod(dir.c_str(), 0755);
  CHECK(slurp(path) == old);
  CHECK(listing(dir) == std::vector<std::string>{"work.cagelab"});

  // A file-size limit fails the write as a full disk does, for root too.
  struct rlimit old_limit;
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old_limit) == 0);
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old_limit;
  lim.rlim_cur = 1024;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &lim) == 0);
  s.ui.messages.clear();
  const bool saved = save_session(s, path);
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::signal(SIGXFSZ, old_handler);
  CHECK_FALSE(saved);
  CHECK(s.dirty);
  REQUIRE_FALSE(s.ui.messages.empty());
  CHECK_THAT(s.ui.messages.back().text, Catch::Contains(path));
  CHECK(slurp(path) == old);
  CHECK(listing(dir) == std::vector<std::string>{"work.cagelab"});
  fs::remove_all(dir);
}

TEST_CASE("session: autosave into XDG_STATE_HOME, recovery after an unclean exit", "[app][io]") {
  StateHome home("session_autosave");
  const std::string folder = state_folder();
  CHECK(folder == home.folder + "/cagelab");
  ::setenv("CAGELAB_AUTOSAVE_SECONDS", "1.5", 1);
  CHECK(autosave_interval_seconds() == 1.5);
  ::setenv("CAGELAB_AUTOSAVE_SECONDS", "soon", 1);
  CHECK(autosave_interval_seconds() == 120.0);
  ::unsetenv("CAGELAB_AUTOSAVE_SECONDS");

  Eigen::MatrixXd pose;
  {
    AppState s;
    open_default_scene(s);
    s.dirty = false;
    start_autosave(s, folder, 2.0);
    CHECK(s.session.recovery_path.empty());
    CHECK_FALSE(autosave_if_due(s, 10.0));  // nothing unsaved
    make_work(s);
    CHECK_FALSE(autosave_if_due(s, 100.0));  // the interval starts now
    CHECK_FALSE(autosave_if_due(s, 101.0));
    CHECK_FALSE(fs::exists(autosave_path(folder)));
    CHECK(autosave_if_due(s, 102.5));
    REQUIRE(fs::exists(autosave_path(folder)));
    REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0, 0.25, 0)}));
    CHECK_FALSE(autosave_if_due(s, 103.5));  // the interval runs from the last autosave
    CHECK(autosave_if_due(s, 104.6));
    CHECK_FALSE(autosave_if_due(s, 110.0));  // nothing changed since
    pose = s.document.cage_pose;
    SessionData d;
    REQUIRE(read_session_file(autosave_path(folder), d).ok);
    CHECK(d.cage_pose == pose);
    CHECK(listing(folder) == std::vector<std::string>{"autosave.cagelab"});
    // The process "crashes" here: no note_clean_exit.
  }
  {
    AppState s;
    s.ui.auto_bind = false;
    start_autosave(s, folder, 2.0);
    REQUIRE(s.session.recovery_path == autosave_path(folder));
    CHECK_FALSE(autosave_if_due(s, 1000.0));  // never over the offered autosave
    REQUIRE(recover_autosave(s));
    CHECK(s.session.recovery_path.empty());
    CHECK(s.dirty);
    CHECK(s.document.cage_pose == pose);
    CHECK(animation_track(s).size() == 2);
    select_handles(s, {1}, SelectOp::Replace);  // the selection is not part of a session
    // An explicit save removes the autosave.
    const std::string saved = home.folder + "/saved.cagelab";
    REQUIRE(save_session(s, saved));
    CHECK_FALSE(fs::exists(autosave_path(folder)));
    // Unsaved again, autosaved, then a clean exit: gone, and not offered next time.
    REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0, 0.25, 0)}));
    CHECK_FALSE(autosave_if_due(s, 0.0));
    CHECK(autosave_if_due(s, 3.0));
    SessionData d;
    REQUIRE(read_session_file(autosave_path(folder), d).ok);
    CHECK(d.autosave_of == saved);
    note_clean_exit(s);
    CHECK_FALSE(fs::exists(autosave_path(folder)));
    CHECK(fs::exists(clean_exit_path(folder)));
  }
  {
    AppState s;
    start_autosave(s, folder, 2.0);
    CHECK(s.session.recovery_path.empty());
    // Discard deletes an offered autosave; a clean exit while it is still offered keeps it.
    open_default_scene(s);
    make_work(s);
    REQUIRE(write_autosave(s).ok);
    AppState t;
    fs::last_write_time(autosave_path(folder), fs::file_time_type::clock::now() + std::chrono::seconds(5));
    start_autosave(t, folder, 2.0);
    REQUIRE_FALSE(t.session.recovery_path.empty());
    note_clean_exit(t);
    CHECK(fs::exists(autosave_path(folder)));
    discard_autosave(t);
    CHECK_FALSE(fs::exists(autosave_path(folder)));
  }
}

TEST_CASE("session: Save / Don't save / Cancel before New, Open and Quit", "[app]") {
  const std::string dir = temp_folder("session_question");
  AppState s;
  make_work(s);
  const Fingerprint before(s);

  // Cancel: nothing happens.
  request(s, {PendingAction::Kind::New});
  CHECK(s.session.pending.kind == PendingAction::Kind::New);
  before.check(s);
  answer_cancel(s);
  CHECK(s.session.pending.kind == PendingAction::Kind::None);
  before.check(s);

  // Quit asks; Don't save lets it close.
  CHECK_FALSE(close_allowed(s));
  CHECK(s.session.pending.kind == PendingAction::Kind::Quit);
  answer_dont_save(s);
  CHECK(s.ui.quit_requested);
  CHECK(close_allowed(s));
  s.session.quit_confirmed = false;
  s.ui.quit_requested = false;

  // Save on an untitled session opens "Save as"; confirming it saves, then opens the other file.
  request(s, {PendingAction::Kind::OpenFile, FileAction::None, cagelab_test::test_data("tetra.cagelab")});
  answer_save(s);
  CHECK(s.session.continue_after_save);
  CHECK(s.ui.dialog_request == FileAction::SaveSession);  // the panels open it
  s.ui.dialog_request = FileAction::None;
  s.ui.auto_bind = false;
  run_file_action(s, FileAction::SaveSession, dir + "/first.cagelab");
  CHECK(fs::exists(dir + "/first.cagelab"));
  CHECK(s.session.pending.kind == PendingAction::Kind::None);
  CHECK(s.session.path == cagelab_test::test_data("tetra.cagelab"));
  CHECK(s.cage_vertex_count() == 4);
  CHECK_FALSE(s.dirty);

  // With a session path, Save writes it and goes ahead; a clean document does not ask.
  REQUIRE(open_session(s, dir + "/first.cagelab"));
  REQUIRE(apply(s, ResetPose{}));
  request(s, {PendingAction::Kind::New});
  answer_save(s);
  CHECK_FALSE(s.has_character());
  CHECK(s.session.path.empty());
  CHECK_FALSE(s.dirty);
  AppState check;
  check.ui.auto_bind = false;
  REQUIRE(open_session(check, dir + "/first.cagelab"));
  CHECK(check.document.cage_pose == check.document.cage->V);  // the reset pose was saved
  request(check, {PendingAction::Kind::New});
  CHECK_FALSE(check.has_character());  // clean: ran at once
  // Keyframe edits are unsaved changes too.
  REQUIRE(open_session(check, dir + "/first.cagelab"));
  REQUIRE(add_keyframe(check, 5.0));
  CHECK(check.dirty);
  fs::remove_all(dir);
}

TEST_CASE("session: the viewer opens a session with its camera and keeps the document on a thrown error", "[app]") {
  AppState a;
  const std::string dir = saved_work("session_viewer", a);
  ViewerOptions o;
  o.session_path = dir + "/work.cagelab";
  o.hidden = true;
  o.use_config = false;
  o.width = 1280;
  o.height = 800;
  o.vsync = false;
  std::string error;
  std::unique_ptr<Viewer> v = Viewer::create(o, error);
  if (!v) CAGELAB_NO_WINDOW(error);
  AppState& s = v->state();
  for (int i = 0; i < 200 && (s.ui.worker.busy() || i < 3); ++i) REQUIRE(v->frame());
  CHECK(s.ui.messages.empty());
  CHECK(s.session.path == o.session_path);
  CHECK_FALSE(s.dirty);
  CHECK(s.document.cage_pose == a.document.cage_pose);
  CHECK(s.view.camera.rotation == a.view.camera.rotation);  // not re-framed
  CHECK(s.view.camera.distance == a.view.camera.distance);
  REQUIRE(s.scene.binding != nullptr);
  // The canvas shows the character: many pixels differ from the background.
  const render::Image img = v->canvas_image(1, false);
  const auto& bg = s.view.render.background;
  long differ = 0;
  for (int y = 0; y < img.height; y += 4)
    for (int x = 0; x < img.width; x += 4) {
      const std::uint8_t* p = img.pixel(x, y);
      if (std::abs(p[0] - bg[0] * 255.0f) > 8 || std::abs(p[1] - bg[1] * 255.0f) > 8) ++differ;
    }
  CHECK(differ > 500);

  // A panel that throws: the error is shown, the frame ends, the document stays.
  const Eigen::MatrixXd kept = s.document.cage_pose;
  v->frame_hook = [](AppState&) {
    ImGui::Begin("throws");
    ImGui::PushID("inside");
    throw std::runtime_error("a bug in a panel");
  };
  CHECK(v->frame());
  v->frame_hook = nullptr;
  REQUIRE(s.ui.messages.size() == 1);
  CHECK_THAT(s.ui.messages.front().text, Catch::Contains("a bug in a panel"));
  CHECK(s.document.cage_pose == kept);
  CHECK(v->frame());
  s.ui.messages.clear();
  CHECK(v->frame());

  // Save as through the file dialog's action, then the command line opens the saved session: the same
  // picture in the canvas.
  const std::string saved = dir + "/from_gui.cagelab";
  v->keep_window_images(true);
  CHECK(v->frame());
  run_file_action(s, FileAction::SaveSession, saved);
  CHECK(s.session.path == saved);
  CHECK_FALSE(s.dirty);
  CHECK(v->frame());
  const render::Image here = v->window_image();
  v->keep_window_images(false);
  const std::string png = dir + "/reopened.png";
  const std::string cmd = std::string(CAGELAB_EXE) + " view '" + saved +
                          "' --quit-after-frames 3 --hidden --no-config " + "--window-size 1280x800 --screenshot '" +
                          png + "' > '" + dir + "/out.txt' 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  render::Image reopened;
  REQUIRE(render::read_png(png, reopened).ok);
  REQUIRE(reopened.width == here.width);
  REQUIRE(reopened.height == here.height);
  // CAGELAB_TEST_OUTPUT=folder keeps the pictures for a look.
  if (const char* keep = std::getenv("CAGELAB_TEST_OUTPUT"))
    fs::copy_file(png, std::string(keep) + "/reopened.png", fs::copy_options::overwrite_existing);
  long same = 0, probes = 0;
  const int cx = s.ui.canvas_x + s.ui.canvas_width / 2, cy = s.ui.canvas_y + s.ui.canvas_height / 2;
  for (int dy = -100; dy <= 100; dy += 10)
    for (int dx = -100; dx <= 100; dx += 10) {
      // Window images are read bottom-up or top-down alike in both: compare the same pixel.
      const std::uint8_t* p = here.pixel(cx + dx, cy + dy);
      const std::uint8_t* q = reopened.pixel(cx + dx, cy + dy);
      ++probes;
      if (std::abs(p[0] - q[0]) <= 6 && std::abs(p[1] - q[1]) <= 6 && std::abs(p[2] - q[2]) <= 6) ++same;
    }
  CHECK(same >= probes * 9 / 10);

  // Closing with unsaved changes asks, and the window stays open until answered.
  select_handles(s, {2}, SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0, 0.1, 0)}));
  glfwSetWindowShouldClose(v->window(), GLFW_TRUE);
  CHECK(v->frame());
  CHECK(s.session.pending.kind == PendingAction::Kind::Quit);
  answer_cancel(s);
  CHECK(v->frame());
  s.ui.quit_requested = true;
  CHECK(v->frame());
  v->keep_window_images(true);
  CHECK(v->frame());  // the question is on screen
  if (const char* keep = std::getenv("CAGELAB_TEST_OUTPUT"))
    CHECK(render::write_png(std::string(keep) + "/unsaved_changes.png", v->window_image()).ok);
  CHECK(s.session.pending.kind == PendingAction::Kind::Quit);
  answer_dont_save(s);
  CHECK_FALSE(v->frame());
  fs::remove_all(dir);
}

TEST_CASE("session: the coordinate types' parameters round-trip, and old sessions get the defaults", "[app][io]") {
  SessionData d;
  d.character_path = "/data/character.obj";
  d.cage_path = "/data/cage.obj";
  d.coords = CoordKind::Harmonic;
  d.coord_params[cagelab::CoordParamId::Grid] = 40;
  d.cage_pose = Eigen::MatrixXd::Identity(4, 3);
  const std::string text = cagelab::app::session_to_json(d, "/data");
  CHECK_THAT(text, Catch::Contains("\"grid\": 40"));
  SessionData back;
  REQUIRE(cagelab::app::session_from_json(text, "s.cagelab", "/data", back, false).ok);
  CHECK(back.coords == CoordKind::Harmonic);
  CHECK(back.coord_params.grid() == 40);

  // A session written without them opens with the defaults.
  nlohmann::json j = nlohmann::json::parse(text);
  j.erase("coord_params");
  SessionData old;
  REQUIRE(cagelab::app::session_from_json(j.dump(), "old.cagelab", "/data", old, false).ok);
  CHECK(old.coord_params == cagelab::CoordParams());
}
