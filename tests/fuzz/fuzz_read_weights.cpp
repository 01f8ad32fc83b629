// libFuzzer target: read_weights from an in-memory stream for a 4-vertex character in a tetrahedron
// cage (4 vertices, 4 faces). A successful read has the announced shape and only finite values; a
// failed read leaves the output untouched.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cagelab/weights_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr long kVertices = 4, kCageVertices = 4, kCageFaces = 4;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  cagelab::WeightsFile w;
  const cagelab::Status s =
      cagelab::read_weights(in, "fuzz.txt", kVertices, kCageVertices, kCageFaces, w, cagelab::CoordKind::None, 1);
  if (!s) {
    if (w.W.size() != 0 || w.Psi.size() != 0 || w.kind != cagelab::CoordKind::None) std::abort();
    return 0;
  }
  if (w.W.rows() != kVertices || w.W.cols() != kCageVertices || !w.W.allFinite()) std::abort();
  if (w.kind == cagelab::CoordKind::Green &&
      (w.Psi.rows() != kVertices || w.Psi.cols() != kCageFaces || !w.Psi.allFinite()))
    std::abort();
  return 0;
}
