#pragma once
// The coordinate kernels and the cage generator compiled once for the whole application (the
// cagelab_kernels library). The core's kernels are large inline functions, and every translation unit
// that called them would compile them again: commands, jobs, the command line, the benchmark, the
// Python module and the app tests call these functions instead.
#include <string>

#include "cagelab/binding.h"
#include "cagelab/cage_gen/generate_cage.h"  // CageGenOptions, CageGenStats (generate_cage is called in the .cpp)

namespace cagelab::app {

/// cagelab::bind (bind.h): the coordinates of any type of the table.
Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out,
                       const Progress& progress = {}, const BindOptions& options = {});

/// cagelab::deform_streaming (stream_bind.h): the deformed character of one pose, without holding W.
Status compute_deform_streaming(const Mesh& character, const Mesh& cage, CoordKind kind, const Eigen::MatrixXd& C_posed,
                                Eigen::MatrixXd& V_posed, const Progress& progress = {},
                                const BindOptions& options = {});

/// cagelab::write_weights_streaming (stream_bind.h): the weights file written while computing.
Status compute_weights_file(const std::string& path, const Mesh& character, const Mesh& cage, CoordKind kind,
                            const Progress& progress = {}, const BindOptions& options = {});

/// cagelab::generate_cage (cage_gen/generate_cage.h): a checked cage around the character.
Status compute_cage(const Mesh& character, const CageGenOptions& options, Mesh& cage, CageGenStats* stats = nullptr,
                    const Progress& progress = {});

}  // namespace cagelab::app
