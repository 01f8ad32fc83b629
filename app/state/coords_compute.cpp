#include "app/state/coords_compute.h"

#include "cagelab/coords/harmonic.h"

namespace cagelab::app {

Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out, const Progress& progress,
                       const BindOptions& options) {
  return cagelab::bind(character, cage, kind, out, progress, options);
}

Status compute_harmonic(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                        const Progress& progress, int threads) {
  return cagelab::harmonic_coordinates(V, cage, grid, W, progress, threads);
}

}  // namespace cagelab::app
