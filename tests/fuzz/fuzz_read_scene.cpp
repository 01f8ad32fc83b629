// libFuzzer target: the project's own readers of stored scene geometry (app/io/scene_fbx_*.cpp and
// app/io/scene_collada.cpp), which run on every FBX and Collada file before assimp's result is used: the
// FBX node parsers (ASCII and binary, zlib-compressed arrays) and the Collada <mesh> walk over pugixml's
// tree. The same bytes go to both. A failed read leaves the output untouched; a successful one gives
// meshes whose corner indices are all in range and whose polygon sizes add up to the corners.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

// The readers' translation units, compiled into the target (linked with zlib and pugixml; assimp is
// not needed, as scene_import.cpp is left out).
#include "app/io/scene_collada.cpp"
#include "app/io/scene_fbx_ascii.cpp"
#include "app/io/scene_fbx_binary.cpp"
#include "app/io/scene_fbx_geometry.cpp"

using cagelab::app::StoredPolygonMesh;

namespace {

void check(const cagelab::Status& s, const std::vector<StoredPolygonMesh>& out, const char* name) {
  if (!s) {
    if (out.size() != 1 || out[0].positions.size() != 1) std::abort();  // the sentinel is still there
    if (s.message.rfind(name, 0) != 0) std::abort();
    return;
  }
  for (const StoredPolygonMesh& m : out) {
    if (m.positions.size() % 3 != 0) std::abort();
    const long n = static_cast<long>(m.positions.size() / 3);
    size_t total = 0;
    for (int k : m.polygon_sizes) {
      if (k < 1) std::abort();
      total += static_cast<size_t>(k);
    }
    if (total != m.corners.size()) std::abort();
    for (int c : m.corners)
      if (c < 0 || c >= n) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<StoredPolygonMesh> out(1);
  out[0].positions = {42.0};
  check(cagelab::app::read_fbx_polygon_meshes(bytes, "fuzz.fbx", out), out, "fuzz.fbx");
  out.assign(1, StoredPolygonMesh{});
  out[0].positions = {42.0};
  check(cagelab::app::read_collada_polygon_meshes(bytes, "fuzz.dae", out), out, "fuzz.dae");
  return 0;
}
