#include "app/state/commands.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/state/fbx_importer_state.h"
#include "app/io/scene_import.h"
#include "app/state/session.h"
#include "cagelab/binding.h"
#include "cagelab/coords/harmonic.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/weights_io.h"

namespace cagelab::app {

namespace {

constexpr size_t kMaxUndo = 256;
constexpr size_t kMaxCachedBindings = 6;

/// What an executed command changed, so the derived state is updated no more than needed.
struct Change {
  bool character = false;  ///< a different character mesh
  bool cage = false;       ///< a different cage mesh (topology may differ)
  bool rest_cage_moved = false;  ///< the rest cage's positions changed (cage editing), same topology
  bool coords = false;
  bool pose_all = false;
  bool animation = false;  ///< the keyframe track
  std::vector<int> moved;  ///< handles whose pose changed
};

bool pose_editable(const AppState& s) {
  return s.has_cage() && !s.ui.cage_locked && s.document.cage_pose.rows() == s.document.cage->vertex_count();
}

/// Applies new positions to `handles` of the pose. With coordinates None the rest cage follows
/// (cage editing).
void move_pose(AppState& s, const std::vector<int>& handles, const Eigen::MatrixXd& P, Change& ch) {
  Document& d = s.document;
  if (d.coords == CoordKind::None) {
    auto edited = std::make_shared<Mesh>(*d.cage);
    for (size_t i = 0; i < handles.size(); ++i) {
      const int h = handles[i];
      edited->V.row(h) += P.row(static_cast<long>(i)) - d.cage_pose.row(h);
    }
    d.cage = std::move(edited);
    ch.rest_cage_moved = true;
  }
  for (size_t i = 0; i < handles.size(); ++i) d.cage_pose.row(handles[i]) = P.row(static_cast<long>(i));
  ch.moved = handles;
}

Eigen::MatrixXd selected_positions(const AppState& s, const std::vector<int>& sel) {
  Eigen::MatrixXd P(static_cast<long>(sel.size()), 3);
  for (size_t i = 0; i < sel.size(); ++i) P.row(static_cast<long>(i)) = s.document.cage_pose.row(sel[i]);
  return P;
}

}  // namespace

Eigen::MatrixXd transform_about_centroid(const Eigen::MatrixXd& P, const Eigen::Matrix3d& M) {
  const Eigen::RowVector3d c = P.colwise().mean();
  return ((P.rowwise() - c) * M.transpose()).rowwise() + c;
}

namespace {

/// Maps the selected handles' positions by p -> centre + M (p - centre).
bool transform_selection(AppState& s, const Eigen::Matrix3d& M, Change& ch) {
  if (!pose_editable(s)) return false;
  const std::vector<int> sel = selected_handles(s);
  if (sel.empty()) return false;
  const Eigen::MatrixXd P = transform_about_centroid(selected_positions(s, sel), M);
  if (!P.allFinite()) return false;
  move_pose(s, sel, P, ch);
  return true;
}

struct Executor {
  AppState& s;
  Change& ch;

  bool operator()(const TranslateSelection& c) {
    if (!pose_editable(s) || !c.d.allFinite()) return false;
    const std::vector<int> sel = selected_handles(s);
    if (sel.empty()) return false;
    Eigen::MatrixXd P = selected_positions(s, sel);
    P.rowwise() += c.d;
    move_pose(s, sel, P, ch);
    return true;
  }
  bool operator()(const RotateSelection& c) {
    if (!std::isfinite(c.angle) || !c.axis.allFinite() || c.axis.norm() == 0.0) return false;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(c.angle, c.axis.normalized()).toRotationMatrix();
    return transform_selection(s, R, ch);
  }
  bool operator()(const ScaleSelection& c) {
    if (!std::isfinite(c.factor) || c.factor <= 0.0 || !c.axis.allFinite()) return false;
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity() * c.factor;
    if (c.axis.norm() > 0.0) {
      const Eigen::Vector3d a = c.axis.normalized();
      M = Eigen::Matrix3d::Identity() + (c.factor - 1.0) * a * a.transpose();
    }
    return transform_selection(s, M, ch);
  }
  bool operator()(const SetHandlePositions& c) {
    if (!pose_editable(s) || c.handles.empty()) return false;
    if (c.positions.rows() != static_cast<long>(c.handles.size()) || c.positions.cols() != 3 ||
        !c.positions.allFinite())
      return false;
    for (int h : c.handles)
      if (h < 0 || h >= s.cage_vertex_count()) return false;
    move_pose(s, c.handles, c.positions, ch);
    return true;
  }
  bool operator()(const SetCagePose& c) {
    if (!pose_editable(s) || c.pose.rows() != s.cage_vertex_count() || c.pose.cols() != 3 || !c.pose.allFinite())
      return false;
    std::vector<int> all(static_cast<size_t>(c.pose.rows()));
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    move_pose(s, all, c.pose, ch);
    ch.moved.clear();
    ch.pose_all = true;
    return true;
  }
  bool operator()(const ResetPose&) {
    if (!pose_editable(s)) return false;
    if (s.document.cage_pose == s.document.cage->V) return false;
    s.document.cage_pose = s.document.cage->V;
    ch.pose_all = true;
    return true;
  }
  bool operator()(const SetCoords& c) {
    if (s.document.coords == c.kind) return false;
    s.document.coords = c.kind;
    ch.coords = true;
    return true;
  }
  bool operator()(const ReplaceCharacter& c) {
    if (!c.mesh || c.mesh->empty()) return false;
    s.document.character = c.mesh;
    s.document.character_path = c.path;
    ch.character = true;
    return true;
  }
  bool operator()(const ReplaceCage& c) {
    if (!c.mesh || c.mesh->empty()) return false;
    s.document.cage = c.mesh;
    s.document.cage_path = c.path;
    s.document.cage_pose = c.mesh->V;
    ch.cage = true;
    return true;
  }
  bool operator()(const ReplaceScene& c) {
    if (!c.character || c.character->empty() || !c.cage || c.cage->empty()) return false;
    s.document.character = c.character;
    s.document.character_path = c.character_path;
    s.document.cage = c.cage;
    s.document.cage_path = c.cage_path;
    s.document.cage_pose = c.cage->V;
    ch.character = ch.cage = true;
    return true;
  }
  bool operator()(const ReplaceDocument& c) {
    const Document& d = c.document;
    const bool empty = !d.character && !d.cage;
    if (!empty) {
      if (!d.character || d.character->empty() || !d.cage || d.cage->empty()) return false;
      if (d.cage_pose.rows() != d.cage->vertex_count() || d.cage_pose.cols() != 3 || !d.cage_pose.allFinite())
        return false;
    }
    s.document = d;
    if (empty) s.document.cage_pose.resize(0, 3);
    ch.character = ch.cage = true;
    ch.animation = true;
    return true;
  }
  bool operator()(const FlipCageOrientation&) {
    if (!s.has_cage()) return false;
    auto flipped = std::make_shared<Mesh>(*s.document.cage);
    flip_orientation(*flipped);
    s.document.cage = std::move(flipped);
    ch.cage = true;
    return true;
  }
  bool operator()(const SetAnimation& c) {
    if (!c.track || c.track == s.document.track) return false;
    s.document.track = c.track;
    ch.animation = true;
    return true;
  }
};

void resize_selection(AppState& s) {
  const size_t n = static_cast<size_t>(s.cage_vertex_count());
  if (s.ui.selected.size() != n) {
    s.ui.selected.assign(n, 0);
    ++s.revisions.selection;
    ++s.revisions.weight_field;
  }
}

/// The binding for the document's coordinates, or null.
std::shared_ptr<const Binding> find_binding(const AppState& s) {
  if (s.document.coords == CoordKind::None) return nullptr;
  return cached_binding(s, s.document.coords);
}

void rebuild_pose(AppState& s) {
  Scene& sc = s.scene;
  sc.binding = find_binding(s);
  sc.posed.reset();
  if (sc.binding && sc.binding->vertex_count() == s.document.character->vertex_count() &&
      sc.binding->cage_vertex_count() == s.cage_vertex_count()) {
    sc.posed = std::make_unique<PosedCharacter>(*sc.binding);
    sc.posed->set_pose(s.document.cage_pose);
  } else {
    sc.binding.reset();
  }
  ++s.revisions.character_pose;
  ++s.revisions.weight_field;
}

void update_after(AppState& s, const Change& ch) {
  if (ch.animation) follow_animation_track(s);
  if (ch.cage || ch.character) {
    refresh_scene(s);
    return;
  }
  if (ch.rest_cage_moved) {
    // Cage editing: same topology, new rest positions; no binding applies to the edited cage.
    s.scene.cage_diagonal = bbox_diagonal(s.document.cage->V);
    s.scene.vertices_outside = -1;
    ++s.revisions.cage_pose;
    if (s.scene.binding) rebuild_pose(s);
    return;
  }
  if (ch.coords) {
    rebuild_pose(s);
    return;
  }
  if (ch.pose_all || !ch.moved.empty()) {
    ++s.revisions.cage_pose;
    if (s.scene.posed) {
      if (ch.pose_all) s.scene.posed->set_pose(s.document.cage_pose);
      else
        s.scene.posed->move_handles(ch.moved, s.document.cage_pose);
      ++s.revisions.character_pose;
    }
  }
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace

void maybe_auto_bind(AppState& s) {
  if (!s.ui.auto_bind || !s.has_character() || !s.has_cage() || s.document.coords == CoordKind::None) return;
  if (cached_binding(s, s.document.coords)) return;
  if (s.ui.worker.busy()) cancel_compute_weights(s);
  s.ui.worker.wait();
  poll_weights(s);
  start_compute_weights(s, {s.document.coords});
}

Scene::Scene() = default;
Scene::~Scene() = default;

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Select: return "Select";
    case Mode::Deselect: return "Deselect";
    case Mode::Deform: return "Deform";
    default: return "Camera";
  }
}

// ---- apply / undo / redo ----

bool apply(AppState& s, const Command& c, std::uint64_t gesture) {
  Document before = s.document;
  Change ch;
  if (!std::visit(Executor{s, ch}, c)) {
    s.document = std::move(before);  // executors may have touched nothing, but be certain
    return false;
  }
  const bool merge = gesture != 0 && !s.undo_stack.empty() && s.undo_stack.back().gesture == gesture;
  if (!merge) {
    s.undo_stack.push_back({std::move(before), gesture});
    if (s.undo_stack.size() > kMaxUndo) s.undo_stack.erase(s.undo_stack.begin());
  }
  s.redo_stack.clear();
  s.dirty = true;
  ++s.document_revision;
  update_after(s, ch);
  return true;
}

namespace {

/// Swaps in a stored document and updates what differs.
void restore(AppState& s, Document d) {
  const bool character_changed = d.character != s.document.character;
  const bool cage_changed = d.cage != s.document.cage;
  const bool track_changed = d.track != s.document.track;
  const bool pose_changed = d.coords != s.document.coords || d.cage_pose.rows() != s.document.cage_pose.rows() ||
                            d.cage_pose.cols() != s.document.cage_pose.cols() || d.cage_pose != s.document.cage_pose;
  const bool topology_changed =
      !d.cage || !s.document.cage || d.cage->F.size() != s.document.cage->F.size() ||
      d.cage->vertex_count() != s.document.cage->vertex_count() || d.cage->F != s.document.cage->F;
  s.document = std::move(d);
  ++s.document_revision;
  s.dirty = true;
  if (track_changed) follow_animation_track(s);
  if (!character_changed && !cage_changed && !pose_changed) return;  // a keyframe edit alone
  if (character_changed || (cage_changed && topology_changed)) {
    refresh_scene(s);
    return;
  }
  if (cage_changed) {
    s.scene.cage_report = check_cage(*s.document.cage);
    s.scene.cage_diagonal = bbox_diagonal(s.document.cage->V);
    s.scene.vertices_outside = -1;
  }
  ++s.revisions.cage_pose;
  rebuild_pose(s);
}

}  // namespace

bool undo(AppState& s) {
  if (s.undo_stack.empty()) return false;
  UndoEntry e = std::move(s.undo_stack.back());
  s.undo_stack.pop_back();
  s.redo_stack.push_back({s.document, 0});
  restore(s, std::move(e.before));
  return true;
}

bool redo(AppState& s) {
  if (s.redo_stack.empty()) return false;
  UndoEntry e = std::move(s.redo_stack.back());
  s.redo_stack.pop_back();
  s.undo_stack.push_back({s.document, 0});
  restore(s, std::move(e.before));
  return true;
}

bool can_undo(const AppState& s) { return !s.undo_stack.empty(); }
bool can_redo(const AppState& s) { return !s.redo_stack.empty(); }
std::uint64_t begin_gesture(AppState& s) { return s.ui.next_gesture++; }

// ---- Selection ----

void select_handles(AppState& s, const std::vector<int>& handles, SelectOp op) {
  resize_selection(s);
  auto& sel = s.ui.selected;
  if (op == SelectOp::Replace) std::fill(sel.begin(), sel.end(), 0);
  for (int k : handles) {
    if (k < 0 || k >= static_cast<int>(sel.size())) continue;
    auto& f = sel[static_cast<size_t>(k)];
    switch (op) {
      case SelectOp::Remove: f = 0; break;
      case SelectOp::Toggle: f = f ? 0 : 1; break;
      default: f = 1; break;
    }
  }
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

void select_handle(AppState& s, int k, SelectOp op) { select_handles(s, {k}, op); }

void select_all(AppState& s) {
  resize_selection(s);
  std::fill(s.ui.selected.begin(), s.ui.selected.end(), 1);
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

void deselect_all(AppState& s) {
  resize_selection(s);
  std::fill(s.ui.selected.begin(), s.ui.selected.end(), 0);
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

std::vector<int> selected_handles(const AppState& s) {
  std::vector<int> out;
  const size_t n = std::min(s.ui.selected.size(), static_cast<size_t>(s.document.cage_pose.rows()));
  for (size_t i = 0; i < n; ++i)
    if (s.ui.selected[i]) out.push_back(static_cast<int>(i));
  return out;
}

Eigen::RowVector3d selection_centroid(const AppState& s) {
  const std::vector<int> sel = selected_handles(s);
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int k : sel) c += s.document.cage_pose.row(k);
  if (!sel.empty()) c /= static_cast<double>(sel.size());
  return c;
}

// ---- Messages ----

void report(AppState& s, MessageLevel level, const std::string& text) {
  const char* tag = level == MessageLevel::Error ? "error: " : level == MessageLevel::Warning ? "warning: " : "";
  std::cerr << "cagelab: " << tag << text << "\n";
  if (level == MessageLevel::Info) s.ui.status_line = text;
  else
    s.ui.messages.push_back({level, text});
}

// ---- Files ----

void add_recent_file(AppState& s, const std::string& path) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) abs = path;
  auto& r = s.ui.recent_files;
  r.erase(std::remove(r.begin(), r.end(), abs), r.end());
  r.insert(r.begin(), abs);
  if (r.size() > 12) r.resize(12);
}

void open_file(AppState& s, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    report_error(s, path + ": is a folder");
    return;
  }
  if (is_session_file(path)) {
    open_session(s, path);
    return;
  }
  if (ext == ".json") {
    load_camera(s, path);
    return;
  }
  if (ext == ".txt") {
    load_weights(s, path);
    return;
  }
  if (is_scene_file(path)) {
    start_scene_read(s, path);  // the FBX importer panel lists its meshes
    return;
  }
  if (!is_mesh_file(path)) {
    report_error(s, path + ": unknown file type '" + ext +
                        "' (meshes .obj .off .ply, scenes .fbx .glb .gltf .dae, sessions .cagelab, weights .txt, cameras .json)");
    return;
  }
  if (!s.has_character()) {
    load_character(s, path);
    return;
  }
  Mesh probe;
  const Status st = read_mesh(path, probe);
  if (!st) {
    report_error(s, st.message);
    return;
  }
  if (!s.has_cage()) {
    if (probe.vertex_count() < s.document.character->vertex_count()) load_cage(s, path);
    else
      load_character(s, path);
    return;
  }
  if (probe.vertex_count() > s.cage_vertex_count()) {
    load_character(s, path);
    return;
  }
  s.ui.pending_drop = path;
}

std::shared_ptr<const Mesh> read_mesh_file(AppState& s, const std::string& path) {
  auto m = std::make_shared<Mesh>();
  const Status st = read_mesh(path, *m);
  if (!st) {
    report_error(s, st.message);
    return nullptr;
  }
  for (const auto& w : st.warnings) report(s, MessageLevel::Warning, path + ": " + w);
  return m;
}

bool load_character(AppState& s, const std::string& path) {
  const std::shared_ptr<const Mesh> m = read_mesh_file(s, path);
  if (!m) return false;
  if (!apply(s, ReplaceCharacter{m, path})) {
    report_error(s, path + ": the mesh is empty");
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info,
         "character " + file_name(path) + ": " + std::to_string(m->vertex_count()) + " vertices, " +
             std::to_string(m->face_count()) + " triangles");
  maybe_auto_bind(s);
  return true;
}

bool load_cage(AppState& s, const std::string& path) {
  const std::shared_ptr<const Mesh> m = read_mesh_file(s, path);
  if (!m) return false;
  if (!apply(s, ReplaceCage{m, path})) {
    report_error(s, path + ": the mesh is empty");
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info,
         "cage " + file_name(path) + ": " + cage_report_summary(s.scene.cage_report));
  if (!s.scene.cage_report.ok()) report(s, MessageLevel::Warning, path + ": " + cage_report_summary(s.scene.cage_report));
  maybe_auto_bind(s);
  return true;
}

bool load_scene(AppState& s, const std::string& character_path, const std::string& cage_path) {
  auto m = std::make_shared<Mesh>();
  auto c = std::make_shared<Mesh>();
  Status st = read_mesh(character_path, *m);
  if (st) st = read_mesh(cage_path, *c);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  if (!open_character_and_cage(s, m, character_path, c, cage_path)) return false;
  s.dirty = false;  // a start-up scene is not an edit
  return true;
}

bool open_character_and_cage(AppState& s, std::shared_ptr<const Mesh> character, const std::string& character_path,
                             std::shared_ptr<const Mesh> cage, const std::string& cage_path,
                             const std::string& recent) {
  const long nv = character ? character->vertex_count() : 0, nf = character ? character->face_count() : 0;
  if (!apply(s, ReplaceScene{std::move(character), character_path, std::move(cage), cage_path})) {
    report_error(s, "cannot open an empty character or cage (" + character_path + ", " + cage_path + ")");
    return false;
  }
  if (recent.empty()) {
    add_recent_file(s, character_path);
    add_recent_file(s, cage_path);
  } else {
    add_recent_file(s, recent);
  }
  report(s, MessageLevel::Info,
         "character " + file_name(character_path) + ": " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
             " triangles; cage " + file_name(cage_path) + ": " + cage_report_summary(s.scene.cage_report));
  if (!s.scene.cage_report.ok())
    report(s, MessageLevel::Warning, cage_path + ": " + cage_report_summary(s.scene.cage_report));
  maybe_auto_bind(s);
  return true;
}

bool save_character(AppState& s, const std::string& path) {
  if (!s.has_character()) {
    report_error(s, "no character to save");
    return false;
  }
  Mesh out;
  out.V = character_vertices(s);
  out.F = s.document.character->F;
  const Status st = write_mesh(path, out);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info, "saved the character to " + path);
  return true;
}

bool save_cage(AppState& s, const std::string& path) {
  if (!s.has_cage()) {
    report_error(s, "no cage to save");
    return false;
  }
  Mesh out;
  out.V = s.document.cage_pose;
  out.F = s.document.cage->F;
  const Status st = write_mesh(path, out);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info, "saved the cage to " + path);
  return true;
}

bool load_weights(AppState& s, const std::string& path) {
  if (!s.has_character() || !s.has_cage()) {
    report_error(s, path + ": load a character and a cage first");
    return false;
  }
  const Mesh& cage = *s.document.cage;
  WeightsFile wf;
  const CoordKind vertex_only = CoordKind::MeanValue;
  Status st = read_weights(path, s.document.character->vertex_count(), cage.vertex_count(), cage.face_count(), wf,
                           vertex_only);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  auto b = std::make_shared<Binding>();
  st = Binding::from_weights(cage, wf.kind, std::move(wf.W), std::move(wf.Psi), *b);
  if (!st) {
    report_error(s, path + ": " + st.message);
    return false;
  }
  const CoordKind kind = b->kind();
  auto& cache = s.bindings;
  cache.erase(std::remove_if(cache.begin(), cache.end(),
                             [&](const CachedBinding& e) {
                               return e.character == s.document.character && e.cage == s.document.cage &&
                                      e.kind == kind;
                             }),
              cache.end());
  cache.push_back({s.document.character, s.document.cage, kind, b, file_name(path)});
  if (s.document.coords == kind) rebuild_pose(s);
  else
    apply(s, SetCoords{kind});
  add_recent_file(s, path);
  report(s, MessageLevel::Info, std::string(coord_kind_label(kind)) + " weights loaded from " + file_name(path));
  return true;
}

bool save_weights(AppState& s, const std::string& path) {
  if (!s.scene.binding) {
    report_error(s, "no weights to save: compute them first");
    return false;
  }
  const Status st = write_weights(path, s.scene.binding->W(), s.scene.binding->Psi());
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  report(s, MessageLevel::Info, "saved the weights to " + path);
  return true;
}

bool load_camera(AppState& s, const std::string& path) {
  render::Camera c = s.view.camera;
  const Status st = render::read_camera(path, c);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.view.camera = c;
  report(s, MessageLevel::Info, "camera loaded from " + path);
  return true;
}

bool save_camera(AppState& s, const std::string& path) {
  const Status st = render::write_camera(path, s.view.camera);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  report(s, MessageLevel::Info, "camera saved to " + path);
  return true;
}

std::string camera_text(const AppState& s) { return s.view.camera.to_json(); }

bool paste_camera(AppState& s, const std::string& text) {
  render::Camera c = s.view.camera;
  const Status st = c.from_json(text, "clipboard");
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.view.camera = c;
  return true;
}

bool load_pose(AppState& s, const std::string& path) {
  if (!s.has_cage()) {
    report_error(s, path + ": load a cage first");
    return false;
  }
  Mesh m;
  const Status st = read_mesh(path, m);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  if (m.vertex_count() != s.cage_vertex_count()) {
    report_error(s, path + ": " + std::to_string(m.vertex_count()) + " vertices, the cage has " +
                        std::to_string(s.cage_vertex_count()));
    return false;
  }
  if (s.ui.cage_locked) {
    report_error(s, "the cage is locked");
    return false;
  }
  return apply(s, SetCagePose{m.V});
}

// ---- Weights ----

std::shared_ptr<const Binding> cached_binding(const AppState& s, CoordKind kind) {
  for (auto it = s.bindings.rbegin(); it != s.bindings.rend(); ++it)
    if (it->kind == kind && it->character == s.document.character && it->cage == s.document.cage) return it->binding;
  return nullptr;
}

std::string binding_origin(const AppState& s, CoordKind kind) {
  for (auto it = s.bindings.rbegin(); it != s.bindings.rend(); ++it)
    if (it->kind == kind && it->character == s.document.character && it->cage == s.document.cage) return it->origin;
  return "";
}

bool start_compute_weights(AppState& s, std::vector<CoordKind> kinds) {
  if (!s.has_character() || !s.has_cage()) {
    report_error(s, "load a character and a cage before computing weights");
    return false;
  }
  if (s.ui.worker.busy()) return false;
  poll_weights(s);
  kinds.erase(std::remove_if(kinds.begin(), kinds.end(),
                             [&](CoordKind k) { return k == CoordKind::None || cached_binding(s, k) != nullptr; }),
              kinds.end());
  if (kinds.empty()) return false;
  BindJob job;
  job.character = s.document.character;
  job.cage = s.document.cage;
  job.kinds = kinds;
  job.harmonic_grid = s.ui.harmonic_grid;
  if (!s.ui.worker.start(std::move(job))) return false;
  s.ui.worker_kinds = kinds;
  return true;
}

void set_harmonic_grid(AppState& s, int grid) {
  grid = std::clamp(grid, harmonic_grid_min, harmonic_grid_max);
  if (grid == s.ui.harmonic_grid || s.ui.worker.busy()) return;
  s.ui.harmonic_grid = grid;
  s.bindings.erase(std::remove_if(s.bindings.begin(), s.bindings.end(),
                                  [](const CachedBinding& b) { return b.kind == CoordKind::Harmonic; }),
                   s.bindings.end());
  if (s.document.coords == CoordKind::Harmonic) start_compute_weights(s, {CoordKind::Harmonic});
}

void cancel_compute_weights(AppState& s) {
  s.ui.worker.cancel();
  s.compare.bind_requested = false;  // and the comparison view does not start the next one
}

bool poll_weights(AppState& s) {
  bool changed = false;
  for (BindResult& r : s.ui.worker.take_results()) {
    if (!r.binding) {
      if (r.status.message == "cancelled") report(s, MessageLevel::Info, "weight computation cancelled");
      else
        report_error(s, std::string(coord_kind_label(r.kind)) + " coordinates: " + r.status.message);
      continue;
    }
    for (const auto& w : r.status.warnings) report(s, MessageLevel::Warning, w);
    std::ostringstream origin;
    origin.precision(2);
    origin << std::fixed << "computed in " << r.seconds << " s";
    auto& cache = s.bindings;
    cache.push_back({r.character, r.cage, r.kind, r.binding, origin.str(), r.seconds});
    // Keep the cache small, but never drop what the document uses now.
    while (cache.size() > kMaxCachedBindings) {
      auto victim = std::find_if(cache.begin(), cache.end(), [&](const CachedBinding& e) {
        return !(e.character == s.document.character && e.cage == s.document.cage);
      });
      if (victim == cache.end()) victim = cache.begin();
      cache.erase(victim);
    }
    report(s, MessageLevel::Info, std::string(coord_kind_label(r.kind)) + " coordinates " + origin.str());
    if (r.character == s.document.character && r.cage == s.document.cage && r.kind == s.document.coords) {
      rebuild_pose(s);
      changed = true;
    }
  }
  if (!s.ui.worker.busy()) s.ui.worker_kinds.clear();
  return changed;
}

void wait_for_weights(AppState& s) {
  s.ui.worker.wait();
  poll_weights(s);
}

// ---- Derived state ----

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
    sc.character_front = s.has_character() ? render::character_front_face(s.document.character->V, s.document.character->F)
                                           : render::FrontFace::None;
    sc.character_front_of = s.document.character;
  }
  sc.vertices_outside = -1;
  resize_selection(s);
  ++s.revisions.character_mesh;
  ++s.revisions.cage_mesh;
  ++s.revisions.cage_pose;
  ++s.revisions.selection;
  if (s.has_character()) rebuild_pose(s);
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

// ---- View ----

void frame_all(AppState& s) {
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d hi = -lo;
  bool any = false;
  const Eigen::MatrixXd& V = character_vertices(s);
  if (V.rows() > 0) {
    lo = lo.cwiseMin(V.colwise().minCoeff());
    hi = hi.cwiseMax(V.colwise().maxCoeff());
    any = true;
  }
  if (s.has_cage() && s.view.render.draw_cage) {
    lo = lo.cwiseMin(s.document.cage_pose.colwise().minCoeff());
    hi = hi.cwiseMax(s.document.cage_pose.colwise().maxCoeff());
    any = true;
  }
  if (!any) return;
  const double aspect = double(s.ui.canvas_width) / std::max(s.ui.canvas_height, 1);
  s.view.camera.frame({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, aspect);
}

double handle_radius(const AppState& s) { return s.view.handle_size_percent / 100.0 * s.scene.cage_diagonal; }

// ---- Hint line ----

std::string mode_hint(const AppState& s, Mode m) {
  std::string h;
  switch (m) {
    case Mode::Camera:
      h = "Camera: left drag orbits, right drag pans, wheel zooms, F frames everything";
      break;
    case Mode::Select:
      h = "Select: click a handle or drag a rectangle to add handles to the selection";
      break;
    case Mode::Deselect:
      h = "Deselect: click a handle or drag a rectangle to remove handles from the selection";
      break;
    case Mode::Deform:
      if (s.ui.cage_locked) h = "Deform: the cage is locked (unlock it in Tools)";
      else if (selected_handles(s).empty())
        h = "Deform: select handles first (hold Shift and click or drag)";
      else
        h = "Deform: right drag moves the selection, left drag rotates it, wheel scales it; hold X / Y / Z for one axis";
      if (s.document.coords == CoordKind::None && !s.ui.cage_locked) h += " (No coords: editing the cage)";
      break;
  }
  h += "   |   C camera, S select, R deselect, D deform; Shift / Alt / Ctrl held: select / deselect / deform; "
       "Ctrl+Z undo, Ctrl+Shift+Z redo, P snapshot";
  return h;
}

}  // namespace cagelab::app
