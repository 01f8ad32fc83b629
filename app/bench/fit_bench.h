#pragma once
// cagelab-bench rows for posing by the character (fit_pose.h): how well 30 random character vertices
// at their true positions under the shared characters' published cage poses give back the whole pose,
// and the time of a solve and of a drag step.
#include "cagelab/mesh.h"

namespace cagelab::app {

/// Prints the rows: the fit error on the shared data (skipped with a line when it is absent), and the
/// drag step of a scene of `character` bound to `cage` (mean value coordinates) with 30 pins.
void bench_fit_pose(const Mesh& character, const Mesh& cage, int threads, bool quick);

}  // namespace cagelab::app
