// The comparison view in a hidden viewer window on the default scene: the split canvas read back
// (Viewer::canvas_image renders every view offscreen) has the character in each view; at rest mean
// value and Green coordinates give the same silhouette; the difference heat map is blue at rest and
// not after a pose change; unlinked cameras and the second cage move one view only; the Metrics
// window's numbers are those of cagelab/metrics.h. With CAGELAB_SCREENSHOT_DIR set, the window
// (UI included) is written there as compare_*.png.
#include <cstdlib>
#include <filesystem>

#include "app/panels/panels.h"
#include "app/viewer/compare_input.h"
#include "app/viewer/viewer.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/metrics.h"
#include "render/canvas.h"
#include "render/gl_context.h"
#include "viewer_test_util.h"

using namespace cagelab;
using namespace cagelab::app;

namespace {

/// Frames until the background binding and metrics are done (and the views follow).
void settle(Viewer& v) {
  AppState& s = v.state();
  REQUIRE(v.frame());  // the frame that starts what the last changes need
  for (int i = 0; i < 200000 && (s.ui.worker.busy() || metrics_pending(s) || s.compare.bind_requested); ++i)
    REQUIRE(v.frame());
  REQUIRE(v.frame());
  REQUIRE(v.frame());
}

/// One flag per pixel of view k's rectangle in the split canvas image: not the background colour.
struct Mask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> on;
  long count() const { return static_cast<long>(std::count(on.begin(), on.end(), 1)); }
};

Mask view_mask(const AppState& s, const render::Image& img, int k) {
  const CompareViewSlot& v = s.compare.views[static_cast<size_t>(k)];
  const int x0 = v.x - s.compare.canvas_x, y0 = v.y - s.compare.canvas_y;
  const auto& bg = s.view.render.background;
  Mask m;
  m.width = v.width;
  m.height = v.height;
  m.on.assign(static_cast<size_t>(v.width) * static_cast<size_t>(v.height), 0);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const std::uint8_t* p = img.pixel(x0 + x, y0 + y);
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(p[c]) - int(bg[size_t(c)] * 255.0f + 0.5f)));
      m.on[static_cast<size_t>(y) * static_cast<size_t>(v.width) + static_cast<size_t>(x)] = d > 12;
    }
  return m;
}

/// Share of the pixels set in either mask that differ between them.
double mask_difference(const Mask& a, const Mask& b) {
  const int w = std::min(a.width, b.width), h = std::min(a.height, b.height);
  long either = 0, differ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool p = a.on[size_t(y) * size_t(a.width) + size_t(x)], q = b.on[size_t(y) * size_t(b.width) + size_t(x)];
      either += p || q;
      differ += p != q;
    }
  return either ? double(differ) / double(either) : 0.0;
}

/// Over view k's character pixels: the share that is clearly blue (the cold end of the jet map).
double blue_share(const AppState& s, const render::Image& img, int k) {
  const Mask m = view_mask(s, img, k);
  const CompareViewSlot& v = s.compare.views[static_cast<size_t>(k)];
  long on = 0, blue = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      if (!m.on[size_t(y) * size_t(m.width) + size_t(x)]) continue;
      const std::uint8_t* p = img.pixel(v.x - s.compare.canvas_x + x, v.y - s.compare.canvas_y + y);
      ++on;
      blue += p[2] > p[0] + 25 && p[2] > p[1] + 15;
    }
  return on ? double(blue) / double(on) : 0.0;
}

std::vector<int> paw_handles(const AppState& s, double share) {
  const Eigen::MatrixXd& C = s.document.cage_pose;
  const double xmax = C.col(0).maxCoeff(), xmin = C.col(0).minCoeff();
  std::vector<int> paw;
  for (long i = 0; i < C.rows(); ++i)
    if (C(i, 0) > xmax - share * (xmax - xmin)) paw.push_back(static_cast<int>(i));
  return paw;
}

void save_window(Viewer& v, const char* name) {
  const char* dir = std::getenv("CAGELAB_SCREENSHOT_DIR");
  if (!dir) return;
  v.keep_window_images(true);
  REQUIRE(v.frame());
  REQUIRE(render::write_png(std::string(dir) + "/" + name, v.window_image()).ok);
  v.keep_window_images(false);
}

}  // namespace

TEST_CASE("two views: the character in both halves, the same silhouette at rest, the heat map follows the pose",
          "[app][deform]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  settle(*v);
  REQUIRE(s.scene.binding != nullptr);
  s.view.render.draw_cage = false;
  s.view.camera.rotation = glm::dquat(1, 0, 0, 0);  // from the front
  set_compare_layout(s, CompareLayout::Two);
  s.compare.views[1].kind = CoordKind::Green;
  settle(*v);
  frame_all(s);
  REQUIRE(v->frame());
  REQUIRE(view_is_bound(s, 0));
  REQUIRE(view_is_bound(s, 1));
  CHECK(view_kind(s, 1) == CoordKind::Green);
  // Side by side, each about half the canvas.
  const CompareViewSlot& left = s.compare.views[0];
  const CompareViewSlot& right = s.compare.views[1];
  CHECK(left.width > s.compare.canvas_width / 2 - 8);
  CHECK(right.x >= left.x + left.width);
  CHECK(right.x + right.width <= s.compare.canvas_x + s.compare.canvas_width);

  const render::Image rest = v->canvas_image(1, false);
  REQUIRE(rest.width == s.compare.canvas_width);
  REQUIRE(rest.height == s.compare.canvas_height);
  const Mask a = view_mask(s, rest, 0), b = view_mask(s, rest, 1);
  const double area = double(a.width) * a.height;
  INFO("character pixels: left " << a.count() << ", right " << b.count() << " of " << area);
  CHECK(a.count() > 0.02 * area);
  CHECK(b.count() > 0.02 * area);
  // Linked cameras, rest pose: both types reproduce the rest shape, so the silhouettes match.
  const double rest_diff = mask_difference(a, b);
  INFO("rest silhouettes differ on " << rest_diff * 100 << "% of the pixels");
  CHECK(rest_diff < 0.01);

  // The heat map at rest: (near) zero distance, the cold end of the map.
  s.compare.show_difference = true;
  s.compare.difference_a = CoordKind::MeanValue;
  s.compare.difference_b = CoordKind::Green;
  settle(*v);
  REQUIRE(s.compare.has_difference);
  REQUIRE(difference_view(s) == 1);
  CHECK(s.compare.difference_stats.max < 1e-4);
  const render::Image heat_rest = v->canvas_image(1, false);
  const double blue_rest = blue_share(s, heat_rest, 1);
  INFO("blue share at rest " << blue_rest);
  CHECK(blue_rest > 0.8);
  CHECK(blue_share(s, heat_rest, 0) < 0.05);  // the left view keeps its clay colour
  save_window(*v, "compare_two_rest.png");

  // A pose: the paw lifted. Both views deform, and the heat map warms up where the types disagree.
  select_handles(s, paw_handles(s, 0.25), SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.5, 0.0)}));
  REQUIRE(v->frame());
  REQUIRE(v->frame());
  const DeformationDifference stats = s.compare.difference_stats;
  INFO("posed: max " << stats.max << ", rms " << stats.rms);
  CHECK(stats.max > 1e-3);
  CHECK(stats.rms > 0.0);
  // Same numbers as the core's, from the two bindings in double precision (the views use floats).
  const Eigen::MatrixXd V_mvc = cached_binding(s, CoordKind::MeanValue)->deform(s.document.cage_pose);
  const Eigen::MatrixXd V_green = cached_binding(s, CoordKind::Green)->deform(s.document.cage_pose);
  const DeformationDifference core = deformation_difference(V_mvc, V_green, bbox_diagonal(s.document.character->V));
  CHECK(stats.max == Approx(core.max).margin(1e-5));
  CHECK(stats.rms == Approx(core.rms).margin(1e-5));
  const render::Image heat_posed = v->canvas_image(1, false);
  const double blue_posed = blue_share(s, heat_posed, 1);
  INFO("blue share posed " << blue_posed);
  CHECK(blue_posed < blue_rest - 0.05);
  save_window(*v, "compare_two.png");

  // Handle weights: both views show the selected paw handles' weights (blue far from the paw).
  s.compare.show_difference = false;
  set_compare_mode(s, CompareMode::Weights);
  CHECK(s.view.render.show_weights);
  REQUIRE(v->frame());
  const render::Image weights = v->canvas_image(1, false);
  INFO("blue share of the weight views: " << blue_share(s, weights, 0) << ", " << blue_share(s, weights, 1));
  CHECK(blue_share(s, weights, 0) > 0.3);
  CHECK(blue_share(s, weights, 1) > 0.3);
  save_window(*v, "compare_weights.png");
  set_compare_mode(s, CompareMode::Deformation);
  CHECK_FALSE(s.view.render.show_weights);

  // Unlinked cameras: turning view 2's camera changes its silhouette only.
  set_link_cameras(s, false);
  REQUIRE(v->frame());
  const render::Image before = v->canvas_image(1, false);
  s.compare.views[1].camera.orbit(0.4 * right.width, 0.0, right.height);
  REQUIRE(v->frame());
  const render::Image after = v->canvas_image(1, false);
  CHECK(mask_difference(view_mask(s, before, 0), view_mask(s, after, 0)) < 0.001);
  CHECK(mask_difference(view_mask(s, before, 1), view_mask(s, after, 1)) > 0.05);
  CHECK(render::gl_error_text().empty());
}

TEST_CASE("the Metrics window's numbers are the core metrics of each binding", "[app][coords]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  settle(*v);
  s.compare.show_metrics = true;
  start_compute_weights(s, {CoordKind::Green});
  settle(*v);
  wait_for_metrics(s);
  REQUIRE(v->frame());
  const Mesh& character = *s.document.character;
  const Mesh& cage = *s.document.cage;
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    INFO(coord_kind_name(kind));
    const auto b = cached_binding(s, kind);
    REQUIRE(b);
    const MetricsRow* row = metrics_row(s, kind);
    REQUIRE(row);
    const WeightMetrics m = weight_metrics(character.V, character.F, cage.V, b->W());
    CHECK(row->kind == kind);
    CHECK(row->metrics.min_weight == m.min_weight);
    CHECK(row->metrics.negative_share == m.negative_share);
    CHECK(row->metrics.locality_support_share == m.locality_support_share);
    CHECK(row->metrics.locality_falloff_radius == m.locality_falloff_radius);
    CHECK(row->metrics.smoothness_dirichlet == Approx(m.smoothness_dirichlet).epsilon(1e-12));
    CHECK(row->rest_error == Approx(rest_error(character.V, b->deform(cage.V))).margin(1e-15));
    CHECK(row->weight_bytes == static_cast<long long>((b->W().size() + b->Psi().size()) * sizeof(double)));
    CHECK(row->bind_seconds > 0.0);
  }
  // Green's vertex weights are signed.
  CHECK(metrics_row(s, CoordKind::Green)->metrics.min_weight < 0.0);

  // Pose differences against the shown (mean value) coordinates.
  select_handles(s, paw_handles(s, 0.25), SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.3, 0.0)}));
  REQUIRE(v->frame());
  REQUIRE(s.compare.pose_differences.size() == 2);
  const double diag = bbox_diagonal(character.V);
  const Eigen::MatrixXd V_mvc = cached_binding(s, CoordKind::MeanValue)->deform(s.document.cage_pose);
  for (const PoseDifferenceRow& r : s.compare.pose_differences) {
    const DeformationDifference d =
        deformation_difference(cached_binding(s, r.kind)->deform(s.document.cage_pose), V_mvc, diag);
    CHECK(r.difference.max == Approx(d.max).margin(1e-5));
    CHECK(r.difference.rms == Approx(d.rms).margin(1e-5));
    if (r.kind == CoordKind::MeanValue)
      CHECK(r.difference.max < 1e-5);
    else
      CHECK(r.difference.max > 1e-3);
  }
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());  // the window itself draws
}

TEST_CASE("second cage: its own binding and pose in view 2", "[app][deform]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  settle(*v);
  // A second cage: the default one, 10% larger about its centre.
  Mesh bigger = *s.document.cage;
  const Eigen::RowVector3d centre = bigger.V.colwise().mean();
  bigger.V = ((bigger.V.rowwise() - centre) * 1.1).rowwise() + centre;
  const std::string dir = cagelab_test::temp_folder("compare");
  REQUIRE(write_mesh(dir + "/bigger.obj", bigger).ok);
  REQUIRE(load_second_cage(s, dir + "/bigger.obj"));
  CHECK(s.compare.mode == CompareMode::SecondCage);
  CHECK(comparing(s));
  s.compare.views[1].kind = CoordKind::MeanValue;
  request_compare_bindings(s);
  s.view.render.draw_cage = false;
  s.view.camera.rotation = glm::dquat(1, 0, 0, 0);
  settle(*v);
  frame_all(s);
  REQUIRE(v->frame());
  REQUIRE(view_uses_second_cage(s, 1));
  REQUIRE(view_is_bound(s, 1));
  const render::Image rest = v->canvas_image(1, false);
  CHECK(mask_difference(view_mask(s, rest, 0), view_mask(s, rest, 1)) < 0.01);  // both reproduce the rest shape

  // Posing the second cage moves view 2's character only; the document is untouched.
  const Eigen::MatrixXd pose_before = s.document.cage_pose;
  const std::vector<int> paw = paw_handles(s, 0.25);
  for (int k : paw) s.compare.second.selected[static_cast<size_t>(k)] = 1;
  translate_second_selection(s, Eigen::RowVector3d(0.0, 0.5, 0.0));
  REQUIRE(v->frame());
  const render::Image posed = v->canvas_image(1, false);
  CHECK(mask_difference(view_mask(s, rest, 0), view_mask(s, posed, 0)) < 0.001);
  CHECK(mask_difference(view_mask(s, rest, 1), view_mask(s, posed, 1)) > 0.01);
  CHECK(s.document.cage_pose == pose_before);
  s.view.render.draw_cage = true;
  save_window(*v, "compare_second_cage.png");
  const Eigen::MatrixXd posed_pose = s.compare.second.pose;
  reset_second_pose(s);
  CHECK(s.compare.second.pose == s.compare.second.mesh->V);

  // The second cage's own undo history: the rest pose and a drag are undone and redone, and the
  // document's history is not touched.
  CHECK(undo_second_pose(s));
  CHECK(s.compare.second.pose == posed_pose);
  push_second_undo(s);  // what a click on a handle does before its drag
  translate_second_selection(s, Eigen::RowVector3d(0.1, 0.0, 0.0));
  const Eigen::MatrixXd dragged = s.compare.second.pose;
  CHECK(undo_second_pose(s));
  CHECK(s.compare.second.pose == posed_pose);
  CHECK(redo_second_pose(s));
  CHECK(s.compare.second.pose == dragged);
  CHECK_FALSE(redo_second_pose(s));
  CHECK(undo_second_pose(s));
  CHECK(s.compare.second.pose == posed_pose);
  CHECK_FALSE(undo_second_pose(s));  // the undone rest pose was dropped by the new drag
  CHECK(s.document.cage_pose == pose_before);
  s.view.render.draw_cage = false;
  REQUIRE(v->frame());
  CHECK(mask_difference(view_mask(s, posed, 1), view_mask(s, v->canvas_image(1, false), 1)) < 0.001);
  // Rotating and scaling the selection (Ctrl+drag, Ctrl+wheel in its view) about its centroid; the
  // other handles stay, and each step is undone on its own.
  s.compare.active_view = 1;
  CHECK(canvas_hint(s, Mode::Camera).find("Ctrl+drag rotates") != std::string::npos);
  auto centroid = [&](const Eigen::MatrixXd& P) {
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int k : paw) sum += P.row(k);
    return Eigen::RowVector3d(sum / static_cast<double>(paw.size()));
  };
  const Eigen::MatrixXd before = s.compare.second.pose;
  const Eigen::RowVector3d c0 = centroid(before);
  push_second_undo(s);
  REQUIRE(second_cage_drag(s, 0.0, 0.25 * s.ui.canvas_height, true));  // an eighth of a turn about the camera's right
  const Eigen::MatrixXd turned = s.compare.second.pose;
  CHECK((centroid(turned) - c0).norm() <= 1e-12);
  double moved = 0;
  for (int k : paw) {
    CHECK(std::abs((turned.row(k) - c0).norm() - (before.row(k) - c0).norm()) <= 1e-12);
    moved = std::max(moved, (turned.row(k) - before.row(k)).norm());
  }
  CHECK(moved > 0.01);
  for (Eigen::Index i = 0; i < before.rows(); ++i)
    if (!s.compare.second.selected[static_cast<size_t>(i)]) CHECK(turned.row(i) == before.row(i));
  push_second_undo(s);
  REQUIRE(second_cage_wheel(s, 10.0));
  for (int k : paw)
    CHECK((s.compare.second.pose.row(k) - c0).norm() == Approx(std::pow(1.01, 10.0) * (turned.row(k) - c0).norm()));
  REQUIRE(v->frame());
  CHECK(mask_difference(view_mask(s, posed, 1), view_mask(s, v->canvas_image(1, false), 1)) > 0.001);
  save_window(*v, "compare_second_cage_rotated.png");
  CHECK(undo_second_pose(s));
  CHECK(s.compare.second.pose == turned);
  CHECK(undo_second_pose(s));
  CHECK(s.compare.second.pose == before);
  CHECK(s.document.cage_pose == pose_before);
  s.compare.second.selected.assign(s.compare.second.selected.size(), 0);
  CHECK_FALSE(second_cage_wheel(s, 1.0));  // nothing selected: nothing to scale
  CHECK(s.compare.second.pose == before);

  // Rectangles (Shift / Alt + drag in its view) select and deselect the second cage's handles only:
  // the left half of the view takes the handles left of the camera's centre plane.
  const std::vector<std::uint8_t> doc_selected = s.ui.selected;
  const render::Camera& cam = view_camera(s, 1);
  const double w = s.ui.canvas_width, h = s.ui.canvas_height;
  select_second_in_rectangle(s, cam, 0, 0, 0.5 * w, h, true);
  long left = 0, expected = 0;
  for (Eigen::Index i = 0; i < before.rows(); ++i) {
    const glm::dvec3 q = cam.project({before(i, 0), before(i, 1), before(i, 2)}, w, h);
    expected += q.x <= 0.5 * w && q.z >= 0 && q.z <= 1;
    left += s.compare.second.selected[static_cast<size_t>(i)];
  }
  CHECK(left == expected);
  CHECK(left > 0);
  CHECK(left < before.rows());
  select_second_in_rectangle(s, cam, w, h, 0, 0, false);  // the whole view, deselecting
  CHECK(std::count(s.compare.second.selected.begin(), s.compare.second.selected.end(), 1) == 0);
  CHECK(s.ui.selected == doc_selected);
  CHECK(s.compare.second.pose == before);

  // A new second cage starts a new history.
  REQUIRE(redo_second_pose(s));
  REQUIRE(load_second_cage(s, dir + "/bigger.obj"));
  CHECK(s.compare.second.undo_poses.empty());
  CHECK(s.compare.second.redo_poses.empty());
  std::filesystem::remove_all(dir);
}

TEST_CASE("four views: mean value, Green, harmonic and the heat map", "[app][slow]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  settle(*v);
  set_compare_layout(s, CompareLayout::Four);
  s.compare.show_difference = true;
  settle(*v);
  REQUIRE(v->frame());
  for (int k = 0; k < 4; ++k) {
    INFO("view " << k + 1);
    CHECK(view_is_bound(s, k));
  }
  CHECK(view_kind(s, 2) == CoordKind::Harmonic);
  CHECK(difference_view(s) == 3);
  const render::Image img = v->canvas_image(1, false);
  for (int k = 0; k < 4; ++k) {
    const Mask m = view_mask(s, img, k);
    INFO("view " << k + 1 << ": " << m.count() << " character pixels");
    CHECK(m.count() > 0.02 * m.width * m.height);
  }
  select_handles(s, paw_handles(s, 0.25), SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.4, 0.0)}));
  settle(*v);
  save_window(*v, "compare_four.png");
  s.compare.show_metrics = true;
  settle(*v);
  REQUIRE(metrics_row(s, CoordKind::Harmonic));
  CHECK(metrics_row(s, CoordKind::Harmonic)->metrics.negative_share == 0.0);  // harmonic weights are never negative
  save_window(*v, "compare_metrics.png");
}

TEST_CASE("a deformation-time parameter re-poses the comparison views too", "[app][coords]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  settle(*v);
  set_compare_layout(s, CompareLayout::Two);
  s.compare.views[1].kind = CoordKind::Somigliana;
  s.compare.bind_requested = true;
  settle(*v);
  REQUIRE(v->frame());
  REQUIRE(view_is_bound(s, 1));
  select_handles(s, paw_handles(s, 0.25), SelectOp::Replace);
  REQUIRE(apply(s, ScaleSelection{1.8}));
  REQUIRE(v->frame());
  const Eigen::MatrixXd before = view_vertices(s, 1);
  set_coord_param(s, CoordParamId::Gamma, 4.0);  // bulging: no new binding, a new deformation
  REQUIRE(v->frame());
  const Eigen::MatrixXd after = view_vertices(s, 1);
  const auto b = cached_binding(s, CoordKind::Somigliana);
  REQUIRE(b);
  const Eigen::MatrixXd expected = b->deform(s.document.cage_pose);  // with the binding's new parameters
  const double diag = bbox_diagonal(s.document.character->V);
  CHECK((after - before).rowwise().norm().maxCoeff() > 1e-4 * diag);
  CHECK((after - expected).rowwise().norm().maxCoeff() < 1e-5 * diag);
}
