#include "app/state/coords_compute.h"

#include "cagelab/bind.h"

namespace cagelab::app {

Status compute_binding(const Mesh& character, const Mesh& cage, CoordKind kind, Binding& out, const Progress& progress,
                       const BindOptions& options) {
  return cagelab::bind(character, cage, kind, out, progress, options);
}

}  // namespace cagelab::app
