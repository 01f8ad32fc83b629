#pragma once
// The coordinate kernels compiled once for the whole application. The core's kernels are large
// inline functions, and every translation unit that called them would compile them again: commands,
// jobs and the benchmark bind through these two functions instead.
#include <Eigen/Core>

#include "cagelab/binding.h"

namespace cagelab::app {

/// cagelab::bind (mean value or Green coordinates).
Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out,
                       const Progress& progress = {}, const BindOptions& options = {});

/// cagelab::harmonic_coordinates on a grid of `grid` cells along the cage's longest side.
Status compute_harmonic(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                        const Progress& progress = {}, int threads = 0);

}  // namespace cagelab::app
