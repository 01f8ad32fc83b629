// Posing by the character in the viewer's state: pins on the default character (a bear in a T-pose,
// arms along ±x, standing on y = 0), pin drags that solve the cage pose, undo, the session file.
#include <nlohmann/json.hpp>

#include "app/state/session.h"
#include "app/viewer/interaction.h"
#include "app_test_util.h"

using namespace cagelab;
using namespace cagelab::app;
using cagelab_test::default_scene;
using cagelab_test::open_default_scene;
using cagelab_test::scene_scale;

namespace {

/// The character vertex with the largest value of `key` (a direction or a mix of them).
long extreme_vertex(const std::function<double(const Eigen::RowVector3d&)>& key) {
  const Eigen::MatrixXd& V = default_scene().character->V;
  long best = 0;
  for (long i = 1; i < V.rows(); ++i)
    if (key(V.row(i)) > key(V.row(best))) best = i;
  return best;
}

/// The character vertex nearest to p.
long nearest_vertex(const Eigen::RowVector3d& p) {
  return extreme_vertex([&](const Eigen::RowVector3d& q) { return -(q - p).squaredNorm(); });
}

struct Landmarks {
  long left_foot, right_foot, head, hand, shoulder;
};

Landmarks landmarks() {
  Landmarks l;
  l.left_foot = extreme_vertex([](const Eigen::RowVector3d& p) { return -p[1] - p[0]; });
  l.right_foot = extreme_vertex([](const Eigen::RowVector3d& p) { return -p[1] + p[0]; });
  l.head = extreme_vertex([](const Eigen::RowVector3d& p) { return p[1]; });
  l.hand = extreme_vertex([](const Eigen::RowVector3d& p) { return p[0]; });
  // Where the arm leaves the torso: a quarter of the way from the body's middle to the hand.
  const Eigen::MatrixXd& V = default_scene().character->V;
  const Eigen::RowVector3d hand = V.row(l.hand);
  l.shoulder = nearest_vertex(Eigen::RowVector3d(0.3 * hand[0], hand[1], hand[2]));
  return l;
}

Eigen::RowVector3d shown(const AppState& s, long v) { return character_vertices(s).row(v); }

/// Drags pin k to `target` in `steps` drag steps, then the finishing solve, as one gesture.
void drag_pin_to(AppState& s, int k, const Eigen::RowVector3d& target, int steps, std::uint64_t gesture) {
  const Eigen::RowVector3d from = s.document.pins[static_cast<size_t>(k)].target;
  for (int i = 1; i <= steps; ++i) REQUIRE(move_pin(s, k, from + (target - from) * i / steps, false, gesture));
  REQUIRE(move_pin(s, k, target, true, gesture));
}

}  // namespace

TEST_CASE("pinned feet and head stay while a dragged hand swings the arm up at the shoulder", "[app][pins]") {
  AppState s;
  open_default_scene(s);
  const Landmarks l = landmarks();
  const double diag = scene_scale();
  for (long v : {l.left_foot, l.right_foot, l.head}) REQUIRE(add_pin(s, v) >= 0);
  const int hand = add_pin(s, l.hand);
  REQUIRE(hand == 3);
  REQUIRE(s.document.pins.size() == 4);
  // A new pin sits where its vertex is shown; pinning changes no pose.
  CHECK((s.document.pins[3].target - shown(s, l.hand)).norm() < 1e-12);
  CHECK(s.document.cage_pose == s.document.cage->V);
  CHECK(add_pin(s, l.hand) == hand);  // the same vertex again: its pin, not a second one
  CHECK(s.document.pins.size() == 4);
  const size_t undo_before = s.undo_stack.size();

  // Raise the hand by a third of the arm's length, over 10 mouse moves.
  const Eigen::RowVector3d hand0 = shown(s, l.hand), shoulder0 = shown(s, l.shoulder);
  const double arm = (hand0 - shoulder0).norm();
  const Eigen::RowVector3d target = hand0 + Eigen::RowVector3d(0.0, 0.5 * arm, 0.0);
  drag_pin_to(s, hand, target, 10, begin_gesture(s));
  CHECK(s.undo_stack.size() == undo_before + 1);  // one drag, one undo step

  const Eigen::RowVector3d hand1 = shown(s, l.hand), shoulder1 = shown(s, l.shoulder);
  INFO("hand moved " << (hand1 - hand0).norm() / arm << " arm lengths");
  CHECK((hand1 - target).norm() < 0.05 * arm);                            // the hand went where it was dragged
  CHECK(std::abs((hand1 - shoulder1).norm() / arm - 1.0) < 0.08);         // the arm did not stretch
  CHECK((shoulder1 - shoulder0).norm() < 0.25 * (hand1 - hand0).norm());  // it swung about the shoulder
  for (int k = 0; k < 3; ++k) {
    const PosePin& p = s.document.pins[static_cast<size_t>(k)];
    CHECK((shown(s, p.vertex) - p.target).norm() < 0.01 * diag);  // the feet and head stayed
  }
  CHECK((s.document.pins[3].target - target).norm() < 1e-12);  // the dragged pin's target is the mouse's

  // Undo takes back the whole drag: rest pose, the hand's pin at its old target.
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == s.document.cage->V);
  CHECK((s.document.pins[3].target - hand0).norm() < 1e-12);
  CHECK((shown(s, l.hand) - hand0).norm() < 1e-9 * diag);
  REQUIRE(redo(s));
  CHECK((shown(s, l.hand) - hand1).norm() < 1e-9 * diag);
}

TEST_CASE("pressing on the character pins it and the drag that follows is the same undo step", "[app][pins]") {
  AppState s;
  open_default_scene(s);
  const Landmarks l = landmarks();
  const std::uint64_t g = begin_gesture(s);
  const int k = add_pin(s, l.hand, g);
  REQUIRE(k == 0);
  drag_pin_to(s, k, shown(s, l.hand) + Eigen::RowVector3d(0.0, 0.1, 0.0), 3, g);
  CHECK(s.document.cage_pose != s.document.cage->V);
  CHECK(s.undo_stack.size() == 1);
  REQUIRE(undo(s));
  CHECK(s.document.pins.empty());
  CHECK(s.document.cage_pose == s.document.cage->V);
}

TEST_CASE("other pose edits carry the pins' targets with the character", "[app][pins]") {
  AppState s;
  open_default_scene(s);
  const Landmarks l = landmarks();
  REQUIRE(add_pin(s, l.hand) == 0);
  select_all(s);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.2, 0.0)}));
  CHECK((s.document.pins[0].target - shown(s, l.hand)).norm() < 1e-12);
  CHECK(s.document.pins[0].target[1] > default_scene().character->V(l.hand, 1) + 0.19);
  REQUIRE(apply(s, ResetPose{}));
  CHECK((s.document.pins[0].target - shown(s, l.hand)).norm() < 1e-12);
  // Undo brings back the pins as they were with each pose.
  REQUIRE(undo(s));
  CHECK((s.document.pins[0].target - shown(s, l.hand)).norm() < 1e-12);
  CHECK(s.document.pins[0].target[1] > default_scene().character->V(l.hand, 1) + 0.19);
}

TEST_CASE("held cage vertices stay put while a pin is dragged", "[app][pins]") {
  AppState s;
  open_default_scene(s);
  const Landmarks l = landmarks();
  REQUIRE(add_pin(s, l.hand) == 0);
  // Hold the cage's lower half (legs and hips).
  std::vector<int> low;
  for (long i = 0; i < s.cage_vertex_count(); ++i)
    if (s.document.cage_pose(i, 1) < 0.8) low.push_back(static_cast<int>(i));
  REQUIRE(!low.empty());
  select_handles(s, low, SelectOp::Replace);
  s.ui.pins.hold_selection = true;
  CHECK(pin_holds(s) == low);
  drag_pin_to(s, 0, shown(s, l.hand) + Eigen::RowVector3d(0.0, 0.3, 0.1), 4, begin_gesture(s));
  for (int h : low) CHECK(s.document.cage_pose.row(h) == s.document.cage->V.row(h));
  CHECK((s.document.cage_pose - s.document.cage->V).rowwise().norm().maxCoeff() > 0.1);
}

TEST_CASE("pins are refused where they cannot be and cleared with the character they name", "[app][pins]") {
  AppState s;
  open_default_scene(s);
  const long n = default_scene().character->vertex_count();
  CHECK(add_pin(s, -1) == -1);
  CHECK(add_pin(s, n) == -1);
  CHECK(!apply(s, SetPins{{{5, Eigen::RowVector3d::Zero()}, {5, Eigen::RowVector3d::Ones()}}}));  // twice
  CHECK(!apply(s, SetPins{{{5, Eigen::RowVector3d(0.0, std::nan(""), 0.0)}}}));
  CHECK(s.document.pins.empty());
  CHECK(s.undo_stack.empty());
  REQUIRE(add_pin(s, 5) == 0);
  CHECK(!move_pin(s, 1, Eigen::RowVector3d::Zero(), true));  // no such pin
  // The cage locked: no pose change.
  s.ui.cage_locked = true;
  CHECK(!move_pin(s, 0, Eigen::RowVector3d(0.0, 1.0, 0.0), true));
  CHECK(s.document.cage_pose == s.document.cage->V);
  s.ui.cage_locked = false;
  // Not bound (No coords): refused with a message, nothing moves.
  REQUIRE(apply(s, SetCoords{CoordKind::None}));
  CHECK(!move_pin(s, 0, Eigen::RowVector3d(0.0, 1.0, 0.0), true));
  CHECK(s.document.cage_pose == s.document.cage->V);
  REQUIRE(apply(s, SetCoords{CoordKind::MeanValue}));
  REQUIRE(remove_pin(s, 0));
  CHECK(s.document.pins.empty());
  REQUIRE(add_pin(s, 7) == 0);
  // Another character: the pins named the old one's vertices.
  REQUIRE(apply(s, ReplaceCharacter{default_scene().character, "again.obj"}));
  CHECK(s.document.pins.empty());
}

TEST_CASE("pins and their targets round-trip through the session file", "[app][pins][io]") {
  AppState s;
  open_default_scene(s);
  const Landmarks l = landmarks();
  REQUIRE(add_pin(s, l.head) == 0);
  REQUIRE(add_pin(s, l.hand) == 1);
  drag_pin_to(s, 1, shown(s, l.hand) + Eigen::RowVector3d(0.0, 0.25, 0.0), 2, begin_gesture(s));
  SessionData d;
  REQUIRE(session_from_state(s, d).ok);
  const std::string text = session_to_json(d, "/");
  SessionData back;
  REQUIRE(session_from_json(text, "pins.cagelab", "/", back, false).ok);
  REQUIRE(back.pins.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    CHECK(back.pins[k].vertex == s.document.pins[k].vertex);
    CHECK(back.pins[k].target == s.document.pins[k].target);  // full precision
  }
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(apply_session(t, back, "pins.cagelab").ok);
  REQUIRE(t.document.pins.size() == 2);
  CHECK(t.document.pins[1].target == s.document.pins[1].target);

  // A pinned vertex beyond the character, or one pinned twice, is refused naming the file.
  SessionData bad = back;
  bad.pins[0].vertex = default_scene().character->vertex_count();
  const Status st = apply_session(t, bad, "far.cagelab");
  CHECK(!st.ok);
  CHECK(st.message.find("far.cagelab") != std::string::npos);
  nlohmann::json j = nlohmann::json::parse(text);
  j["pins"] = nlohmann::json::parse(R"([{"vertex": 3, "target": [0, 0, 0]}, {"vertex": 3, "target": [1, 1, 1]}])");
  const std::string twice = j.dump(1);
  SessionData untouched;
  const Status st2 = session_from_json(twice, "twice.cagelab", "/", untouched, false);
  CHECK(!st2.ok);
  CHECK(st2.message.find("twice.cagelab") != std::string::npos);
  CHECK(st2.message.find("pinned twice") != std::string::npos);
  CHECK(untouched.pins.empty());
}

TEST_CASE("a pin drag shows the core's deformation of the solved pose, for linear and green-like types",
          "[app][pins][coords]") {
  for (CoordKind kind : {CoordKind::Green, CoordKind::Somigliana}) {
    INFO(coord_kind_label(kind));
    AppState s;
    open_default_scene(s);
    auto b = std::make_shared<Binding>();
    REQUIRE(cagelab::bind(*default_scene().character, *default_scene().cage, kind, *b).ok);
    s.bindings.push_back({default_scene().character, default_scene().cage, kind, b, "test"});
    REQUIRE(apply(s, SetCoords{kind}));
    REQUIRE(s.scene.binding == b);
    const Landmarks l = landmarks();
    for (long v : {l.left_foot, l.right_foot, l.head}) REQUIRE(add_pin(s, v) >= 0);
    const int hand = add_pin(s, l.hand);
    const Eigen::RowVector3d target = shown(s, l.hand) + Eigen::RowVector3d(-0.2, 0.4, 0.0);
    drag_pin_to(s, hand, target, 4, begin_gesture(s));
    const Eigen::MatrixXd expected = b->deform(s.document.cage_pose);
    CHECK((character_vertices(s) - expected).rowwise().norm().maxCoeff() < 1e-6 * scene_scale());
    CHECK((shown(s, l.hand) - target).norm() < 0.05 * scene_scale());
  }
}

TEST_CASE("pins keep posing after the type changes under them while posed", "[app][pins][coords]") {
  AppState s;
  open_default_scene(s);
  s.ui.auto_bind = true;
  const Landmarks l = landmarks();
  for (long v : {l.left_foot, l.right_foot, l.head}) REQUIRE(add_pin(s, v) >= 0);
  const int hand = add_pin(s, l.hand);
  drag_pin_to(s, hand, shown(s, l.hand) + Eigen::RowVector3d(0.0, 0.4, 0.0), 4, begin_gesture(s));
  REQUIRE(apply(s, SetCoords{CoordKind::Somigliana}));
  wait_for_weights(s);
  REQUIRE(s.scene.binding != nullptr);
  REQUIRE(s.scene.binding->kind() == CoordKind::Somigliana);
  CHECK((character_vertices(s) - s.scene.binding->deform(s.document.cage_pose)).rowwise().norm().maxCoeff() <
        1e-6 * scene_scale());
  const Eigen::RowVector3d target = shown(s, l.hand) + Eigen::RowVector3d(-0.3, 0.0, 0.0);
  drag_pin_to(s, hand, target, 6, begin_gesture(s));
  CHECK((character_vertices(s) - s.scene.binding->deform(s.document.cage_pose)).rowwise().norm().maxCoeff() <
        1e-6 * scene_scale());
  CHECK((shown(s, l.hand) - target).norm() < 0.05 * scene_scale());
}
