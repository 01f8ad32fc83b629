#pragma once
// What a failed read must leave untouched: a mesh and a weights file that no reader produces, and the
// checks that an output still holds them.
#include "cagelab/mesh.h"
#include "cagelab/weights_io.h"

namespace cagelab_test {

inline cagelab::Mesh sentinel_mesh() {
  cagelab::Mesh m;
  m.V = Eigen::MatrixXd::Constant(3, 3, -7.5);
  m.F = Eigen::MatrixXi::Constant(2, 3, 1);
  m.triangulated = true;
  m.polygon_count = 12345;
  return m;
}

inline bool is_sentinel(const cagelab::Mesh& m) {
  const cagelab::Mesh s = sentinel_mesh();
  return m.V == s.V && m.F == s.F && m.triangulated == s.triangulated && m.polygon_count == s.polygon_count;
}

inline cagelab::WeightsFile sentinel_weights() {
  cagelab::WeightsFile w;
  w.kind = cagelab::CoordKind::Harmonic;
  w.W = Eigen::MatrixXd::Constant(2, 2, 9.0);
  w.Psi = Eigen::MatrixXd::Constant(2, 1, 8.0);
  return w;
}

inline bool is_sentinel(const cagelab::WeightsFile& w) {
  const cagelab::WeightsFile s = sentinel_weights();
  return w.kind == s.kind && w.W == s.W && w.Psi == s.Psi;
}

}  // namespace cagelab_test
