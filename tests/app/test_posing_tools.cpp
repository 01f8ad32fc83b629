// The posing tools in the viewer's state on the default scene (symmetric about x = 0): a picked
// pivot, mirrored edits and poses, the soft selection, undo and the session file.
#include <functional>

#include "app/state/gizmo.h"
#include "app/state/session.h"
#include "app_test_util.h"
#include "cagelab/pose_edit.h"

using namespace cagelab;
using namespace cagelab::app;
using cagelab_test::default_scene;
using cagelab_test::open_default_scene;

namespace {

/// The handles of the character's left paw (largest x).
std::vector<int> left_paw(const AppState& s) {
  std::vector<int> out;
  const Eigen::MatrixXd& C = s.document.cage_pose;
  const double reach = C.col(0).maxCoeff();
  for (long i = 0; i < C.rows(); ++i)
    if (C(i, 0) > 0.85 * reach) out.push_back(static_cast<int>(i));
  return out;
}

void set_tools(AppState& s, const std::function<void(PosingTools&)>& edit) {
  PosingTools t = s.document.tools;
  edit(t);
  REQUIRE(apply(s, SetPosingTools{t}));
}

}  // namespace

TEST_CASE("a rotation turns the selection about the picked pivot, as the closed form does", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  const std::vector<int> paw = left_paw(s);
  REQUIRE(paw.size() >= 3);
  select_handles(s, paw, SelectOp::Replace);
  const Eigen::RowVector3d elbow(0.45, 1.35, 0.0);
  set_tools(s, [&](PosingTools& t) {
    t.pivot = PosingTools::Pivot::Point;
    t.point = elbow;
  });
  CHECK(pivot_point(s) == elbow);
  const Eigen::MatrixXd before = s.document.cage_pose;
  const double angle = 0.8;
  REQUIRE(apply(s, RotateSelection{Eigen::Vector3d::UnitZ(), angle}));
  for (int h : paw) {
    const double x = before(h, 0) - elbow[0], y = before(h, 1) - elbow[1];
    const Eigen::RowVector3d expected(elbow[0] + std::cos(angle) * x - std::sin(angle) * y,
                                      elbow[1] + std::sin(angle) * x + std::cos(angle) * y, before(h, 2));
    CHECK((s.document.cage_pose.row(h) - expected).norm() < 1e-12);
  }
  // The 3D cursor as the pivot: a scaling about it keeps it fixed.
  set_tools(s, [&](PosingTools& t) {
    t.pivot = PosingTools::Pivot::Cursor;
    t.cursor = s.document.cage_pose.row(paw[0]);
  });
  const Eigen::RowVector3d fixed = s.document.cage_pose.row(paw[0]);
  ScaleSelection scale;
  scale.factor = 1.5;
  REQUIRE(apply(s, scale));
  CHECK((s.document.cage_pose.row(paw[0]) - fixed).norm() < 1e-12);
  // Undo: the scaling, then the cursor, then the rotation.
  REQUIRE(undo(s));
  REQUIRE(undo(s));
  CHECK(s.document.tools.pivot == PosingTools::Pivot::Point);
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == before);
}

TEST_CASE("with symmetry on, moving the left paw moves the right one in the mirror", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  REQUIRE(detect_symmetry(s));
  CHECK(s.document.tools.symmetry);
  CHECK(std::abs(s.document.tools.plane.normal[0]) == Approx(1.0));
  const std::vector<int>& partner = mirror_partners_for(s);
  REQUIRE(partner.size() == static_cast<size_t>(s.cage_vertex_count()));
  const std::vector<int> paw = left_paw(s);
  select_handles(s, paw, SelectOp::Replace);
  const Eigen::MatrixXd rest = s.document.cage_pose;
  const Eigen::RowVector3d d(0.1, 0.3, -0.05);
  REQUIRE(apply(s, TranslateSelection{d}));
  const Eigen::RowVector3d d_mirrored(-d[0], d[1], d[2]);
  for (int h : paw) {
    CHECK((s.document.cage_pose.row(h) - (rest.row(h) + d)).norm() < 1e-12);
    const int p = partner[static_cast<size_t>(h)];
    CHECK((s.document.cage_pose.row(p) - (rest.row(p) + d_mirrored)).norm() < 1e-12);
  }
  // The same as the two edits by hand, with symmetry off.
  AppState t;
  open_default_scene(t);
  select_handles(t, paw, SelectOp::Replace);
  REQUIRE(apply(t, TranslateSelection{d}));
  std::vector<int> right;
  for (int h : paw) right.push_back(partner[static_cast<size_t>(h)]);
  select_handles(t, right, SelectOp::Replace);
  REQUIRE(apply(t, TranslateSelection{d_mirrored}));
  CHECK((s.document.cage_pose - t.document.cage_pose).cwiseAbs().maxCoeff() < 1e-12);
  // One edit, one undo step, both sides.
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == rest);
}

TEST_CASE("Mirror pose swaps left and right; twice gives the pose back", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  REQUIRE(detect_symmetry(s));
  set_tools(s, [](PosingTools& t) { t.symmetry = false; });
  const std::vector<int> paw = left_paw(s);
  select_handles(s, paw, SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.4, 0.0)}));  // the left paw up, alone
  const Eigen::MatrixXd posed = s.document.cage_pose;
  REQUIRE(apply(s, MirrorPose{}));
  const std::vector<int>& partner = mirror_partners_for(s);
  for (int h : paw) {
    const int p = partner[static_cast<size_t>(h)];
    CHECK(s.document.cage_pose(p, 1) == Approx(posed(h, 1)));  // the right paw is up now
    CHECK(s.document.cage_pose(h, 1) == Approx(posed(p, 1)));  // and the left one down
  }
  REQUIRE(apply(s, MirrorPose{}));
  CHECK((s.document.cage_pose - posed).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE(undo(s));
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == posed);
}

TEST_CASE("an asymmetric cage is refused with the vertex that has no partner", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  auto cage = std::make_shared<Mesh>(*default_scene().cage);
  cage->V.row(5) += Eigen::RowVector3d(0.0, 0.0, 0.5);  // well out of place
  REQUIRE(apply(s, ReplaceCage{cage, "lopsided.obj"}));
  const PosingTools before = s.document.tools;
  CHECK_FALSE(detect_symmetry(s));
  REQUIRE(!s.ui.messages.empty());
  CHECK(s.ui.messages.back().text.find("lopsided.obj") != std::string::npos);
  CHECK(s.ui.messages.back().text.find("not symmetric") != std::string::npos);
  CHECK(s.document.tools.symmetry == before.symmetry);
  std::string problem;
  CHECK(mirror_partners_for(s, &problem).empty());
  CHECK(problem.find("not symmetric") != std::string::npos);
  // Symmetry left on does not guess: the edit is the plain one.
  set_tools(s, [](PosingTools& t) { t.symmetry = true; });
  select_handle(s, 0, SelectOp::Replace);
  const Eigen::MatrixXd rest = s.document.cage_pose;
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.1, 0.0)}));
  long moved = 0;
  for (long i = 0; i < rest.rows(); ++i) moved += s.document.cage_pose.row(i) != rest.row(i);
  CHECK(moved == 1);
  CHECK_FALSE(apply(s, MirrorPose{}));
}

TEST_CASE("soft selection: handles near the selection follow a drag in part", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  const std::vector<int> paw = left_paw(s);
  select_handles(s, paw, SelectOp::Replace);
  const double radius = 0.25 * s.scene.cage_diagonal;
  set_tools(s, [&](PosingTools& t) { t.falloff = radius; });
  const Eigen::MatrixXd rest = s.document.cage_pose;
  const Eigen::VectorXd w = falloff_weights(rest, paw, radius);
  const Eigen::RowVector3d d(0.0, 0.2, 0.0);
  REQUIRE(apply(s, TranslateSelection{d}));
  long partial = 0;
  for (long i = 0; i < rest.rows(); ++i) {
    CHECK((s.document.cage_pose.row(i) - (rest.row(i) + w[i] * d)).norm() < 1e-12);
    partial += w[i] > 0.0 && w[i] < 1.0;
  }
  CHECK(partial > 0);
  CHECK(w.minCoeff() == 0.0);  // the far side stays
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == rest);
}

TEST_CASE("the posing tools round-trip through the session file", "[app][posing][io]") {
  AppState s;
  open_default_scene(s);
  set_tools(s, [](PosingTools& t) {
    t.pivot = PosingTools::Pivot::Cursor;
    t.point = Eigen::RowVector3d(0.1, 0.2, 0.3);
    t.cursor = Eigen::RowVector3d(-0.4, 1.5, 0.25);
    t.symmetry = true;
    t.plane = MirrorPlane{Eigen::Vector3d::UnitX(), 0.0};
    t.falloff = 0.125;
  });
  SessionData d;
  REQUIRE(session_from_state(s, d).ok);
  SessionData back;
  REQUIRE(session_from_json(session_to_json(d, "/"), "tools.cagelab", "/", back, false).ok);
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(apply_session(t, back, "tools.cagelab").ok);
  const PosingTools& a = s.document.tools;
  const PosingTools& b = t.document.tools;
  CHECK(b.pivot == a.pivot);
  CHECK(b.point == a.point);
  CHECK(b.cursor == a.cursor);
  CHECK(b.symmetry);
  CHECK(b.plane.normal == a.plane.normal);
  CHECK(b.falloff == a.falloff);
  // A bad value is refused naming the file and the member.
  SessionData bad;
  const std::string text = session_to_json(d, "/");
  std::string broken = text;
  const size_t at = broken.find("\"pivot\": \"cursor\"");
  REQUIRE(at != std::string::npos);
  broken.replace(at, std::string("\"pivot\": \"cursor\"").size(), "\"pivot\": \"elbow\"");
  const Status st = session_from_json(broken, "bad.cagelab", "/", bad, false);
  CHECK_FALSE(st.ok);
  CHECK(st.message.find("bad.cagelab") != std::string::npos);
  CHECK(st.message.find("pivot") != std::string::npos);
}

TEST_CASE("the gizmo: an arrow moves along its axis, a ring turns about the pivot, a box scales", "[app][posing]") {
  AppState s;
  open_default_scene(s);
  const std::vector<int> paw = left_paw(s);
  select_handles(s, paw, SelectOp::Replace);
  const Eigen::MatrixXd rest = s.document.cage_pose;

  // Move: drag the X arrow's tip 30 pixels further along the drawn axis.
  s.ui.gizmo = GizmoKind::Move;
  GizmoLayout g = gizmo_layout(s);
  REQUIRE(g.visible);
  REQUIRE(g.axis_usable[0]);
  const Eigen::Vector2d tip = g.tip[0], along = (g.tip[0] - g.centre).normalized();
  const GizmoPart part = pick_gizmo(g, tip.x(), tip.y());
  REQUIRE(part == GizmoPart{GizmoPart::Axis, 0});
  const std::uint64_t gesture = begin_gesture(s);
  const Eigen::Vector2d to = tip + 30.0 * along;
  REQUIRE(gizmo_drag(s, g, part, tip.x(), tip.y(), to.x(), to.y(), gesture));
  const double expected = 30.0 * g.world_length / (g.tip[0] - g.centre).norm();
  for (int h : paw) {
    const Eigen::RowVector3d moved = s.document.cage_pose.row(h) - rest.row(h);
    CHECK(moved[0] == Approx(expected).epsilon(1e-9));
    CHECK(std::abs(moved[1]) < 1e-12);
    CHECK(std::abs(moved[2]) < 1e-12);
  }
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == rest);

  // Rotate: along the Z ring from +x towards +y about a picked pivot: the paw turns up about z.
  PosingTools t = s.document.tools;
  t.pivot = PosingTools::Pivot::Point;
  t.point = Eigen::RowVector3d(0.45, 1.35, 0.0);
  REQUIRE(apply(s, SetPosingTools{t}));
  s.ui.gizmo = GizmoKind::Rotate;
  g = gizmo_layout(s);
  REQUIRE(g.visible);
  const Eigen::Vector2d r0 = g.ring[2][2], r1 = g.ring[2][6];  // off the other rings
  REQUIRE(pick_gizmo(g, r0.x(), r0.y()) == GizmoPart{GizmoPart::Ring, 2});
  REQUIRE(gizmo_drag(s, g, {GizmoPart::Ring, 2}, r0.x(), r0.y(), r1.x(), r1.y(), begin_gesture(s)));
  for (int h : paw) {
    const Eigen::RowVector3d a = rest.row(h) - t.point, b = s.document.cage_pose.row(h) - t.point;
    CHECK(b.norm() == Approx(a.norm()).epsilon(1e-12));  // about the pivot
    CHECK(b[2] == Approx(a[2]).margin(1e-12));           // about z
    CHECK(b[1] > a[1] + 0.05);                           // from +x towards +y
  }
  REQUIRE(undo(s));

  // Scale: the X box dragged outwards stretches the paw along x about the pivot only.
  s.ui.gizmo = GizmoKind::Scale;
  g = gizmo_layout(s);
  const Eigen::Vector2d box = g.tip[0], out = box + 20.0 * (g.tip[0] - g.centre).normalized();
  REQUIRE(pick_gizmo(g, box.x(), box.y()) == GizmoPart{GizmoPart::Axis, 0});
  REQUIRE(gizmo_drag(s, g, {GizmoPart::Axis, 0}, box.x(), box.y(), out.x(), out.y(), begin_gesture(s)));
  for (int h : paw) {
    const Eigen::RowVector3d a = rest.row(h) - t.point, b = s.document.cage_pose.row(h) - t.point;
    CHECK(b[0] > a[0]);
    CHECK(b[1] == Approx(a[1]).margin(1e-12));
    CHECK(b[2] == Approx(a[2]).margin(1e-12));
  }
  // The gizmo is hidden without a selection and with the cage locked.
  deselect_all(s);
  CHECK_FALSE(gizmo_layout(s).visible);
  select_handles(s, paw, SelectOp::Replace);
  s.ui.cage_locked = true;
  CHECK_FALSE(gizmo_layout(s).visible);
}
