#include "app/cli/snapshot.h"

#include <charconv>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/output.h"
#include "app/state/commands.h"
#include "app/viewer/viewer.h"
#include "render/canvas.h"
#include "render/gl_context.h"

namespace cagelab::app {

bool parse_size(const std::string& text, int& width, int& height) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  int w = 0, h = 0;
  const char* b = text.data();
  auto r1 = std::from_chars(b, b + x, w);
  auto r2 = std::from_chars(b + x + 1, b + text.size(), h);
  if (r1.ec != std::errc() || r1.ptr != b + x || r2.ec != std::errc() || r2.ptr != b + text.size()) return false;
  if (w < 1 || h < 1 || w > 16384 || h > 16384) return false;
  width = w;
  height = h;
  return true;
}

bool parse_index_list(const std::string& text, std::vector<int>& out, std::string& error) {
  std::vector<int> v;
  size_t i = 0;
  while (i <= text.size()) {
    size_t j = text.find(',', i);
    if (j == std::string::npos) j = text.size();
    const std::string item = text.substr(i, j - i);
    int k = 0;
    auto r = std::from_chars(item.data(), item.data() + item.size(), k);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size() || k < 0) {
      error = "'" + item + "' is not a handle index (expected e.g. 3,7,12)";
      return false;
    }
    v.push_back(k);
    i = j + 1;
  }
  out = std::move(v);
  return true;
}

bool bind_document(AppState& s, const BindInput& in, CoordKind kind, const std::string& cage_name) {
  if (kind == CoordKind::None && in.weights.empty()) return true;
  auto binding = std::make_shared<Binding>();
  const Status b = bind_for_command(in, kind, *s.document.character, *s.document.cage, cage_name, *binding);
  if (!b) {
    fail(b);
    return false;
  }
  print_warnings(b);
  const CoordKind bound = binding->kind();
  replace_cached_binding(s, std::move(binding), in.weights.empty() ? std::string("computed") : in.weights);
  if (s.document.coords == bound)
    refresh_scene(s);
  else
    apply(s, SetCoords{bound});
  if (!s.scene.binding) {
    fail(Status::error("could not bind the character to the cage"));
    return false;
  }
  return true;
}

int run_snapshot(const SnapshotOptions& o) {
  auto fail = [](const std::string& m) {
    std::cerr << "cagelab snapshot: " << m << "\n";
    return 1;
  };
  if (o.output.empty()) return fail("give -o out.png");
  int width = 0, height = 0;
  if (!parse_size(o.size, width, height)) return fail("--size: '" + o.size + "' is not WxH (e.g. 1280x960)");
  CoordKind kind = CoordKind::MeanValue;
  const Status parsed = parse_coords_option(o.bind.coords, kind, true);
  if (!parsed) return fail(parsed.message);
  render::Shading shading = render::Shading::Smooth;
  if (o.shading == "none")
    shading = render::Shading::None;
  else if (o.shading == "flat")
    shading = render::Shading::Flat;
  else if (o.shading != "smooth")
    return fail("--shading: '" + o.shading + "' (expected none, flat or smooth)");

  // The document, through the same commands the viewer uses.
  AppState s;
  s.ui.auto_bind = false;
  s.document.coords = kind;
  auto character = std::make_shared<Mesh>();
  auto cage = std::make_shared<Mesh>();
  const Status st = read_scene_input(o.scene, *character, *cage);
  if (!st) return fail(st.message);
  if (!apply(s, ReplaceScene{character, o.scene.character_name(), cage, o.scene.cage_name()}))
    return fail("empty character or cage");
  if (!bind_document(s, o.bind, kind, o.scene.cage_name())) return 1;
  if (!o.pose.empty() && !load_pose(s, o.pose)) return 1;
  std::vector<int> handles;
  if (!o.show_weights.empty()) {
    std::string err;
    if (!parse_index_list(o.show_weights, handles, err)) return fail("--show-weights: " + err);
    for (int k : handles)
      if (k >= s.cage_vertex_count())
        return fail("--show-weights: handle " + std::to_string(k) + " out of range (the cage has " +
                    std::to_string(s.cage_vertex_count()) + " vertices)");
    if (kind == CoordKind::None) return fail("--show-weights needs coordinates (--coords " + coord_tokens() + ")");
    select_handles(s, handles, SelectOp::Replace);
  }
  s.ui.canvas_width = width;
  s.ui.canvas_height = height;

  render::Camera& cam = s.view.camera;
  cam.rotation = render::default_camera_rotation();
  const Eigen::MatrixXd& V = character_vertices(s);
  const BoundingBox character_box = bounding_box(V);
  const Eigen::RowVector3d &lo = character_box.min, &hi = character_box.max;
  cam.frame({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, double(width) / height);
  if (!o.camera.empty() && !load_camera(s, o.camera)) return 1;
  {
    const BoundingBox scene_box = bounding_box(V, s.document.cage_pose);
    const Eigen::RowVector3d c = scene_box.centre();
    cam.scene_centre = {c[0], c[1], c[2]};
    cam.scene_radius = 0.5 * scene_box.diagonal();
  }

  render::RenderOptions& r = s.view.render;
  r.shading = shading;
  r.wireframe = o.wireframe;
  r.draw_cage = !o.hide_cage;
  r.show_weights = !handles.empty();
  r.transparent_background = o.transparent;
  r.handle_radius = handle_radius(s);

  std::string error;
  auto context = render::OffscreenContext::create(error);
  if (!context) {
    std::cerr << "cagelab snapshot: " << error << "\n";
    return kExitNoDisplay;
  }
  render::Image img;
  try {
    render::Canvas canvas;
    canvas.set_character(V, s.document.character->F, s.scene.character_front);
    canvas.set_cage(s.document.cage_pose, s.document.cage->F, s.document.cage->Q);
    canvas.set_selection(s.ui.selected);
    if (r.show_weights) {
      const std::vector<float> field = weight_field(s);
      canvas.set_character_values(field);
      r.weight_scale = o.normalise ? 1.0f / weight_field_max(field) : 1.0f;
    }
    img = canvas.render_image(cam, r, width, height);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const Status w = render::write_png(o.output, img);
  if (!w) return fail(w.message);
  std::cout << o.output << ": " << width << "x" << height << "\n";
  return 0;
}

void add_snapshot_command(CLI::App& cli, CommandRunner& run) {
  auto snap = std::make_shared<SnapshotOptions>();
  CLI::App* s = cli.add_subcommand("snapshot", "Render a posed character to a PNG, offscreen");
  add_scene_options(s, snap->scene);
  s->add_option("--pose", snap->pose, "Posed cage (same vertex count as the cage)");
  BindOptionsSpec spec;
  spec.allow_none = true;
  add_bind_options(s, snap->bind, spec);
  s->add_option("--camera", snap->camera, "Camera file (JSON); default: frame the character");
  s->add_option("--show-weights", snap->show_weights, "Weight view of these handles' summed weights, e.g. 3,7,12");
  s->add_option("--size", snap->size, "Image size WxH (default 1280x960)");
  s->add_option("--shading", snap->shading, "none, flat or smooth (default)");
  s->add_flag("--transparent", snap->transparent, "Transparent background");
  s->add_flag("--wireframe", snap->wireframe, "Draw the character's edges");
  s->add_flag("--hide-cage", snap->hide_cage, "Leave the cage and its handles out");
  s->add_flag("--normalise", snap->normalise, "Scale the weight view to its maximum");
  s->add_option("-o,--output", snap->output, "Output PNG")->required();
  s->callback([&run, snap] { run = [snap] { return run_snapshot(*snap); }; });
}

}  // namespace cagelab::app
