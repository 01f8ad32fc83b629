// The polygon meshes an FBX file stores: every node holding `Vertices` and `PolygonVertexIndex`, read
// by the ASCII or the binary parser.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "app/io/scene_detail.h"
#include "app/io/scene_import.h"

namespace cagelab::app {
namespace {

using scene_detail::FbxNode;

// A node's numbers, or those of its `a:` child (ASCII FBX 7.x writes arrays as `Vertices: *N { a: ... }`).
const std::vector<double>* numbers_of(const FbxNode& n) {
  if (!n.numbers.empty()) return &n.numbers;
  for (const FbxNode& c : n.children)
    if (c.name == "a") return &c.numbers;
  return &n.numbers;
}

// One stored polygon mesh per node holding both arrays, depth first; a geometry whose numbers are not
// whole, or whose indices are out of range, is left out.
void collect_fbx_meshes(const FbxNode& n, std::vector<StoredPolygonMesh>& out) {
  const FbxNode* verts = nullptr;
  const FbxNode* pvi = nullptr;
  for (const FbxNode& c : n.children) {
    if (c.name == "Vertices" && !verts) verts = &c;
    if (c.name == "PolygonVertexIndex" && !pvi) pvi = &c;
  }
  if (verts && pvi) {
    const std::vector<double>& P = *numbers_of(*verts);
    const std::vector<double>& I = *numbers_of(*pvi);
    StoredPolygonMesh m;
    bool ok = P.size() % 3 == 0 && !P.empty() && P.size() / 3 < size_t(std::numeric_limits<int>::max());
    const long long nv = static_cast<long long>(P.size() / 3);
    m.corners.reserve(I.size());
    int size = 0;
    for (size_t k = 0; ok && k < I.size(); ++k) {
      const double x = I[k];
      if (!(x == std::floor(x)) || std::abs(x) > 2147483648.0) {
        ok = false;
        break;
      }
      long long idx = static_cast<long long>(x);
      const bool last = idx < 0;
      if (last) idx = -idx - 1;
      if (idx >= nv) {
        ok = false;
        break;
      }
      m.corners.push_back(static_cast<int>(idx));
      ++size;
      if (last) {
        m.polygon_sizes.push_back(size);
        size = 0;
      }
    }
    if (ok && size > 0) m.polygon_sizes.push_back(size);
    if (ok) {
      m.positions = P;
      out.push_back(std::move(m));
    }
  }
  for (const FbxNode& c : n.children) collect_fbx_meshes(c, out);
}

}  // namespace

Status read_fbx_polygon_meshes(const std::string& bytes, const std::string& name, std::vector<StoredPolygonMesh>& out) {
  FbxNode root;
  Status s = scene_detail::is_fbx_binary(bytes) ? scene_detail::read_fbx_binary(bytes, name, root)
                                                : scene_detail::read_fbx_ascii(bytes, name, root);
  if (!s) return s;
  std::vector<StoredPolygonMesh> found;
  collect_fbx_meshes(root, found);
  out.swap(found);
  return Status::success();
}

}  // namespace cagelab::app
