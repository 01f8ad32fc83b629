// The document's commands: apply() runs one, records undo and updates what is derived from the
// document; undo() and redo() swap in the stored documents.
#include <cmath>
#include <utility>

#include "app/state/animation_state.h"
#include "app/state/commands.h"
#include "cagelab/binding.h"
#include "cagelab/pose_edit.h"

namespace cagelab::app {

namespace {

constexpr size_t kMaxUndo = 256;

/// What an executed command changed, so the derived state is updated no more than needed.
struct Change {
  bool character = false;        ///< a different character mesh
  bool cage = false;             ///< a different cage mesh (topology may differ)
  bool rest_cage_moved = false;  ///< the rest cage's positions changed (cage editing), same topology
  bool coords = false;
  bool pose_all = false;
  bool animation = false;      ///< the keyframe track
  std::vector<int> moved;      ///< handles whose pose changed
  bool reanchor_pins = false;  ///< the character moved by other means than a pin drag: its pins follow it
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
  ch.reanchor_pins = true;
}

/// Pins of distinct character vertices with finite targets.
bool pins_valid(const std::vector<PosePin>& pins, const std::shared_ptr<const Mesh>& character) {
  const long n = character ? character->vertex_count() : 0;
  std::vector<char> seen(static_cast<size_t>(n), 0);
  for (const PosePin& p : pins) {
    if (p.vertex < 0 || p.vertex >= n || !p.target.allFinite() || seen[static_cast<size_t>(p.vertex)]) return false;
    seen[static_cast<size_t>(p.vertex)] = 1;
  }
  return true;
}

/// The pins' targets where their vertices are shown now (only while the character is posed: at rest
/// because unbound it does not show where the pose puts it).
void reanchor_pins(AppState& s) {
  if (s.document.pins.empty() || !s.scene.posed) return;
  const Eigen::MatrixXd& V = character_vertices(s);
  for (PosePin& p : s.document.pins)
    if (p.vertex < V.rows()) p.target = V.row(p.vertex);
}

}  // namespace

Eigen::MatrixXd transform_about_centroid(const Eigen::MatrixXd& P, const Eigen::Matrix3d& M) {
  return apply_map(P, PoseMap::about(M, P.colwise().mean()));
}

namespace {

/// Applies `map` to the selection as the posing tools say: the falloff's share to the handles near
/// it, and with symmetry on (and a symmetric cage) the mirrored map to the partners.
bool edit_selection(AppState& s, const PoseMap& map, Change& ch) {
  if (!pose_editable(s) || selected_handles(s).empty()) return false;
  const Eigen::VectorXd w = edit_weights(s);
  const Eigen::MatrixXd& P0 = s.document.cage_pose;
  Eigen::MatrixXd P;
  const std::vector<int>& partner = s.document.tools.symmetry ? mirror_partners_for(s) : std::vector<int>{};
  if (!partner.empty())
    P = apply_mirrored(P0, w, map, s.document.tools.plane, partner);
  else
    P = apply_weighted(P0, w, map);
  if (!P.allFinite()) return false;
  std::vector<int> moved;
  for (long i = 0; i < P.rows(); ++i)
    if (P.row(i) != P0.row(i)) moved.push_back(static_cast<int>(i));
  if (moved.empty()) return false;
  Eigen::MatrixXd rows(static_cast<long>(moved.size()), 3);
  for (size_t k = 0; k < moved.size(); ++k) rows.row(static_cast<long>(k)) = P.row(moved[k]);
  move_pose(s, moved, rows, ch);
  return true;
}

struct Executor {
  AppState& s;
  Change& ch;

  bool operator()(const TranslateSelection& c) {
    if (!c.d.allFinite()) return false;
    return edit_selection(s, PoseMap::translation(c.d), ch);
  }
  bool operator()(const RotateSelection& c) {
    if (!std::isfinite(c.angle) || !c.axis.allFinite() || c.axis.norm() == 0.0) return false;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(c.angle, c.axis.normalized()).toRotationMatrix();
    return edit_selection(s, PoseMap::about(R, pivot_point(s)), ch);
  }
  bool operator()(const ScaleSelection& c) {
    if (!std::isfinite(c.factor) || c.factor <= 0.0 || !c.axis.allFinite()) return false;
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity() * c.factor;
    if (c.axis.norm() > 0.0) {
      const Eigen::Vector3d a = c.axis.normalized();
      M = Eigen::Matrix3d::Identity() + (c.factor - 1.0) * a * a.transpose();
    }
    return edit_selection(s, PoseMap::about(M, pivot_point(s)), ch);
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
    ch.reanchor_pins = true;
    return true;
  }
  bool operator()(const SetCoords& c) {
    if (s.document.coords == c.kind) return false;
    s.document.coords = c.kind;
    ch.coords = true;
    ch.reanchor_pins = true;
    return true;
  }
  bool operator()(const ReplaceCharacter& c) {
    if (!c.mesh || c.mesh->empty()) return false;
    s.document.character = c.mesh;
    s.document.character_path = c.path;
    s.document.pins.clear();  // they name the old character's vertices
    if (c.without_cage) {
      s.document.cage.reset();
      s.document.cage_path.clear();
      s.document.cage_pose.resize(0, 3);
      s.document.track = std::make_shared<const KeyframeTrack>();
      ch.cage = ch.animation = true;
    }
    ch.character = true;
    return true;
  }
  bool operator()(const ReplaceCage& c) {
    if (!c.mesh || c.mesh->empty()) return false;
    s.document.cage = c.mesh;
    s.document.cage_path = c.path;
    s.document.cage_pose = c.mesh->V;
    ch.cage = true;
    ch.reanchor_pins = true;
    return true;
  }
  bool operator()(const ReplaceScene& c) {
    if (!c.character || c.character->empty() || !c.cage || c.cage->empty()) return false;
    s.document.character = c.character;
    s.document.character_path = c.character_path;
    s.document.cage = c.cage;
    s.document.cage_path = c.cage_path;
    s.document.cage_pose = c.cage->V;
    s.document.pins.clear();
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
    if (!pins_valid(d.pins, d.character)) return false;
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
    ch.reanchor_pins = true;
    return true;
  }
  bool operator()(const SetPosingTools& c) {
    const PosingTools& t = c.tools;
    if (!t.point.allFinite() || !t.cursor.allFinite() || !std::isfinite(t.falloff) || t.falloff < 0.0 ||
        !t.plane.normal.allFinite() || !std::isfinite(t.plane.offset) || t.plane.normal.norm() < 1e-12)
      return false;
    s.document.tools = t;
    s.document.tools.plane.normal.normalize();
    return true;
  }
  bool operator()(const MirrorPose&) {
    if (!pose_editable(s)) return false;
    const std::vector<int>& partner = mirror_partners_for(s);
    if (partner.empty()) return false;
    return (*this)(SetCagePose{mirror_pose(s.document.cage_pose, s.document.tools.plane, partner)});
  }
  bool operator()(const SetPins& c) {
    if (!s.has_character() || !pins_valid(c.pins, s.document.character)) return false;
    s.document.pins = c.pins;
    return true;
  }
  bool operator()(const PoseByPins& c) {
    if (!s.has_character() || c.pins.empty() || !pins_valid(c.pins, s.document.character)) return false;
    if (!(*this)(SetCagePose{c.pose})) return false;
    s.document.pins = c.pins;
    ch.reanchor_pins = false;  // the targets are the drag's, not where the solve left the vertices
    return true;
  }
  bool operator()(const SetAnimation& c) {
    if (!c.track || c.track == s.document.track) return false;
    s.document.track = c.track;
    ch.animation = true;
    return true;
  }
};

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
    maybe_auto_bind(s);  // a type not computed yet binds at once, keeping the pose
    rebuild_pose(s);
    return;
  }
  if (ch.pose_all || !ch.moved.empty()) {
    ++s.revisions.cage_pose;
    if (s.scene.posed) {
      if (ch.pose_all)
        s.scene.posed->set_pose(s.document.cage_pose);
      else
        s.scene.posed->move_handles(ch.moved, s.document.cage_pose);
      ++s.revisions.character_pose;
    }
  }
}

}  // namespace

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
  if (ch.reanchor_pins) reanchor_pins(s);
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
  const bool topology_changed = !d.cage || !s.document.cage || d.cage->F.size() != s.document.cage->F.size() ||
                                d.cage->vertex_count() != s.document.cage->vertex_count() ||
                                d.cage->F != s.document.cage->F;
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
  maybe_auto_bind(s);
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

}  // namespace cagelab::app
