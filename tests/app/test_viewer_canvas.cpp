// Offscreen rendering of the default scene: pixels where the character, the background and the
// weight view should be. Skips (with a message) when no OpenGL 3.3 context can be created.
#include <filesystem>

#include "app/viewer/picking.h"
#include "cagelab/cage_check.h"
#include "app_test_util.h"
#include "render/canvas.h"
#include "render/gl_context.h"

using namespace cagelab;
using namespace cagelab::app;
using cagelab_test::default_scene;
using cagelab_test::open_default_scene;

namespace {

struct Rgb {
  int r, g, b, a;
};
Rgb at(const render::Image& img, int x, int y) {
  const std::uint8_t* p = img.pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}
bool near_colour(Rgb c, const std::array<float, 3>& want, int tolerance) {
  return std::abs(c.r - int(want[0] * 255 + 0.5f)) <= tolerance &&
         std::abs(c.g - int(want[1] * 255 + 0.5f)) <= tolerance &&
         std::abs(c.b - int(want[2] * 255 + 0.5f)) <= tolerance;
}

/// Renders the state's scene like the viewer does.
render::Image render_state(render::Canvas& canvas, AppState& s, bool values) {
  canvas.set_character(character_vertices(s), s.document.character->F, s.scene.character_front);
  canvas.set_cage(s.document.cage_pose, s.document.cage->F);
  canvas.set_selection(s.ui.selected);
  if (values) canvas.set_character_values(weight_field(s));
  render::RenderOptions o = s.view.render;
  o.handle_radius = handle_radius(s);
  return canvas.render_image(s.view.camera, o, s.ui.canvas_width, s.ui.canvas_height);
}

}  // namespace

TEST_CASE("the default scene renders the character in the middle and background in the corners", "[app]") {
  CAGELAB_REQUIRE_GL(context);
  INFO(render::OffscreenContext::describe_current());
  AppState s;
  open_default_scene(s);
  s.view.camera.rotation = glm::dquat(1, 0, 0, 0);  // straight from the front
  frame_all(s);
  render::Canvas canvas;
  const render::Image img = render_state(canvas, s, false);
  REQUIRE(img.width == 800);
  REQUIRE(img.height == 600);
  const auto& bg = s.view.render.background;
  for (auto [x, y] : {std::pair{2, 2}, {797, 2}, {2, 597}, {797, 597}}) CHECK(near_colour(at(img, x, y), bg, 2));
  // The belly is in the middle of a front view: lit character colour, not background.
  const Rgb mid = at(img, 400, 330);
  CHECK_FALSE(near_colour(mid, bg, 20));
  CHECK(mid.r > mid.b);  // the clay colour is warm
  CHECK(mid.a == 255);
  // A cage handle is drawn as a blue sphere where it projects.
  const int k = 0;
  const Eigen::Vector3d q = project_to_canvas(s, s.document.cage_pose.row(k));
  const Rgb h = at(img, int(q.x()), int(q.y()));
  CHECK(h.b > h.r + 40);

  // PNG written and read back bit for bit.
  const std::string dir = cagelab_test::temp_folder("canvas");
  REQUIRE(render::write_png(dir + "/front.png", img).ok);
  render::Image back;
  REQUIRE(render::read_png(dir + "/front.png", back).ok);
  CHECK(back.width == img.width);
  CHECK(back.rgba == img.rgba);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the weight view is red near the selected handles and blue far from them", "[app][coords]") {
  CAGELAB_REQUIRE_GL(context);
  AppState s;
  open_default_scene(s);
  s.view.camera.rotation = glm::dquat(1, 0, 0, 0);
  frame_all(s);
  // The handles around the end of the +x arm (the paw): their weights sum to nearly 1 there.
  const Eigen::MatrixXd& C = s.document.cage_pose;
  const double xmax = C.col(0).maxCoeff();
  std::vector<int> paw;
  for (long i = 0; i < C.rows(); ++i)
    if (C(i, 0) > xmax - 0.12 * (xmax - C.col(0).minCoeff())) paw.push_back(static_cast<int>(i));
  REQUIRE(paw.size() >= 3);
  select_handles(s, paw, SelectOp::Replace);
  s.view.render.show_weights = true;
  s.view.render.draw_cage = false;
  render::Canvas canvas;
  const render::Image img = render_state(canvas, s, true);

  // The character vertex with the largest x (paw tip) and the one with the smallest (other paw).
  const Eigen::MatrixXd& V = character_vertices(s);
  Eigen::Index near_i = 0, far_i = 0;
  V.col(0).maxCoeff(&near_i);
  V.col(0).minCoeff(&far_i);
  // Sample a little inwards of the extreme vertices so the pixel is on the surface.
  auto sample = [&](Eigen::Index i, double towards_centre) {
    Eigen::RowVector3d p = V.row(i);
    p[0] += towards_centre;
    const Eigen::Vector3d q = project_to_canvas(s, p);
    return at(img, int(q.x()), int(q.y()));
  };
  const double w = V.col(0).maxCoeff() - V.col(0).minCoeff();
  const Rgb hot = sample(near_i, -0.02 * w);
  const Rgb cold = sample(far_i, 0.02 * w);
  INFO("near " << hot.r << "," << hot.g << "," << hot.b << "  far " << cold.r << "," << cold.g << "," << cold.b);
  CHECK(hot.r > hot.b + 60);
  CHECK(hot.r > hot.g);
  CHECK(cold.b > cold.r + 60);

  // Transparent background: alpha 0 where nothing is drawn, opaque on the character.
  render::RenderOptions o = s.view.render;
  o.transparent_background = true;
  const render::Image t = canvas.render_image(s.view.camera, o, 200, 150);
  CHECK(at(t, 1, 1).a == 0);
  CHECK(at(t, 100, 80).a == 255);
}

TEST_CASE("the wireframe follows the deformed mesh", "[app][deform]") {
  CAGELAB_REQUIRE_GL(context);
  AppState s;
  open_default_scene(s);
  s.view.camera.rotation = glm::dquat(1, 0, 0, 0);
  frame_all(s);
  s.view.render.draw_cage = false;
  s.view.render.wireframe = true;
  render::Canvas canvas;
  const render::Image rest = render_state(canvas, s, false);
  // Lift the paw handles a lot: the arm's pixels move.
  const Eigen::MatrixXd& C = s.document.cage_pose;
  const double xmax = C.col(0).maxCoeff();
  std::vector<int> paw;
  for (long i = 0; i < C.rows(); ++i)
    if (C(i, 0) > xmax - 0.25 * (xmax - C.col(0).minCoeff())) paw.push_back(static_cast<int>(i));
  select_handles(s, paw, SelectOp::Replace);
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.5, 0.0)}));
  canvas.update_character(character_vertices(s));
  canvas.update_cage(s.document.cage_pose);
  render::RenderOptions o = s.view.render;
  o.handle_radius = handle_radius(s);
  const render::Image posed = canvas.render_image(s.view.camera, o, s.ui.canvas_width, s.ui.canvas_height);
  // Where the lifted paw tip now projects there is character (surface or its edges), not background.
  Eigen::Index tip = 0;
  character_vertices(s).col(0).maxCoeff(&tip);
  Eigen::RowVector3d p = character_vertices(s).row(tip);
  p[0] -= 0.03;
  const Eigen::Vector3d q = project_to_canvas(s, p);
  CHECK_FALSE(near_colour(at(posed, int(q.x()), int(q.y())), s.view.render.background, 10));
  CHECK(near_colour(at(rest, int(q.x()), int(q.y())), s.view.render.background, 10));
  // Dark edge pixels appear on the character with the wireframe on.
  long dark = 0;
  for (int y = 200; y < 400; ++y)
    for (int x = 300; x < 500; ++x) {
      const Rgb c = at(posed, x, y);
      if (c.r < 60 && c.g < 60 && c.b < 60) ++dark;
    }
  CHECK(dark > 100);
}

TEST_CASE("back faces are culled only where that cannot change the picture", "[app]") {
  CAGELAB_REQUIRE_GL(context);
  AppState s;
  open_default_scene(s);
  s.view.camera.rotation = glm::dquat(std::cos(0.3), 0.0, std::sin(0.3), 0.0);
  frame_all(s);
  s.view.render.draw_cage = false;
  const auto count_differences = [](const render::Image& a, const render::Image& b) {
    long n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4)
      if (a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2]) ++n;
    return n;
  };
  const auto character_pixels = [&](const render::Image& img) {
    long n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (!near_colour(at(img, x, y), s.view.render.background, 3)) ++n;
    return n;
  };
  render::Canvas canvas;
  s.view.render.cull_back_faces = false;
  const render::Image two_sided = render_state(canvas, s, false);
  REQUIRE(canvas.character_cullable());  // the bundled character is closed and outward
  s.view.render.cull_back_faces = true;
  const render::Image culled = render_state(canvas, s, false);
  REQUIRE(character_pixels(culled) > 20000);
  // Seen from outside, the culled back faces were all hidden.
  CHECK(count_differences(two_sided, culled) <= character_pixels(culled) / 1000);

  // The same character with every face turned inward: the other winding is culled instead.
  Mesh inward = *s.document.character;
  flip_orientation(inward);
  canvas.set_character(character_vertices(s), inward.F, render::character_front_face(inward.V, inward.F));
  REQUIRE(canvas.character_cullable());
  render::RenderOptions o = s.view.render;
  const render::Image inward_culled = canvas.render_image(s.view.camera, o, s.ui.canvas_width, s.ui.canvas_height);
  CHECK(count_differences(two_sided, inward_culled) <= character_pixels(culled) / 1000);

  // An open character (the faces facing the camera removed) is drawn two-sided: its inside shows.
  const Eigen::MatrixXd V = character_vertices(s);
  const Eigen::MatrixXi& F = s.document.character->F;
  const glm::dvec3 e = s.view.camera.eye();
  const Eigen::Vector3d eye(e.x, e.y, e.z);
  std::vector<int> keep;
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    if ((b - a).cross(c - a).dot(eye - a) <= 0) keep.push_back(f);  // back faces only
  }
  REQUIRE(keep.size() > 100);
  Eigen::MatrixXi open(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) open.row(static_cast<Eigen::Index>(i)) = F.row(keep[i]);
  canvas.set_character(V, open, render::character_front_face(V, open));
  CHECK_FALSE(canvas.character_cullable());
  const render::Image open_img = canvas.render_image(s.view.camera, o, s.ui.canvas_width, s.ui.canvas_height);
  CHECK(character_pixels(open_img) > character_pixels(culled) / 2);
}
