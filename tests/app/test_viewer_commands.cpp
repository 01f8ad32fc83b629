// The viewer's commands on the default scene, without OpenGL: the same functions the buttons, keys
// and mouse drags call.
#include <filesystem>
#include <fstream>

#include "app/viewer/interaction.h"
#include "app/viewer/picking.h"
#include "app/state/settings.h"
#include "app/viewer/viewer.h"
#include "app_test_util.h"

using namespace cagelab;
using namespace cagelab::app;
using cagelab_test::default_scene;
using cagelab_test::open_default_scene;
using cagelab_test::scene_scale;

namespace {

/// Largest vertex distance between the shown character and the core's one-shot deform of the pose.
double deviation_from_core(const AppState& s) {
  const Eigen::MatrixXd expected = s.scene.binding->deform(s.document.cage_pose);
  return (character_vertices(s) - expected).rowwise().norm().maxCoeff();
}

/// A small pair so tests stay quick: tests/data/cube.off around a copy of itself at half size.
void open_nested_cubes(AppState& s, std::shared_ptr<Mesh>& inner, std::shared_ptr<Mesh>& outer) {
  auto cube = std::make_shared<Mesh>();
  REQUIRE(read_mesh(cagelab_test::test_data("cube.off"), *cube).ok);
  inner = std::make_shared<Mesh>(*cube);
  inner->V = (inner->V.rowwise() - inner->V.colwise().mean()) * 0.5;
  outer = std::make_shared<Mesh>(*cube);
  outer->V = outer->V.rowwise() - outer->V.colwise().mean();
  REQUIRE(apply(s, ReplaceScene{inner, "inner.off", outer, "cube.off"}));
}

/// Handles sorted by decreasing x (the character's left paw end first).
std::vector<int> handles_by_x(const AppState& s) {
  std::vector<int> order(static_cast<size_t>(s.cage_vertex_count()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const Eigen::MatrixXd& C = s.document.cage_pose;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return C(a, 0) > C(b, 0); });
  return order;
}

}  // namespace

TEST_CASE("translating a selected handle deforms the character as the core does; undo and redo", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  const Eigen::MatrixXd rest = character_vertices(s);
  const int k = handles_by_x(s).front();
  select_handle(s, k);
  REQUIRE(selected_handles(s) == std::vector<int>{k});

  const Eigen::RowVector3d d(0.0, 0.1 * scene_scale(), 0.05 * scene_scale());
  REQUIRE(apply(s, TranslateSelection{d}));
  CHECK((s.document.cage_pose.row(k) - (default_scene().cage->V.row(k) + d)).norm() < 1e-12);
  // Only that handle moved.
  Eigen::MatrixXd diff = s.document.cage_pose - default_scene().cage->V;
  diff.row(k).setZero();
  CHECK(diff.norm() == 0.0);
  // The incremental update (float weights) matches the core's double-precision deform.
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
  CHECK((character_vertices(s) - rest).rowwise().norm().maxCoeff() > 1e-3 * scene_scale());
  CHECK(s.dirty);

  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == default_scene().cage->V);
  CHECK((character_vertices(s) - rest).rowwise().norm().maxCoeff() < 1e-5 * scene_scale());
  CHECK_FALSE(undo(s));
  REQUIRE(redo(s));
  CHECK((s.document.cage_pose.row(k) - (default_scene().cage->V.row(k) + d)).norm() < 1e-12);
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
  CHECK_FALSE(redo(s));
}

TEST_CASE("one drag gesture is one undo step", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  select_handles(s, {handles_by_x(s)[0], handles_by_x(s)[1]});
  const std::uint64_t g = begin_gesture(s);
  for (int i = 0; i < 5; ++i) REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.01, 0.0, 0.0)}, g));
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.01, 0.0)}, begin_gesture(s)));
  CHECK(s.undo_stack.size() == 2);
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
  undo(s);
  undo(s);
  CHECK(s.document.cage_pose == default_scene().cage->V);
}

TEST_CASE("rotation keeps the barycentre and the distances; scaling scales them about the centroid", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  const std::vector<int> by_x = handles_by_x(s);
  const std::vector<int> sel(by_x.begin(), by_x.begin() + 6);
  select_handles(s, sel);
  const Eigen::RowVector3d c0 = selection_centroid(s);
  auto spread = [&] {
    double r = 0;
    for (int k : sel) r += (s.document.cage_pose.row(k) - selection_centroid(s)).norm();
    return r;
  };
  const double r0 = spread();
  REQUIRE(apply(s, RotateSelection{Eigen::Vector3d(0.2, 1.0, 0.3), 0.7}));
  CHECK((selection_centroid(s) - c0).norm() < 1e-12 * scene_scale() * 100);
  CHECK(spread() == Approx(r0).epsilon(1e-12));
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
  REQUIRE(apply(s, ScaleSelection{1.25, Eigen::Vector3d::Zero()}));
  CHECK((selection_centroid(s) - c0).norm() < 1e-10 * scene_scale());
  CHECK(spread() == Approx(1.25 * r0).epsilon(1e-12));
  // Scaling along one axis leaves the other coordinates' offsets alone.
  const Eigen::MatrixXd before = s.document.cage_pose;
  REQUIRE(apply(s, ScaleSelection{2.0, Eigen::Vector3d::UnitY()}));
  for (int k : sel) {
    CHECK(s.document.cage_pose(k, 0) == Approx(before(k, 0)));
    CHECK(s.document.cage_pose(k, 2) == Approx(before(k, 2)));
  }
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
}

TEST_CASE("a locked cage and an empty selection refuse pose edits", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  CHECK_FALSE(apply(s, TranslateSelection{Eigen::RowVector3d(1, 0, 0)}));  // nothing selected
  select_handle(s, 0);
  s.ui.cage_locked = true;
  CHECK_FALSE(apply(s, TranslateSelection{Eigen::RowVector3d(1, 0, 0)}));
  CHECK_FALSE(apply(s, RotateSelection{Eigen::Vector3d::UnitZ(), 1.0}));
  CHECK_FALSE(apply(s, SetHandlePositions{{0}, Eigen::RowVector3d(1, 2, 3)}));
  CHECK(s.document.cage_pose == default_scene().cage->V);
  CHECK(s.undo_stack.empty());
  CHECK_FALSE(s.dirty);
  s.ui.cage_locked = false;
  CHECK(apply(s, SetHandlePositions{{0}, Eigen::RowVector3d(1, 2, 3)}));
  CHECK(s.document.cage_pose.row(0) == Eigen::RowVector3d(1, 2, 3));
  // Out of range and non-finite input is refused.
  CHECK_FALSE(apply(s, SetHandlePositions{{-1}, Eigen::RowVector3d(1, 2, 3)}));
  CHECK_FALSE(apply(s, SetHandlePositions{{0}, Eigen::RowVector3d(NAN, 2, 3)}));
  CHECK_FALSE(apply(s, SetCagePose{Eigen::MatrixXd::Zero(3, 3)}));
}

TEST_CASE("with No coords only the cage moves, and it edits the cage", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  const Eigen::MatrixXd rest = character_vertices(s);
  REQUIRE(apply(s, SetCoords{CoordKind::None}));
  CHECK(s.scene.binding == nullptr);
  const int k = handles_by_x(s).front();
  select_handle(s, k);
  const Eigen::RowVector3d d(0.0, 0.02, 0.0);
  REQUIRE(apply(s, TranslateSelection{d}));
  CHECK(character_vertices(s) == default_scene().character->V);
  CHECK((s.document.cage->V.row(k) - (default_scene().cage->V.row(k) + d)).norm() < 1e-12);
  CHECK(s.document.cage != default_scene().cage);
  // The edited cage has no weights yet; going back to mean value does not deform with stale ones.
  REQUIRE(apply(s, SetCoords{CoordKind::MeanValue}));
  CHECK(s.scene.binding == nullptr);
  CHECK(cached_binding(s, CoordKind::MeanValue) == nullptr);
  // Undo twice: the original cage and its weights are back at once.
  undo(s);
  undo(s);
  CHECK(s.document.cage == default_scene().cage);
  undo(s);
  CHECK(s.document.coords == CoordKind::MeanValue);
  CHECK(s.scene.binding == default_scene().mvc);
  CHECK((character_vertices(s) - rest).norm() < 1e-9);
}

TEST_CASE("a failed load leaves the document untouched and reports the file", "[app][io]") {
  AppState s;
  open_default_scene(s);
  const auto character = s.document.character;
  const auto cage = s.document.cage;
  const std::string dir = cagelab_test::temp_folder("failed_load");
  const std::string bad = dir + "/broken.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  CHECK_FALSE(load_character(s, bad));
  CHECK_FALSE(load_cage(s, dir + "/missing.obj"));
  CHECK_FALSE(load_weights(s, bad));
  CHECK_FALSE(load_camera(s, bad));
  CHECK(s.document.character == character);
  CHECK(s.document.cage == cage);
  CHECK(s.scene.binding == default_scene().mvc);
  CHECK(s.undo_stack.empty());
  REQUIRE(s.ui.messages.size() == 4);
  CHECK(s.ui.messages[0].level == MessageLevel::Error);
  CHECK(s.ui.messages[0].text.find("broken.obj") != std::string::npos);
  CHECK(s.ui.messages[1].text.find("missing.obj") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("saving the posed character and cage, and weights, reload to the same data", "[app][io]") {
  AppState s;
  open_default_scene(s);
  select_handle(s, handles_by_x(s).front());
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.05, 0.0)}));
  const std::string dir = cagelab_test::temp_folder("save");
  REQUIRE(save_character(s, dir + "/posed.obj"));
  REQUIRE(save_cage(s, dir + "/posed_cage.ply"));
  Mesh m, c;
  REQUIRE(read_mesh(dir + "/posed.obj", m).ok);
  REQUIRE(read_mesh(dir + "/posed_cage.ply", c).ok);
  CHECK(m.V == character_vertices(s));
  CHECK(c.V == s.document.cage_pose);
  CHECK(c.F == s.document.cage->F);

  // A posed cage file loads as the pose.
  AppState t;
  open_default_scene(t);
  REQUIRE(load_pose(t, dir + "/posed_cage.ply"));
  CHECK(t.document.cage_pose == s.document.cage_pose);
  CHECK_FALSE(load_pose(t, dir + "/posed.obj"));  // wrong vertex count

  REQUIRE(save_weights(s, dir + "/w.txt"));
  AppState u;
  open_default_scene(u);
  u.bindings.clear();
  REQUIRE(apply(u, SetCoords{CoordKind::None}));
  REQUIRE(load_weights(u, dir + "/w.txt"));
  REQUIRE(u.scene.binding != nullptr);
  CHECK(u.document.coords == CoordKind::MeanValue);
  CHECK(u.scene.binding->W() == default_scene().mvc->W());
  std::filesystem::remove_all(dir);
}

TEST_CASE("the weight field sums the selected handles' weights", "[app][coords]") {
  AppState s;
  open_default_scene(s);
  CHECK(weight_field(s) == std::vector<float>(static_cast<size_t>(s.document.character->vertex_count()), 0.0f));
  select_handle(s, 5);
  std::vector<float> f = weight_field(s);
  const Eigen::MatrixXd& W = default_scene().mvc->W();
  for (long i = 0; i < W.rows(); i += 97) CHECK(f[static_cast<size_t>(i)] == Approx(W(i, 5)).margin(1e-6));
  select_all(s);
  f = weight_field(s);
  for (long i = 0; i < W.rows(); i += 97) CHECK(f[static_cast<size_t>(i)] == Approx(1.0).margin(1e-5));
  deselect_all(s);
  CHECK(selected_handles(s).empty());
}

TEST_CASE("background binding reports progress, can be cancelled, and switching is instant", "[app][coords]") {
  // A small pair so the test stays quick: the cage around a coarse copy of itself.
  AppState s;
  s.ui.auto_bind = false;
  std::shared_ptr<Mesh> inner, outer;
  open_nested_cubes(s, inner, outer);
  CHECK(s.scene.binding == nullptr);
  REQUIRE(start_compute_weights(s, {CoordKind::MeanValue, CoordKind::Green}));
  CHECK_FALSE(start_compute_weights(s, {CoordKind::MeanValue}));  // one job at a time
  wait_for_weights(s);
  CHECK(s.ui.worker.progress() == Approx(1.0));
  REQUIRE(cached_binding(s, CoordKind::MeanValue) != nullptr);
  REQUIRE(cached_binding(s, CoordKind::Green) != nullptr);
  CHECK(s.scene.binding == cached_binding(s, CoordKind::MeanValue));
  REQUIRE(apply(s, SetCoords{CoordKind::Green}));
  CHECK(s.scene.binding == cached_binding(s, CoordKind::Green));
  CHECK(s.scene.binding->kind() == CoordKind::Green);
  CHECK_FALSE(start_compute_weights(s, {CoordKind::Green}));  // already cached

  // Cancel: a job cancelled before it starts its work leaves no binding behind.
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(apply(t, ReplaceScene{default_scene().character, "c.obj", default_scene().cage, "cage.obj"}));
  REQUIRE(start_compute_weights(t, {CoordKind::Green}));
  cancel_compute_weights(t);
  wait_for_weights(t);
  CHECK(cached_binding(t, CoordKind::Green) == nullptr);
  CHECK(t.scene.binding == nullptr);
  CHECK(t.ui.messages.empty());  // cancelling is not an error
}

TEST_CASE("choosing a type not computed yet binds it at once and keeps the pose", "[app][coords]") {
  AppState s;
  open_default_scene(s);  // bound with mean value coordinates
  s.ui.auto_bind = true;
  const std::vector<int> by_x = handles_by_x(s);
  select_handles(s, {by_x[0], by_x[1]}, SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.3, 0.0)}));
  const Eigen::MatrixXd posed_mvc = character_vertices(s);
  const Eigen::MatrixXd pose = s.document.cage_pose;
  REQUIRE((posed_mvc - default_scene().character->V).rowwise().norm().maxCoeff() > 0.1);

  REQUIRE(apply(s, SetCoords{CoordKind::Green}));
  CHECK(s.scene.binding == nullptr);
  REQUIRE(s.ui.worker.busy());  // binding started by the choice
  // Meanwhile the mean value pose stands in: the character does not drop back to rest.
  CHECK((character_vertices(s) - posed_mvc).rowwise().norm().maxCoeff() < 1e-9 * scene_scale());
  wait_for_weights(s);
  REQUIRE(s.scene.binding != nullptr);
  CHECK(s.scene.binding->kind() == CoordKind::Green);
  CHECK(s.document.cage_pose == pose);
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
  CHECK((character_vertices(s) - default_scene().character->V).rowwise().norm().maxCoeff() > 0.1);

  // A job that is cancelled leaves no stand-in: the character shows its rest pose, unbound.
  REQUIRE(apply(s, SetCoords{CoordKind::Harmonic}));
  REQUIRE(s.ui.worker.busy());
  cancel_compute_weights(s);
  wait_for_weights(s);
  CHECK(s.scene.binding == nullptr);
  CHECK(s.scene.posed == nullptr);
  CHECK(character_vertices(s) == default_scene().character->V);
}

TEST_CASE("harmonic coordinates bind in the background on the chosen grid", "[app][harmonic]") {
  AppState s;
  s.ui.auto_bind = false;
  std::shared_ptr<Mesh> inner, outer;
  open_nested_cubes(s, inner, outer);
  set_coord_param(s, cagelab::CoordParamId::Grid, 32);
  CHECK(s.ui.coord_params.grid() == 32);
  REQUIRE(apply(s, SetCoords{CoordKind::Harmonic}));
  REQUIRE(start_compute_weights(s, {CoordKind::Harmonic}));
  wait_for_weights(s);
  const auto coarse = cached_binding(s, CoordKind::Harmonic);
  REQUIRE(coarse != nullptr);
  CHECK(s.scene.binding == coarse);
  // Partition of unity exactly, and the rest shape within the grid's accuracy.
  CHECK((coarse->W().rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  const double coarse_error = (coarse->W() * outer->V - inner->V).rowwise().norm().maxCoeff();
  CHECK(coarse_error < 0.05 * bbox_diagonal(outer->V));
  // Another grid forgets those weights and computes new ones, since harmonic coordinates are shown.
  set_coord_param(s, cagelab::CoordParamId::Grid, 64);
  CHECK(cached_binding(s, CoordKind::Harmonic) != coarse);
  wait_for_weights(s);
  const auto fine = cached_binding(s, CoordKind::Harmonic);
  REQUIRE(fine != nullptr);
  CHECK(s.scene.binding == fine);
  CHECK((fine->W().rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK((fine->W() * outer->V - inner->V).rowwise().norm().maxCoeff() < 0.05 * bbox_diagonal(outer->V));
  CHECK(fine->W().rows() == inner->vertex_count());  // (refinement itself is checked by the core tests)
}

TEST_CASE("picking and rectangle selection use the camera and the canvas size", "[app]") {
  AppState s;
  open_default_scene(s);
  const int k = handles_by_x(s).front();
  const Eigen::Vector3d q = project_to_canvas(s, s.document.cage_pose.row(k));
  REQUIRE(q.z() > 0.0);
  REQUIRE(q.z() < 1.0);
  const int picked = pick_handle(s, q.x() + 1.0, q.y() - 1.0);
  REQUIRE(picked >= 0);
  CHECK((project_to_canvas(s, s.document.cage_pose.row(picked)).head<2>() - q.head<2>()).norm() < 8.0);
  CHECK(pick_handle(s, -500.0, -500.0) == -1);
  // The framed view shows every handle: a rectangle over the canvas takes them all.
  CHECK(handles_in_rectangle(s, 0, 0, s.ui.canvas_width, s.ui.canvas_height).size() ==
        static_cast<size_t>(s.cage_vertex_count()));
  CHECK(handles_in_rectangle(s, q.x() - 2, q.y() - 2, q.x() + 2, q.y() + 2) == std::vector<int>{picked});
  // A ray through the middle of the canvas hits the character.
  CHECK(probe_vertex(s, s.ui.canvas_width / 2.0, s.ui.canvas_height / 2.0) >= 0);
  CHECK(probe_vertex(s, 1.0, 1.0) == -1);
}

TEST_CASE("mouse drags in Deform mode move the selection in the camera plane", "[app][deform]") {
  AppState s;
  open_default_scene(s);
  select_handle(s, handles_by_x(s).front());
  const Eigen::RowVector3d c0 = selection_centroid(s);
  const glm::dvec3 f = s.view.camera.forward(), r = s.view.camera.right();
  const Eigen::RowVector3d forward(f.x, f.y, f.z), right(r.x, r.y, r.z);
  REQUIRE(deform_drag(s, 1, 30.0, -20.0, -1, begin_gesture(s)));
  const Eigen::RowVector3d d = selection_centroid(s) - c0;
  CHECK(std::fabs(d.dot(forward)) < 1e-9 * d.norm());
  CHECK(d.dot(right) > 0.0);
  // The point follows the mouse: 30 pixels right on the screen.
  const Eigen::Vector3d q0 = project_to_canvas(s, c0), q1 = project_to_canvas(s, selection_centroid(s));
  CHECK(q1.x() - q0.x() == Approx(30.0).margin(0.5));
  CHECK(q1.y() - q0.y() == Approx(-20.0).margin(0.5));
  // X held: along the camera's X only.
  const Eigen::RowVector3d c1 = selection_centroid(s);
  REQUIRE(deform_drag(s, 1, 10.0, 25.0, 0, begin_gesture(s)));
  const Eigen::RowVector3d dx = selection_centroid(s) - c1;
  CHECK((dx - dx.dot(right) * right).norm() < 1e-9 * dx.norm());
  // The wheel scales, 1% a notch (the two handles are named before they move: scaling may reorder them by x).
  const std::vector<int> order = handles_by_x(s);
  const int h0 = order[0], h1 = order[1];
  select_handles(s, {h0, h1}, SelectOp::Replace);
  const Eigen::RowVector3d a = s.document.cage_pose.row(h0);
  const Eigen::RowVector3d b = s.document.cage_pose.row(h1);
  REQUIRE(deform_wheel(s, 1.0, -1, 0));
  CHECK((s.document.cage_pose.row(h0) - s.document.cage_pose.row(h1)).norm() == Approx(1.01 * (a - b).norm()));
  CHECK(deviation_from_core(s) < 1e-5 * scene_scale());
}

TEST_CASE("dropped and recent files open by kind", "[app][io]") {
  AppState s;
  open_default_scene(s);
  const std::string dir = cagelab_test::temp_folder("drop");
  // A mesh no bigger than the cage asks what it is.
  Mesh small = *default_scene().cage;
  REQUIRE(write_mesh(dir + "/small.obj", small).ok);
  open_file(s, dir + "/small.obj");
  CHECK(s.ui.pending_drop == dir + "/small.obj");
  CHECK(s.document.cage == default_scene().cage);
  // A bigger one replaces the character.
  Mesh big;
  big.V = default_scene().character->V * 1.0;
  big.F = default_scene().character->F;
  REQUIRE(write_mesh(dir + "/big.ply", big).ok);
  open_file(s, dir + "/big.ply");
  CHECK(s.document.character_path == dir + "/big.ply");
  CHECK(s.document.character->V == big.V);
  CHECK(s.ui.recent_files.front() == dir + "/big.ply");
  // Unknown kinds and folders are refused.
  s.ui.messages.clear();
  open_file(s, dir + "/notes.xyz");
  open_file(s, dir);
  CHECK(s.ui.messages.size() == 2);
  std::filesystem::remove_all(dir);
}

TEST_CASE("camera JSON round-trips and bad cameras change nothing", "[app][io]") {
  AppState s;
  open_default_scene(s);
  s.view.camera.orbit(40, -25, 600);
  s.view.camera.pan(12, 7, 600);
  const std::string text = camera_text(s);
  render::Camera c;
  REQUIRE(c.from_json(text).ok);
  CHECK(c.target == s.view.camera.target);
  CHECK(c.distance == s.view.camera.distance);
  CHECK(std::fabs(glm::dot(c.rotation, s.view.camera.rotation)) == Approx(1.0));
  const render::Camera before = s.view.camera;
  for (const char* bad : {"", "[]", "{\"cagelab_camera\": 1}",
                          "{\"cagelab_camera\":1,\"target\":[0,0],\"distance\":1,"
                          "\"rotation\":[1,0,0,0]}",
                          "{\"cagelab_camera\":1,\"target\":[0,0,0],\"distance\":-1,\"rotation\":[1,0,0,0]}",
                          "{\"cagelab_camera\":1,\"target\":[0,0,0],\"distance\":1,\"rotation\":[0,0,0,0]}"}) {
    CHECK_FALSE(paste_camera(s, bad));
    CHECK(s.view.camera.target == before.target);
    CHECK(s.view.camera.distance == before.distance);
  }
  const std::string dir = cagelab_test::temp_folder("camera");
  REQUIRE(save_camera(s, dir + "/cam.json"));
  AppState t;
  REQUIRE(load_camera(t, dir + "/cam.json"));
  CHECK(t.view.camera.target == s.view.camera.target);
  std::filesystem::remove_all(dir);
}

TEST_CASE("every camera file of tests/data/bad is refused, naming the file, and changes nothing", "[app][io]") {
  AppState s;
  open_default_scene(s);
  s.view.camera.orbit(10, 5, 600);
  const render::Camera before = s.view.camera;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(cagelab_test::test_data("bad"))) {
    const std::string name = e.path().filename().string();
    if (name.rfind("camera_", 0) != 0) continue;
    ++files;
    INFO(name);
    s.ui.messages.clear();
    CHECK_FALSE(load_camera(s, e.path().string()));
    REQUIRE(s.ui.messages.size() == 1);
    CHECK_THAT(s.ui.messages.front().text, Catch::Contains(name));
    CHECK(s.view.camera.target == before.target);
    CHECK(s.view.camera.distance == before.distance);
    CHECK(s.view.camera.rotation == before.rotation);
    CHECK(s.view.camera.fov_y_degrees == before.fov_y_degrees);
  }
  CHECK(files >= 10);
}

TEST_CASE("settings round-trip and out-of-range values are ignored", "[app][io]") {
  AppState s;
  s.ui.recent_files = {"/a/b.obj", "/c/d.obj"};
  s.ui.snapshot.scale = 4;
  s.ui.snapshot.folder = "/tmp";
  s.view.handle_size_percent = 1.5;
  s.view.render.shading = render::Shading::Flat;
  s.ui.show_animator = false;
  AppState t;
  REQUIRE(settings_from_json(settings_to_json(s), "settings.json", t).ok);
  CHECK(t.ui.recent_files == s.ui.recent_files);
  CHECK(t.ui.snapshot.scale == 4);
  CHECK(t.ui.snapshot.folder == "/tmp");
  CHECK(t.view.handle_size_percent == 1.5);
  CHECK(t.view.render.shading == render::Shading::Flat);
  CHECK_FALSE(t.ui.show_animator);
  AppState u;
  const Status st = settings_from_json(
      R"({"snapshot": {"scale": 3}, "view": {"handle_size_percent": -2, "shading": "weird", "background": [2, 0, 0]}})",
      "settings.json", u);
  CHECK(st.ok);
  CHECK(st.warnings.size() == 4);
  CHECK(u.ui.snapshot.scale == 1);
  CHECK(u.view.handle_size_percent == 0.5);
  CHECK_FALSE(settings_from_json("not json", "settings.json", u).ok);
}

TEST_CASE("the config folder follows XDG_CONFIG_HOME", "[app]") {
  const char* old = std::getenv("XDG_CONFIG_HOME");
  const std::string keep = old ? old : "";
  setenv("XDG_CONFIG_HOME", "/tmp/xdg_test", 1);
  CHECK(config_folder() == "/tmp/xdg_test/cagelab");
  unsetenv("XDG_CONFIG_HOME");
  if (std::getenv("HOME")) CHECK(config_folder() == std::string(std::getenv("HOME")) + "/.config/cagelab");
  if (old) setenv("XDG_CONFIG_HOME", keep.c_str(), 1);
}

TEST_CASE("snapshots are numbered after the largest number in the folder", "[app]") {
  const std::string dir = cagelab_test::temp_folder("numbers");
  CHECK(next_snapshot_path(dir) == dir + "/cagelab_0001.png");
  std::ofstream(dir + "/cagelab_0007.png") << "x";
  std::ofstream(dir + "/cagelab_0003.png") << "x";
  std::ofstream(dir + "/cagelab_0100.txt") << "x";
  CHECK(next_snapshot_path(dir) == dir + "/cagelab_0008.png");
  std::filesystem::remove_all(dir);
}

TEST_CASE("the file browser lists folders first and filters by extension", "[app]") {
  const std::string dir = cagelab_test::temp_folder("browser");
  std::filesystem::create_directories(dir + "/sub");
  std::ofstream(dir + "/b.obj") << "";
  std::ofstream(dir + "/a.PLY") << "";
  std::ofstream(dir + "/notes.txt") << "";
  FileBrowser b;
  b.open("Open", FileBrowser::Kind::OpenFile, dir, mesh_filters());
  CHECK(b.entries() == std::vector<std::string>{"sub/", "a.PLY", "b.obj"});
  CHECK_FALSE(b.accept("missing.obj"));
  CHECK_FALSE(b.error().empty());
  REQUIRE(b.accept("b.obj"));
  CHECK(b.chosen() == dir + "/b.obj");
  CHECK_FALSE(b.accept("sub"));  // a folder: goes into it
  CHECK(b.folder() == dir + "/sub");
  FileBrowser save;
  save.open("Save", FileBrowser::Kind::SaveFile, dir, weights_filters());
  REQUIRE(save.accept("w"));
  CHECK(save.chosen() == dir + "/w.txt");
  CHECK_FALSE(save.accept("nowhere/w.txt"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the hint line names the mode and its keys", "[app]") {
  AppState s;
  open_default_scene(s);
  CHECK(mode_hint(s, Mode::Camera).find("orbits") != std::string::npos);
  CHECK(mode_hint(s, Mode::Deform).find("select handles first") != std::string::npos);
  select_handle(s, 0);
  CHECK(mode_hint(s, Mode::Deform).find("right drag moves") != std::string::npos);
  s.ui.cage_locked = true;
  CHECK(mode_hint(s, Mode::Deform).find("locked") != std::string::npos);
  CHECK(effective_mode(s, true, false, false) == Mode::Select);
  CHECK(effective_mode(s, false, true, false) == Mode::Deselect);
  CHECK(effective_mode(s, false, false, true) == Mode::Deform);
  CHECK(effective_mode(s, false, false, false) == Mode::Camera);
}
