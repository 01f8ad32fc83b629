#pragma once
// Scene files holding a character and a cage: FBX, glTF / GLB and Collada, read through assimp.
//
//   SceneFile scene;
//   Status s = read_scene("walk.fbx", scene);          // every node with meshes, in world coordinates
//   long ch = -1, cg = -1;
//   s = pick_scene_meshes(scene, {}, ch, cg);          // nodes named Character and Cage (see below)
//   // or let the user pick from scene.meshes and pass SceneChoice{character_index, cage_index}
//
//   Status s = import_scene("walk.fbx", character, cage);   // both steps at once
//
// Vertex order. Weight and animation files index vertices, so each mesh keeps its vertices exactly in
// the order the file stores them: no assimp post-processing step runs (nothing joins, splits, sorts or
// triangulates), and polygons are split here into a fan from their first corner, as the OBJ reader
// does. assimp's FBX and Collada importers, however, emit one vertex per face corner (a cube's 8
// corners come back as 24 vertices, in order of first use). The stored vertices are recovered
// exactly: the file's own vertex and polygon arrays (FBX `Vertices` and `PolygonVertexIndex`, ASCII
// or binary; Collada <vertices> positions and the VERTEX indices of <p>) are read here and matched,
// polygon by polygon and corner by corner, with what assimp returned, so the stored order, count and
// positions (as the file writes them, in double precision) come back, vertices no polygon uses
// included. When that match fails the corners are re-welded: corners with bit-identical positions
// become one vertex, numbered in order of first use by the faces, and the Status carries a warning
// that the order may differ from the file's.
//
// Transforms. Each entry's vertices are in world coordinates: the node's transform multiplied by its
// ancestors' up to the root. A transform that mirrors (negative determinant) would turn the surface
// inside out, so the triangles' corner order is then reversed to keep them facing outward.
//
// A node holding several meshes is one entry: the meshes' vertices are appended in the node's mesh
// order (each mesh's faces index its own block). Points and lines (faces of fewer than three corners)
// are dropped with a warning.
#include <iosfwd>
#include <string>
#include <vector>

#include "cagelab/mesh.h"
#include "cagelab/status.h"

namespace cagelab::app {

/// True for the extensions read through assimp: .fbx .gltf .glb .dae (any case).
bool is_scene_file(const std::string& path);

/// One pickable entry of a scene: a node that holds one or more meshes.
struct SceneMeshInfo {
  std::string node_name;  ///< as stored (may be empty)
  std::string mesh_name;  ///< the node's mesh names, joined with " + " when it has several
  std::string node_path;  ///< node names from the root, joined with '/'
  long vertices = 0;      ///< as stored in the file
  long faces = 0;         ///< polygons (three corners or more) as stored
  long triangles = 0;     ///< after the fan split
  int mesh_count = 0;     ///< assimp meshes merged into this entry
  /// False when the importer had split the vertices per face corner and the file's order could not be
  /// recovered (the vertices are then numbered in order of first use).
  bool stored_order = true;
};

/// One node of the scene's hierarchy, for listings.
struct SceneNodeInfo {
  std::string name;
  int depth = 0;       ///< 0 for the root
  int mesh_count = 0;  ///< meshes attached to this node
  long entry = -1;     ///< index into SceneFile::meshes, or -1 for a node without meshes
};

/// A scene read from a file: every node with meshes, as a world-space triangle mesh.
struct SceneFile {
  std::string path;
  std::string format;                 ///< "FBX", "glTF", "GLB" or "Collada"
  std::vector<SceneMeshInfo> meshes;  ///< in depth-first node order
  std::vector<Mesh> geometry;         ///< parallel to meshes
  std::vector<SceneNodeInfo> nodes;   ///< depth-first, the root first
  long assimp_mesh_count = 0;         ///< meshes in the file (several nodes may share one)
};

/// Reads a scene. Fails, leaving `out` untouched, with a message naming the file when it is missing,
/// when assimp rejects it, or when it holds no triangle mesh. Warnings (re-welded vertices, dropped
/// points and lines) come back in the Status.
Status read_scene(const std::string& path, SceneFile& out);

/// Which entries of SceneFile::meshes to use; -1 picks by name.
struct SceneChoice {
  long character = -1;
  long cage = -1;
};

/// Picks the character and the cage, as indices into scene.meshes. By name: the cage is the node
/// named exactly `Cage`, else the one named `cage` in any case, else the one whose name contains
/// "cage" in any case; the character is the node named `Character` (exactly, else in any case), else
/// the entry with the most vertices other than the cage. An index in `choice` overrides the name rule
/// for that mesh. Fails, naming the file and listing its meshes, when a name matches no entry or
/// several, when an index is out of range, or when both would be the same entry.
Status pick_scene_meshes(const SceneFile& scene, const SceneChoice& choice, long& character, long& cage);

/// The pickable meshes of a file (read_scene + its meshes).
Status list_scene_meshes(const std::string& path, std::vector<SceneMeshInfo>& out);

/// Reads a scene file and returns its character and cage (see pick_scene_meshes). On failure both
/// meshes are left untouched; when the names are missing the message lists the meshes, and
/// list_scene_meshes gives them for the user to pick; `pick_hint` is appended to that message.
Status import_scene(const std::string& path, Mesh& character, Mesh& cage, const SceneChoice& choice = {},
                    const std::string& pick_hint = "");

/// Prints the nodes, meshes and counts of a scene read from `path` (read_scene) and which entries would
/// be the character and the cage.
void print_scene_info(const std::string& path, const SceneFile& scene, std::ostream& out);

/// Writes a scene of two nodes, `Character` and `Cage` (or the names given), each holding its mesh,
/// through assimp's exporter, atomically: .fbx as ASCII FBX 7.5 (assimp 5.2's binary FBX files are
/// rejected by its own importer; ASCII FBX stores coordinates with 6 decimals), .glb as binary glTF 2,
/// .dae as Collada.
Status write_scene_file(const std::string& path, const Mesh& character, const Mesh& cage,
                        const std::string& character_name = "Character", const std::string& cage_name = "Cage");

// ---- lower level: the polygon meshes FBX and Collada files store ----

/// One polygon mesh as a file stores it: positions (3 per vertex, in file order) and polygons.
struct StoredPolygonMesh {
  std::vector<double> positions;   ///< x y z per vertex
  std::vector<int> corners;        ///< vertex index of every polygon corner, polygon after polygon
  std::vector<int> polygon_sizes;  ///< corners per polygon
};

/// Reads every geometry (a node with `Vertices` and `PolygonVertexIndex`) of an FBX file held in
/// `bytes`, ASCII or binary (zlib-compressed arrays included). `name` is used in messages. Fails on a
/// malformed file; geometries whose indices are out of range are skipped.
Status read_fbx_polygon_meshes(const std::string& bytes, const std::string& name, std::vector<StoredPolygonMesh>& out);

/// Reads every <mesh> of a Collada file held in `bytes`: the positions of its <vertices> and the
/// corners of its <triangles>, <polylist> and <polygons> elements, in file order. Fails on malformed
/// XML; meshes it cannot follow (lines only, unusual layouts) are skipped.
Status read_collada_polygon_meshes(const std::string& bytes, const std::string& name,
                                   std::vector<StoredPolygonMesh>& out);

}  // namespace cagelab::app
