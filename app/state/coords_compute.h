#pragma once
// The coordinate kernels compiled once for the whole application. The core's kernels are large
// inline functions, and every translation unit that called them would compile them again: commands,
// jobs, the command line and the benchmark bind through this function instead.
#include "cagelab/binding.h"

namespace cagelab::app {

/// cagelab::bind (bind.h): the coordinates of any type of the table.
Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out,
                       const Progress& progress = {}, const BindOptions& options = {});

}  // namespace cagelab::app
