// Scene import through assimp: the nodes with meshes as world-space triangle meshes, their vertices
// matched with the file's stored geometry (scene_fbx_geometry.cpp, scene_collada.cpp) to keep its order.
#include "app/io/scene_import.h"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <Eigen/Dense>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cagelab/io/text_parse.h"
#include "cagelab/value_limits.h"

namespace cagelab::app {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

/// Stored vertex of every vertex assimp returned, found by matching the mesh's faces, in order, to
/// a subsequence of a stored geometry's polygons (assimp splits a geometry by material, keeping the
/// polygon order within each part). Returns the geometry's index, or -1.
long match_stored_polygons(const aiMesh& m, const std::vector<StoredPolygonMesh>& stored, std::vector<int>& vertex_of) {
  for (size_t s = 0; s < stored.size(); ++s) {
    const StoredPolygonMesh& g = stored[s];
    double scale = 0;
    for (double x : g.positions) scale = std::max(scale, std::abs(x));
    // assimp keeps single-precision positions: allow a few float roundings of the largest coordinate.
    const double tol = 1e-6 * std::max(scale, std::numeric_limits<double>::min());
    std::vector<int> map(m.mNumVertices, -1);
    size_t p = 0, offset = 0;
    bool ok = true;
    for (unsigned f = 0; f < m.mNumFaces && ok; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines are dropped anyway
      bool found = false;
      while (p < g.polygon_sizes.size() && !found) {
        const size_t n = static_cast<size_t>(g.polygon_sizes[p]);
        if (n == face.mNumIndices) {
          bool same = true;
          for (size_t k = 0; k < n && same; ++k) {
            const unsigned vi = face.mIndices[k];
            const int sv = g.corners[offset + k];
            const aiVector3D& a = m.mVertices[vi];
            const double* b = &g.positions[3 * static_cast<size_t>(sv)];
            same = std::abs(a.x - b[0]) <= tol && std::abs(a.y - b[1]) <= tol && std::abs(a.z - b[2]) <= tol &&
                   (map[vi] < 0 || map[vi] == sv);
          }
          if (same) {
            for (size_t k = 0; k < n; ++k) map[face.mIndices[k]] = g.corners[offset + k];
            found = true;
          }
        }
        offset += n;
        ++p;
      }
      ok = found;
    }
    if (!ok) continue;
    vertex_of = std::move(map);
    return static_cast<long>(s);
  }
  return -1;
}

bool per_corner_layout(const aiMesh& m) {
  unsigned next = 0;
  for (unsigned f = 0; f < m.mNumFaces; ++f)
    for (unsigned k = 0; k < m.mFaces[f].mNumIndices; ++k)
      if (m.mFaces[f].mIndices[k] != next++) return false;
  return next == m.mNumVertices;
}

struct EntryBuilder {
  std::vector<double> positions;  // local coordinates, 3 per vertex
  std::vector<std::vector<int>> polygons;
  std::map<long, int> stored_block;  // stored geometry -> first vertex of its block
  bool stored_order = true;
};

std::string format_of(const std::string& ext) {
  if (ext == ".fbx") return "FBX";
  if (ext == ".gltf") return "glTF";
  if (ext == ".glb") return "GLB";
  if (ext == ".dae") return "Collada";
  return "scene";
}

/// Appends assimp mesh m to the node's entry `b`: its vertices (from the stored geometry when it
/// matches, re-welded when assimp split them per corner, else as they are) and its polygons.
/// Counts the points and lines dropped and the meshes re-welded.
void add_assimp_mesh(const aiMesh& m, const std::vector<StoredPolygonMesh>& stored, bool splits_corners,
                     EntryBuilder& b, long& dropped, long& rewelded) {
  // vertex_of[i]: the entry vertex of assimp vertex i.
  std::vector<int> vertex_of(m.mNumVertices, -1);
  std::vector<int> stored_of;
  const long g = stored.empty() ? -1 : match_stored_polygons(m, stored, stored_of);
  if (g >= 0) {
    auto it = b.stored_block.find(g);
    int base;
    if (it != b.stored_block.end()) {
      base = it->second;
    } else {
      base = static_cast<int>(b.positions.size() / 3);
      b.stored_block[g] = base;
      const std::vector<double>& P = stored[static_cast<size_t>(g)].positions;
      b.positions.insert(b.positions.end(), P.begin(), P.end());
    }
    for (unsigned i = 0; i < m.mNumVertices; ++i)
      if (stored_of[i] >= 0) vertex_of[i] = base + stored_of[i];
  } else if (splits_corners && per_corner_layout(m) && m.mNumFaces > 0) {
    // Re-weld: bit-identical positions become one vertex, in order of first use.
    struct Key {
      float x, y, z;
      bool operator<(const Key& o) const { return std::memcmp(this, &o, sizeof(Key)) < 0; }
    };
    std::map<Key, int> seen;
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      Key key{m.mVertices[i].x, m.mVertices[i].y, m.mVertices[i].z};
      auto [it, fresh] = seen.emplace(key, static_cast<int>(b.positions.size() / 3));
      if (fresh) {
        b.positions.push_back(m.mVertices[i].x);
        b.positions.push_back(m.mVertices[i].y);
        b.positions.push_back(m.mVertices[i].z);
      }
      vertex_of[i] = it->second;
    }
    b.stored_order = false;
    ++rewelded;
  } else {
    const int base = static_cast<int>(b.positions.size() / 3);
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      b.positions.push_back(m.mVertices[i].x);
      b.positions.push_back(m.mVertices[i].y);
      b.positions.push_back(m.mVertices[i].z);
      vertex_of[i] = base + static_cast<int>(i);
    }
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices < 3) {
      ++dropped;
      continue;
    }
    std::vector<int> poly(face.mNumIndices);
    for (unsigned c = 0; c < face.mNumIndices; ++c) poly[c] = vertex_of[face.mIndices[c]];
    b.polygons.push_back(std::move(poly));
  }
}

/// The entry's mesh in scene coordinates (M: the node's world transform; a mirroring M keeps the
/// faces outward), triangles and quads as mesh.h keeps them; fails on non-finite or too large
/// positions.
Status entry_mesh(const EntryBuilder& b, const Eigen::Matrix4d& M, const std::string& path, const std::string& name,
                  Mesh& mesh) {
  const long nv = static_cast<long>(b.positions.size() / 3);
  mesh.V.resize(nv, 3);
  const Eigen::Matrix3d A = M.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = M.topRightCorner<3, 1>();
  for (long i = 0; i < nv; ++i) {
    const Eigen::Vector3d p(b.positions[3 * i], b.positions[3 * i + 1], b.positions[3 * i + 2]);
    mesh.V.row(i) = (A * p + t).transpose();
  }
  const bool mirror = A.determinant() < 0;
  long tris = 0, quads = 0;
  for (const auto& p : b.polygons) tris += static_cast<long>(p.size()) - 2, quads += p.size() == 4;
  mesh.F.resize(tris, 3);
  mesh.Q.resize(quads, 4);
  mesh.QF.resize(quads);
  long r = 0, q = 0;
  for (const auto& p : b.polygons) {
    if (p.size() == 4) {  // kept as a quad (mesh.h): (a, b, c), (a, c, d), reversed when mirrored
      const int a = p[0], bb = mirror ? p[3] : p[1], c = p[2], d = mirror ? p[1] : p[3];
      mesh.Q.row(q) << a, bb, c, d;
      mesh.QF(q++) = static_cast<int>(r);
      mesh.F.row(r++) << a, bb, c;
      mesh.F.row(r++) << a, c, d;
      continue;
    }
    for (size_t c = 1; c + 1 < p.size(); ++c, ++r) {
      mesh.F(r, 0) = p[0];
      mesh.F(r, 1) = mirror ? p[c + 1] : p[c];
      mesh.F(r, 2) = mirror ? p[c] : p[c + 1];
    }
  }
  mesh.polygon_count = static_cast<long>(b.polygons.size());
  mesh.triangulated = tris != mesh.polygon_count;
  for (const auto& p : b.polygons) mesh.large_polygons += p.size() > 4;
  if (!mesh.V.allFinite()) return Status::error(path + ": node '" + name + "' has non-finite vertex positions");
  int column = 0;  // finite, but too large to compute with (cagelab/value_limits.h)
  const long big = first_row_beyond(mesh.V, kMaxCoordinate, &column);
  if (big >= 0)
    return Status::error(
        path + ": node '" + name + "' " +
        too_large_text("vertex " + std::to_string(big + 1) + " coordinate", mesh.V(big, column), kMaxCoordinate));
  return Status::success();
}

/// Fails naming the face when a face of m refers past its vertices.
Status check_face_indices(const aiMesh& m, const std::string& path) {
  for (unsigned f = 0; f < m.mNumFaces; ++f)
    for (unsigned c = 0; c < m.mFaces[f].mNumIndices; ++c)
      if (m.mFaces[f].mIndices[c] >= m.mNumVertices)
        return Status::error(path + ": mesh '" + std::string(m.mName.C_Str()) + "' face " + std::to_string(f) +
                             " refers to vertex " + std::to_string(m.mFaces[f].mIndices[c]) + " of " +
                             std::to_string(m.mNumVertices));
  return Status::success();
}

/// The polygon meshes stored in an FBX or Collada file (assimp splits their vertices per corner),
/// or none with a warning in `warn` when they cannot be read.
std::vector<StoredPolygonMesh> read_stored_geometry(const std::string& path, const std::string& ext, Status& warn) {
  std::vector<StoredPolygonMesh> stored;
  if (ext != ".fbx" && ext != ".dae") return stored;
  std::string bytes;
  Status r = io_detail::read_file_to_string(path, bytes);
  if (r)
    r = ext == ".fbx" ? read_fbx_polygon_meshes(bytes, path, stored) : read_collada_polygon_meshes(bytes, path, stored);
  if (!r) {
    stored.clear();
    warn.warnings.push_back(path + ": cannot read the stored geometry (" + r.message +
                            "); vertices are re-welded in order of first use");
  }
  return stored;
}

}  // namespace

bool is_scene_file(const std::string& path) {
  const std::string ext = io_detail::lower_extension(path);
  return ext == ".fbx" || ext == ".gltf" || ext == ".glb" || ext == ".dae";
}

Status read_scene(const std::string& path, SceneFile& out) {
  Status s = io_detail::check_readable_file(path);
  if (!s) return s;
  const std::string ext = io_detail::lower_extension(path);
  if (!is_scene_file(path)) return Status::error(path + ": not a scene file (expected .fbx, .gltf, .glb or .dae)");

  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);  // no $AssimpFbx$ helper nodes
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  // No post-processing at all: every step that could touch vertices (join, split, sort, triangulate)
  // would break the vertex order that weight and animation files rely on.
  const aiScene* sc = importer.ReadFile(path, 0);
  if (!sc || !sc->mRootNode) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    return Status::error(path + ": cannot read the scene (" + why + ")");
  }

  // assimp's FBX and Collada importers split vertices per face corner: read the stored geometries
  // to undo it.
  Status warn;
  const std::vector<StoredPolygonMesh> stored = read_stored_geometry(path, ext, warn);
  const bool splits_corners = ext == ".fbx" || ext == ".dae";

  SceneFile scene;
  scene.path = path;
  scene.format = format_of(ext);
  scene.assimp_mesh_count = sc->mNumMeshes;
  long dropped = 0, rewelded = 0;
  Status failure;

  std::function<void(const aiNode*, const Eigen::Matrix4d&, int, const std::string&)> visit =
      [&](const aiNode* node, const Eigen::Matrix4d& parent, int depth, const std::string& parent_path) {
        if (!failure || depth > 1000) return;
        const Eigen::Matrix4d M = parent * to_eigen(node->mTransformation);
        std::string name = node->mName.C_Str();
        // assimp's FBX pivot helpers ("Character_$AssimpFbx$_Translation") stand for their model.
        const size_t helper = name.find("_$AssimpFbx$");
        if (helper != std::string::npos) name.erase(helper);
        const std::string node_path = parent_path.empty() ? name : parent_path + "/" + name;
        SceneNodeInfo ni;
        ni.name = name;
        ni.depth = depth;
        ni.mesh_count = static_cast<int>(node->mNumMeshes);
        const size_t node_index = scene.nodes.size();
        scene.nodes.push_back(ni);

        EntryBuilder b;
        std::string mesh_names;
        int meshes_used = 0;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
          if (node->mMeshes[k] >= sc->mNumMeshes) {
            failure = Status::error(path + ": node '" + name + "' refers to mesh " + std::to_string(node->mMeshes[k]) +
                                    " of " + std::to_string(sc->mNumMeshes));
            return;
          }
          const aiMesh& m = *sc->mMeshes[node->mMeshes[k]];
          failure = check_face_indices(m, path);
          if (!failure) return;
          mesh_names += (mesh_names.empty() ? "" : " + ") + std::string(m.mName.C_Str());
          ++meshes_used;
          add_assimp_mesh(m, stored, splits_corners, b, dropped, rewelded);
        }
        if (meshes_used > 0 && !b.polygons.empty()) {
          Mesh mesh;
          failure = entry_mesh(b, M, path, name, mesh);
          if (!failure) return;
          SceneMeshInfo info;
          info.node_name = name;
          info.mesh_name = mesh_names;
          info.node_path = node_path;
          info.vertices = mesh.vertex_count();
          info.faces = mesh.polygon_count;
          info.triangles = mesh.face_count();
          info.mesh_count = meshes_used;
          info.stored_order = b.stored_order;
          scene.nodes[node_index].entry = static_cast<long>(scene.meshes.size());
          scene.meshes.push_back(std::move(info));
          scene.geometry.push_back(std::move(mesh));
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], M, depth + 1, node_path);
      };
  visit(sc->mRootNode, Eigen::Matrix4d::Identity(), 0, "");
  if (!failure) return failure;
  if (scene.meshes.empty()) return Status::error(path + ": the scene holds no triangle mesh");
  if (rewelded > 0)
    warn.warnings.push_back(path + ": " + std::to_string(rewelded) +
                            " mesh(es) came back split per face corner and were re-welded: vertices are numbered in "
                            "order of first use by the faces, which may differ from the file's order");
  if (dropped > 0) warn.warnings.push_back(path + ": dropped " + std::to_string(dropped) + " points and lines");
  out = std::move(scene);
  return warn;
}

Status list_scene_meshes(const std::string& path, std::vector<SceneMeshInfo>& out) {
  SceneFile scene;
  Status s = read_scene(path, scene);
  if (!s) return s;
  out = scene.meshes;
  return s;
}

Status import_scene(const std::string& path, Mesh& character, Mesh& cage, const SceneChoice& choice,
                    const std::string& pick_hint) {
  SceneFile scene;
  Status s = read_scene(path, scene);
  if (!s) return s;
  long ch = -1, cg = -1;
  Status p = pick_scene_meshes(scene, choice, ch, cg);
  if (!p) return Status::error(p.message + pick_hint);
  character = std::move(scene.geometry[static_cast<size_t>(ch)]);
  cage = std::move(scene.geometry[static_cast<size_t>(cg)]);
  return s;
}

}  // namespace cagelab::app
