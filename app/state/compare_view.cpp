#include "app/state/compare_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "app/state/app_state.h"
#include "app/state/commands.h"
#include "cagelab/binding.h"

namespace cagelab::app {

ComparePose::ComparePose() = default;
ComparePose::~ComparePose() = default;
ComparePose::ComparePose(ComparePose&&) noexcept = default;
ComparePose& ComparePose::operator=(ComparePose&&) noexcept = default;

CompareState::CompareState() {
  views[0].kind = CoordKind::MeanValue;
  views[1].kind = CoordKind::Green;
  views[2].kind = CoordKind::Harmonic;
  views[3].kind = CoordKind::Green;
}
CompareState::~CompareState() = default;

const char* compare_layout_label(CompareLayout l) {
  switch (l) {
    case CompareLayout::Two:
      return "Two side by side";
    case CompareLayout::Four:
      return "Four";
    default:
      return "Single";
  }
}

const char* compare_mode_label(CompareMode m) {
  switch (m) {
    case CompareMode::Weights:
      return "Handle weights";
    case CompareMode::SecondCage:
      return "Second cage";
    default:
      return "Coordinate types";
  }
}

int view_count(CompareLayout l) { return l == CompareLayout::Four ? 4 : l == CompareLayout::Two ? 2 : 1; }

namespace {

const Eigen::MatrixXd& empty_matrix() {
  static const Eigen::MatrixXd empty(0, 3);
  return empty;
}

const ComparePose* find_pose(const AppState& s, const std::shared_ptr<const Mesh>& cage, CoordKind kind) {
  for (const ComparePose& p : s.compare.poses)
    if (p.character == s.document.character && p.cage == cage && p.kind == kind && p.posed) return &p;
  return nullptr;
}

bool is_document_binding(const AppState& s, const std::shared_ptr<const Mesh>& cage, CoordKind kind) {
  return cage == s.document.cage && kind == s.document.coords && s.scene.binding && s.scene.posed;
}

/// The character posed by (cage, kind) for the cage's current pose: the document's own posed character
/// when that is the pair, otherwise a comparison pose; null until the binding exists.
const Eigen::MatrixXd* posed_vertices(const AppState& s, const std::shared_ptr<const Mesh>& cage, CoordKind kind,
                                      std::uint64_t* revision) {
  if (is_document_binding(s, cage, kind)) {
    if (revision) *revision = s.revisions.character_pose;
    return &character_vertices(s);
  }
  const ComparePose* p = find_pose(s, cage, kind);
  if (!p) return nullptr;
  if (revision) *revision = p->revision;
  return &p->posed->vertices();
}

/// Moves a posed character to `pose`: only the handles that changed while few did (a drag).
bool follow_pose(PosedCharacter& posed, const Eigen::MatrixXd& pose) {
  const Eigen::MatrixXd& now = posed.cage();
  if (now.rows() != pose.rows() || now.cols() != pose.cols()) return false;
  std::vector<int> moved;
  for (Eigen::Index i = 0; i < pose.rows(); ++i)
    if (now.row(i) != pose.row(i)) moved.push_back(static_cast<int>(i));
  if (moved.empty()) return false;
  if (moved.size() * 4 < static_cast<size_t>(pose.rows()))
    posed.move_handles(moved, pose);
  else
    posed.set_pose(pose);
  return true;
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  return a * 0x9E3779B97F4A7C15ull ^ (b + 0x7F4A7C15ull + (a << 6));
}

void collect_metrics(AppState& s) {
  for (MetricsEntry& e : s.compare.metrics) {
    if (e.ready || !e.pending.valid()) continue;
    if (e.pending.wait_for(std::chrono::seconds(0)) != std::future_status::ready) continue;
    e.row = e.pending.get();
    e.ready = true;
  }
}

double cached_seconds(const AppState& s, const std::shared_ptr<const Binding>& b) {
  for (const CachedBinding& c : s.bindings)
    if (c.binding == b) return c.seconds;
  return 0.0;
}

void update_metrics(AppState& s) {
  CompareState& c = s.compare;
  collect_metrics(s);
  // Forget rows of other scenes once they are done (a pending one finishes first: its future blocks).
  c.metrics.erase(std::remove_if(c.metrics.begin(), c.metrics.end(),
                                 [&](const MetricsEntry& e) {
                                   return e.ready && (e.character != s.document.character || e.cage != s.document.cage);
                                 }),
                  c.metrics.end());
  if (!c.show_metrics || !s.has_character() || !s.has_cage()) return;
  for (CoordKind kind : compare_kinds()) {
    const std::shared_ptr<const Binding> b = cached_binding(s, kind);
    if (!b) continue;
    const bool known =
        std::any_of(c.metrics.begin(), c.metrics.end(), [&](const MetricsEntry& e) { return e.binding == b; });
    if (!known) {
      MetricsEntry e;
      e.binding = b;
      e.character = s.document.character;
      e.cage = s.document.cage;
      const double seconds = cached_seconds(s, b);
      // Dirichlet energies and the falloff take a few hundred ms on the default character: off the UI thread.
      e.pending = std::async(std::launch::async, [character = e.character, cage = e.cage, b, seconds] {
        return compute_metrics_row(*character, *cage, *b, seconds);
      });
      c.metrics.push_back(std::move(e));
    }
  }
}

/// The current pose's differences against the document's coordinates, from the posed characters kept.
void update_pose_differences(AppState& s) {
  CompareState& c = s.compare;
  c.pose_differences.clear();
  if (!c.show_metrics || !s.has_character() || !s.has_cage()) return;
  const Eigen::MatrixXd* ref = posed_vertices(s, s.document.cage, s.document.coords, nullptr);
  if (!ref) return;
  const double diag = bbox_diagonal(s.document.character->V);
  for (CoordKind kind : compare_kinds()) {
    const Eigen::MatrixXd* V = posed_vertices(s, s.document.cage, kind, nullptr);
    if (V) c.pose_differences.push_back({kind, deformation_difference(*V, *ref, diag)});
  }
}

void update_difference(AppState& s) {
  CompareState& c = s.compare;
  std::uint64_t ra = 0, rb = 0;
  const Eigen::MatrixXd* A =
      c.show_difference && comparing(s) ? posed_vertices(s, s.document.cage, c.difference_a, &ra) : nullptr;
  const Eigen::MatrixXd* B =
      c.show_difference && comparing(s) ? posed_vertices(s, s.document.cage, c.difference_b, &rb) : nullptr;
  if (!A || !B || A->rows() != B->rows() || A->rows() == 0) {
    if (c.has_difference) ++c.difference_revision;
    c.has_difference = false;
    c.difference.clear();
    return;
  }
  if (c.has_difference && c.difference_inputs[0] == ra && c.difference_inputs[1] == rb &&
      c.difference_inputs_range == c.difference_range)
    return;
  const double diag = bbox_diagonal(s.document.character->V);
  const Eigen::VectorXd d = (*A - *B).rowwise().norm();
  const double to_map = 1.0 / (std::max(diag, 1e-300) * std::max(c.difference_range, 1e-12));
  c.difference.resize(static_cast<size_t>(d.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) c.difference[static_cast<size_t>(i)] = static_cast<float>(d[i] * to_map);
  c.difference_stats = deformation_difference(*A, *B, diag);
  c.has_difference = true;
  c.difference_inputs[0] = ra;
  c.difference_inputs[1] = rb;
  c.difference_inputs_range = c.difference_range;
  ++c.difference_revision;
}

struct Need {
  std::shared_ptr<const Mesh> cage;
  CoordKind kind;
};

}  // namespace

bool comparing(const AppState& s) { return view_count(s.compare.layout) > 1; }

void set_compare_layout(AppState& s, CompareLayout layout) {
  s.compare.layout = layout;
  s.compare.active_view = std::min(s.compare.active_view, view_count(layout) - 1);
  if (comparing(s)) request_compare_bindings(s);
}

void set_compare_mode(AppState& s, CompareMode mode) {
  const CompareMode before = s.compare.mode;
  s.compare.mode = mode;
  if (mode == CompareMode::Weights)
    s.view.render.show_weights = true;
  else if (before == CompareMode::Weights)
    s.view.render.show_weights = false;
  request_compare_bindings(s);
}

void set_link_cameras(AppState& s, bool linked) {
  CompareState& c = s.compare;
  if (c.link_cameras && !linked)
    for (CompareViewSlot& v : c.views) v.camera = s.view.camera;
  c.link_cameras = linked;
}

void layout_compare_views(AppState& s, int x, int y, int width, int height, double mx, double my) {
  CompareState& c = s.compare;
  c.canvas_x = x;
  c.canvas_y = y;
  c.canvas_width = width;
  c.canvas_height = height;
  const int n = view_count(c.layout);
  const int cols = n == 1 ? 1 : 2, rows = n == 4 ? 2 : 1;
  const int gap = n == 1 ? 0 : std::max(1, static_cast<int>(std::lround(2.0 * s.ui.pixel_scale)));
  // Every view the same size, so that linked cameras project the same scene to the same pixels.
  const int w = std::max(1, (width - gap * (cols - 1)) / cols), h = std::max(1, (height - gap * (rows - 1)) / rows);
  for (int k = 0; k < n; ++k) {
    const int col = k % cols, row = k / cols;
    CompareViewSlot& v = c.views[static_cast<size_t>(k)];
    v.x = x + col * (w + gap);
    v.y = y + row * (h + gap);
    v.width = w;
    v.height = h;
  }
  // The camera bounds follow the scene in every view (update_scene_bounds sets the linked camera's).
  for (CompareViewSlot& v : c.views) {
    v.camera.scene_centre = s.view.camera.scene_centre;
    v.camera.scene_radius = s.view.camera.scene_radius;
  }
  if (!s.ui.drag.active && !c.second_drag) {
    for (int k = 0; k < n; ++k) {
      const CompareViewSlot& v = c.views[static_cast<size_t>(k)];
      if (mx >= v.x && mx < v.x + v.width && my >= v.y && my < v.y + v.height) c.active_view = k;
    }
  }
  c.active_view = std::clamp(c.active_view, 0, n - 1);
  const CompareViewSlot& a = c.views[static_cast<size_t>(c.active_view)];
  s.ui.canvas_x = a.x;
  s.ui.canvas_y = a.y;
  s.ui.canvas_width = a.width;
  s.ui.canvas_height = a.height;
}

CoordKind view_kind(const AppState& s, int k) {
  return k == 0 ? s.document.coords : s.compare.views[static_cast<size_t>(k)].kind;
}

const render::Camera& view_camera(const AppState& s, int k) {
  return k == 0 || s.compare.link_cameras ? s.view.camera : s.compare.views[static_cast<size_t>(k)].camera;
}

bool view_uses_second_cage(const AppState& s, int k) {
  return k > 0 && s.compare.mode == CompareMode::SecondCage && s.compare.second.mesh != nullptr;
}

std::shared_ptr<const Mesh> view_cage(const AppState& s, int k) {
  return view_uses_second_cage(s, k) ? s.compare.second.mesh : s.document.cage;
}

const Eigen::MatrixXd& view_cage_pose(const AppState& s, int k) {
  return view_uses_second_cage(s, k) ? s.compare.second.pose : s.document.cage_pose;
}

const std::vector<std::uint8_t>& view_selection(const AppState& s, int k) {
  return view_uses_second_cage(s, k) ? s.compare.second.selected : s.ui.selected;
}

const Eigen::MatrixXd& view_vertices(const AppState& s, int k, std::uint64_t* revision) {
  if (revision) *revision = 0;
  if (!s.has_character()) return empty_matrix();
  if (k == 0) {
    if (revision) *revision = s.revisions.character_pose;
    return character_vertices(s);
  }
  if (const Eigen::MatrixXd* V = posed_vertices(s, view_cage(s, k), view_kind(s, k), revision)) return *V;
  return s.document.character->V;
}

bool view_is_bound(const AppState& s, int k) {
  if (k == 0) return s.scene.binding != nullptr;
  return s.has_character() && posed_vertices(s, view_cage(s, k), view_kind(s, k), nullptr) != nullptr;
}

int difference_view(const AppState& s) {
  return s.compare.show_difference && comparing(s) ? view_count(s.compare.layout) - 1 : -1;
}

std::vector<float> view_values(const AppState& s, int k) {
  if (k == difference_view(s)) return s.compare.has_difference ? s.compare.difference : std::vector<float>();
  if (!s.view.render.show_weights || !s.has_character()) return {};
  if (k == 0) return weight_field(s);
  const std::shared_ptr<const Binding> b = cached_binding(s, view_kind(s, k), view_cage(s, k));
  if (!b) return {};
  const Eigen::MatrixXd& W = b->W();
  const std::vector<std::uint8_t>& sel = view_selection(s, k);
  std::vector<float> out(static_cast<size_t>(W.rows()), 0.0f);
  for (size_t j = 0; j < sel.size() && j < static_cast<size_t>(W.cols()); ++j) {
    if (!sel[j]) continue;
    const double* col = W.col(static_cast<Eigen::Index>(j)).data();
    for (Eigen::Index i = 0; i < W.rows(); ++i) out[static_cast<size_t>(i)] += static_cast<float>(col[i]);
  }
  return out;
}

std::uint64_t view_values_key(const AppState& s, int k) {
  if (k == difference_view(s)) return mix(1, s.compare.difference_revision);
  if (!s.view.render.show_weights || !s.has_character()) return 0;
  const std::shared_ptr<const Binding> b =
      k == 0 ? s.scene.binding : cached_binding(s, view_kind(s, k), view_cage(s, k));
  if (!b) return 0;
  const std::uint64_t sel = view_uses_second_cage(s, k) ? s.compare.second.revision : s.revisions.selection;
  return mix(mix(2, reinterpret_cast<std::uintptr_t>(b.get())), mix(sel, s.revisions.weight_field));
}

bool load_second_cage(AppState& s, const std::string& path) {
  const std::shared_ptr<const Mesh> m = read_mesh_file(s, path);
  if (!m) return false;
  if (m->empty()) {
    report_error(s, path + ": the mesh is empty");
    return false;
  }
  SecondCage& c = s.compare.second;
  c.mesh = m;
  c.path = path;
  c.pose = m->V;
  c.selected.assign(static_cast<size_t>(m->vertex_count()), 0);
  c.undo_poses.clear();
  c.redo_poses.clear();
  ++c.revision;
  s.compare.mode = CompareMode::SecondCage;
  if (!comparing(s)) s.compare.layout = CompareLayout::Two;
  request_compare_bindings(s);
  report(s, MessageLevel::Info, "second cage " + path + ": " + std::to_string(m->vertex_count()) + " vertices");
  return true;
}

void reset_second_pose(AppState& s) {
  SecondCage& c = s.compare.second;
  if (!c.mesh || c.pose == c.mesh->V) return;
  push_second_undo(s);
  c.pose = c.mesh->V;
  ++c.revision;
}

void push_second_undo(AppState& s) {
  SecondCage& c = s.compare.second;
  if (!c.mesh) return;
  c.undo_poses.push_back(c.pose);
  if (c.undo_poses.size() > SecondCage::kUndoDepth) c.undo_poses.erase(c.undo_poses.begin());
  c.redo_poses.clear();
}

namespace {

/// Moves the newest pose of `from` into the second cage, its current pose onto `to`.
bool step_second_pose(SecondCage& c, std::vector<Eigen::MatrixXd>& from, std::vector<Eigen::MatrixXd>& to) {
  // A click that moved nothing left an equal pose behind: skip those.
  while (!from.empty() && from.back() == c.pose) from.pop_back();
  if (!c.mesh || from.empty()) return false;
  to.push_back(std::move(c.pose));
  c.pose = std::move(from.back());
  from.pop_back();
  ++c.revision;
  return true;
}

}  // namespace

bool undo_second_pose(AppState& s) {
  SecondCage& c = s.compare.second;
  return step_second_pose(c, c.undo_poses, c.redo_poses);
}

bool redo_second_pose(AppState& s) {
  SecondCage& c = s.compare.second;
  return step_second_pose(c, c.redo_poses, c.undo_poses);
}

void translate_second_selection(AppState& s, const Eigen::RowVector3d& d) {
  SecondCage& c = s.compare.second;
  for (size_t i = 0; i < c.selected.size() && i < static_cast<size_t>(c.pose.rows()); ++i)
    if (c.selected[i]) c.pose.row(static_cast<Eigen::Index>(i)) += d;
  ++c.revision;
}

bool transform_second_selection(AppState& s, const Eigen::Matrix3d& M) {
  SecondCage& c = s.compare.second;
  std::vector<Eigen::Index> rows;
  for (size_t i = 0; i < c.selected.size() && i < static_cast<size_t>(c.pose.rows()); ++i)
    if (c.selected[i]) rows.push_back(static_cast<Eigen::Index>(i));
  if (rows.empty() || !M.allFinite()) return false;
  const Eigen::MatrixXd P = transform_about_centroid(c.pose(rows, Eigen::all), M);
  if (!P.allFinite()) return false;
  c.pose(rows, Eigen::all) = P;
  ++c.revision;
  return true;
}

void request_compare_bindings(AppState& s, bool all_types) {
  if (all_types && s.has_character() && s.has_cage()) start_compute_weights(s, compare_kinds());
  s.compare.bind_requested = true;
}

void update_compare(AppState& s) {
  CompareState& c = s.compare;
  update_metrics(s);
  if (!s.has_character()) {
    c.poses.clear();
    update_difference(s);
    update_pose_differences(s);
    return;
  }
  // What the views, the heat map and the Metrics window need posed.
  std::vector<Need> needs;
  auto need = [&](const std::shared_ptr<const Mesh>& cage, CoordKind kind) {
    if (!cage || kind == CoordKind::None || is_document_binding(s, cage, kind)) return;
    for (const Need& n : needs)
      if (n.cage == cage && n.kind == kind) return;
    needs.push_back({cage, kind});
  };
  if (comparing(s))
    for (int k = 1; k < view_count(c.layout); ++k) need(view_cage(s, k), view_kind(s, k));
  if (difference_view(s) >= 0) {
    need(s.document.cage, c.difference_a);
    need(s.document.cage, c.difference_b);
  }
  if (c.show_metrics)
    for (CoordKind kind : compare_kinds())
      if (cached_binding(s, kind)) need(s.document.cage, kind);

  for (ComparePose& p : c.poses) p.used = false;
  std::vector<CoordKind> missing_first, missing_second;
  for (const Need& n : needs) {
    const Eigen::MatrixXd& pose = n.cage == s.document.cage ? s.document.cage_pose : c.second.pose;
    auto it = std::find_if(c.poses.begin(), c.poses.end(), [&](const ComparePose& p) {
      return p.character == s.document.character && p.cage == n.cage && p.kind == n.kind;
    });
    if (it == c.poses.end()) {
      std::shared_ptr<const Binding> b = cached_binding(s, n.kind, n.cage);
      if (!b) {
        (n.cage == s.document.cage ? missing_first : missing_second).push_back(n.kind);
        continue;
      }
      ComparePose p;
      p.character = s.document.character;
      p.cage = n.cage;
      p.kind = n.kind;
      p.binding = b;
      p.posed = std::make_unique<PosedCharacter>(*b);
      p.posed->set_pose(pose);
      p.revision = ++c.next_revision;
      c.poses.push_back(std::move(p));
      it = c.poses.end() - 1;
    } else if (follow_pose(*it->posed, pose)) {
      it->revision = ++c.next_revision;
    }
    it->used = true;
  }
  c.poses.erase(std::remove_if(c.poses.begin(), c.poses.end(), [](const ComparePose& p) { return !p.used; }),
                c.poses.end());

  // Bind what is missing, one job at a time: the document's cage first, then the second cage.
  if (c.bind_requested && !s.ui.worker.busy()) {
    if (!missing_first.empty()) {
      start_compute_weights(s, missing_first);
      c.bind_requested = !missing_second.empty();
    } else if (!missing_second.empty()) {
      BindJob job;
      job.character = s.document.character;
      job.cage = c.second.mesh;
      job.kinds = missing_second;
      if (s.ui.worker.start(std::move(job))) s.ui.worker_kinds = missing_second;
      c.bind_requested = false;
    } else {
      c.bind_requested = false;
    }
  }
  update_difference(s);
  update_pose_differences(s);
}

MetricsRow compute_metrics_row(const Mesh& character, const Mesh& cage, const Binding& binding, double bind_seconds) {
  MetricsRow r;
  r.kind = binding.kind();
  r.bind_seconds = bind_seconds;
  r.weight_bytes =
      static_cast<long long>(binding.W().size() + binding.Psi().size()) * static_cast<long long>(sizeof(double));
  r.metrics = weight_metrics(character.V, character.F, cage.V, Eigen::MatrixXd(binding.weight_fields()));
  r.rest_error = rest_error(character.V, binding.deform(cage.V));
  return r;
}

const MetricsRow* metrics_row(const AppState& s, CoordKind kind) {
  const std::shared_ptr<const Binding> b = cached_binding(s, kind);
  if (!b) return nullptr;
  for (const MetricsEntry& e : s.compare.metrics)
    if (e.binding == b && e.ready) return &e.row;
  return nullptr;
}

bool metrics_pending(const AppState& s) {
  return std::any_of(s.compare.metrics.begin(), s.compare.metrics.end(),
                     [](const MetricsEntry& e) { return !e.ready; });
}

void wait_for_metrics(AppState& s) {
  for (MetricsEntry& e : s.compare.metrics)
    if (!e.ready && e.pending.valid()) e.pending.wait();
  collect_metrics(s);
}

std::string canvas_hint(const AppState& s, Mode effective) {
  if (!comparing(s) || !view_uses_second_cage(s, s.compare.active_view)) return mode_hint(s, effective);
  return "Second cage: click a handle (Shift: add to the selection) and drag it; Shift / Alt + drag selects / "
         "deselects in a rectangle; Ctrl+drag rotates the selection, Ctrl+wheel scales it; elsewhere the camera   |   "
         "Ctrl+Z / Ctrl+Shift+Z undo / redo its pose, P snapshot";
}

}  // namespace cagelab::app
