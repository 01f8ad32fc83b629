#pragma once
// Which side of a character's triangles faces a viewer outside it, for back-face culling.
#include <Eigen/Core>

#include "cagelab/cage_check.h"

namespace cagelab::render {

/// The winding of the triangles a closed, consistently oriented character shows to a viewer outside
/// it; None for a mesh that is open, non-manifold or inconsistently oriented (drawn two-sided).
enum class FrontFace { None, CounterClockwise, Clockwise };

/// The FrontFace of a character: a full cage check of it, so compute it once per character (the
/// viewer keeps it in its scene), not once per upload to a canvas.
inline FrontFace character_front_face(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  if (V.rows() == 0 || F.rows() == 0) return FrontFace::None;
  const CageReport r = check_cage(Mesh{V, F});
  if (!r.closed || !r.manifold || !r.consistently_oriented || r.orientation == CageOrientation::Unknown)
    return FrontFace::None;
  return r.orientation == CageOrientation::Outward ? FrontFace::CounterClockwise : FrontFace::Clockwise;
}

}  // namespace cagelab::render
