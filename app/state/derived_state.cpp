// What is derived from the document and the binding cache: the active binding and the posed
// character, the cage check, the weight view's values, and the canvas framing.
#include <algorithm>

#include "app/state/commands.h"
#include "cagelab/binding.h"

namespace cagelab::app {

Scene::Scene() = default;
Scene::~Scene() = default;

void rebuild_pose(AppState& s) {
  Scene& sc = s.scene;
  sc.binding = s.document.coords == CoordKind::None ? nullptr : cached_binding(s, s.document.coords);
  const auto fits = [&](const std::shared_ptr<const Binding>& b) {
    return b && b->vertex_count() == s.document.character->vertex_count() &&
           b->cage_vertex_count() == s.cage_vertex_count();
  };
  if (!fits(sc.binding)) sc.binding.reset();
  // While the document's type is computed, the last type's posed character stands in (when it is
  // still a binding of this character and cage).
  const bool binding_now = s.ui.worker.busy() && std::find(s.ui.worker_kinds.begin(), s.ui.worker_kinds.end(),
                                                           s.document.coords) != s.ui.worker_kinds.end();
  const bool stand_in = !sc.binding && binding_now && sc.posed && fits(sc.posed_binding) &&
                        cached_binding(s, sc.posed_binding->kind()) == sc.posed_binding;
  if (sc.binding) {
    sc.posed = std::make_unique<PosedCharacter>(*sc.binding);
    sc.posed_binding = sc.binding;
    sc.posed->set_pose(s.document.cage_pose);
  } else if (stand_in) {
    sc.posed->set_pose(s.document.cage_pose);
  } else {
    sc.posed.reset();
    sc.posed_binding.reset();
  }
  ++s.revisions.character_pose;
  ++s.revisions.weight_field;
}

void refresh_scene(AppState& s) {
  Scene& sc = s.scene;
  if (s.has_cage()) {
    sc.cage_report = check_cage(*s.document.cage);
    sc.cage_diagonal = bbox_diagonal(s.document.cage->V);
    if (s.document.cage_pose.rows() != s.cage_vertex_count()) s.document.cage_pose = s.document.cage->V;
  } else {
    sc.cage_report = CageReport{};
    sc.cage_diagonal = 0.0;
  }
  if (sc.character_front_of.lock() != s.document.character) {
    sc.character_front = s.has_character()
                             ? render::character_front_face(s.document.character->V, s.document.character->F)
                             : render::FrontFace::None;
    sc.character_front_of = s.document.character;
  }
  sc.vertices_outside = -1;
  fit_selection(s);
  ++s.revisions.character_mesh;
  ++s.revisions.cage_mesh;
  ++s.revisions.cage_pose;
  ++s.revisions.selection;
  if (s.has_character())
    rebuild_pose(s);
  else {
    sc.binding.reset();
    sc.posed.reset();
    ++s.revisions.character_pose;
    ++s.revisions.weight_field;
  }
}

const Eigen::MatrixXd& character_vertices(const AppState& s) {
  static const Eigen::MatrixXd empty;
  if (s.scene.posed) return s.scene.posed->vertices();
  if (s.document.character) return s.document.character->V;
  return empty;
}

std::vector<float> weight_field(const AppState& s) {
  std::vector<float> out;
  if (!s.scene.binding) return out;
  const Eigen::MatrixXd& W = s.scene.binding->W();
  out.assign(static_cast<size_t>(W.rows()), 0.0f);
  for (int k : selected_handles(s)) {
    if (k >= W.cols()) continue;
    const double* col = W.col(k).data();
    for (long i = 0; i < W.rows(); ++i) out[static_cast<size_t>(i)] += static_cast<float>(col[i]);
  }
  return out;
}

double probe_weight(const AppState& s, int vertex) {
  if (!s.scene.binding || vertex < 0 || vertex >= s.scene.binding->vertex_count()) return 0.0;
  const Eigen::MatrixXd& W = s.scene.binding->W();
  double sum = 0.0;
  for (int k : selected_handles(s))
    if (k < W.cols()) sum += W(vertex, k);
  return sum;
}

CoordKind bound_kind(const AppState& s) { return s.scene.binding ? s.scene.binding->kind() : CoordKind::None; }

float weight_field_max(const std::vector<float>& field) {
  float m = 1e-6f;
  for (float v : field) m = std::max(m, v);
  return m;
}

void update_cage_check(AppState& s) {
  if (s.scene.vertices_outside >= 0 || !s.has_character() || !s.has_cage()) return;
  s.scene.vertices_outside = count_outside(s.document.character->V, *s.document.cage);
}

void frame_all(AppState& s) {
  BoundingBox box = bounding_box(character_vertices(s));
  if (s.has_cage() && s.view.render.draw_cage) box.extend(s.document.cage_pose);
  if (box.empty()) return;
  const Eigen::RowVector3d &lo = box.min, &hi = box.max;
  const double aspect = double(s.ui.canvas_width) / std::max(s.ui.canvas_height, 1);
  s.view.camera.frame({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, aspect);
}

double handle_radius(const AppState& s) { return s.view.handle_size_percent / 100.0 * s.scene.cage_diagonal; }

}  // namespace cagelab::app
