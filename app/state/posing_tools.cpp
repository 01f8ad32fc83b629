// The posing tools' state: the pivot, the mirror partners of the cage, symmetry detection and the
// soft selection's weights. The edits themselves are commands (document.cpp).
#include "app/state/commands.h"
#include "cagelab/pose_edit.h"

namespace cagelab::app {

namespace {
/// How far a cage vertex's reflection may land from its partner (fraction of the cage's diagonal):
/// hand-made cages are placed by eye.
constexpr double kCageMirrorTolerance = 0.025;
}  // namespace

Eigen::RowVector3d pivot_point(const AppState& s) {
  const PosingTools& t = s.document.tools;
  switch (t.pivot) {
    case PosingTools::Pivot::Point:
      return t.point;
    case PosingTools::Pivot::Cursor:
      return t.cursor;
    default:
      return selection_centroid(s);
  }
}

const std::vector<int>& mirror_partners_for(AppState& s, std::string* problem) {
  Scene& sc = s.scene;
  const MirrorPlane& plane = s.document.tools.plane;
  const bool fresh = sc.mirror_of.lock() == s.document.cage && s.document.cage &&
                     sc.mirror_plane.normal == plane.normal && sc.mirror_plane.offset == plane.offset;
  if (!fresh) {
    sc.mirror_partner.clear();
    sc.mirror_problem.clear();
    sc.mirror_of = s.document.cage;
    sc.mirror_plane = plane;
    if (s.has_cage()) {
      const Status st = mirror_partners(s.document.cage->V, plane, kCageMirrorTolerance, sc.mirror_partner);
      if (!st) sc.mirror_problem = "the cage is not symmetric about " + plane_text(plane) + ": " + st.message;
    } else {
      sc.mirror_problem = "no cage";
    }
  }
  if (problem) *problem = sc.mirror_problem;
  return sc.mirror_partner;
}

bool detect_symmetry(AppState& s) {
  if (!s.has_character() || !s.has_cage()) {
    report(s, MessageLevel::Info, "symmetry: open a character and a cage first");
    return false;
  }
  SymmetryReport r;
  const Status st = detect_mirror_plane(s.document.character->V, r);
  if (!st) {
    report(s, MessageLevel::Warning, file_name(s.document.character_path) + ": " + st.message);
    return false;
  }
  std::vector<int> partner;
  const Status sc = mirror_partners(s.document.cage->V, r.plane, kCageMirrorTolerance, partner);
  if (!sc) {
    report(s, MessageLevel::Warning,
           file_name(s.document.cage_path) + ": the cage is not symmetric about the character's plane (" +
               plane_text(r.plane) + "): " + sc.message);
    return false;
  }
  PosingTools t = s.document.tools;
  t.plane = r.plane;
  t.symmetry = true;
  if (!apply(s, SetPosingTools{t})) return false;
  char text[160];
  std::snprintf(text, sizeof text, "symmetry: mirror plane %s (mirrored points %.2g%% of the diagonal off on average)",
                plane_text(r.plane).c_str(), 100.0 * r.mean_error);
  report(s, MessageLevel::Info, text);
  return true;
}

Eigen::VectorXd edit_weights(const AppState& s) {
  return falloff_weights(s.document.cage_pose, selected_handles(s), s.document.tools.falloff);
}

}  // namespace cagelab::app
