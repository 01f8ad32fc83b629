#include "app/state/coords_compute.h"

#include "cagelab/bind.h"
#include "cagelab/stream_bind.h"

namespace cagelab::app {

Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out, const Progress& progress,
                       const BindOptions& options) {
  return cagelab::bind(character, cage, kind, out, progress, options);
}

Status compute_deform_streaming(const Mesh& character, const Mesh& cage, CoordKind kind, const Eigen::MatrixXd& C_posed,
                                Eigen::MatrixXd& V_posed, const Progress& progress, const BindOptions& options) {
  return deform_streaming(character, cage, kind, C_posed, V_posed, progress, options);
}

Status compute_weights_file(const std::string& path, const Mesh& character, const Mesh& cage, CoordKind kind,
                            const Progress& progress, const BindOptions& options) {
  return write_weights_streaming(path, character, cage, kind, progress, options);
}

Status compute_cage(const Mesh& character, const CageGenOptions& options, Mesh& cage, CageGenStats* stats,
                    const Progress& progress) {
  return generate_cage(character, options, cage, stats, progress);
}

}  // namespace cagelab::app
