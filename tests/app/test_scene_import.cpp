// Scene files through assimp: fixtures are written at test time from the project's OBJs (and small
// meshes made here) with assimp's exporter, read back, and compared with the source vertex by vertex.
#include <assimp/scene.h>
#include <zlib.h>

#include <assimp/Exporter.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "app/io/scene_import.h"
#include "app/cli/options.h"
#include "cagelab/io/read_obj.h"
#include "test_util.h"

using namespace cagelab;
using namespace cagelab::app;
namespace fs = std::filesystem;
using cagelab_test::TempDir;

namespace {

Mesh load_obj(const std::string& path) {
  Mesh m;
  const Status s = read_obj(path, m);
  INFO(s.message);
  REQUIRE(s.ok);
  return m;
}

using cagelab_test::max_abs;

/// A closed cube, 8 vertices in a deliberately scrambled order, 6 quads (outward, counter-clockwise).
Mesh quad_cube(double size = 1.0) {
  Mesh m;
  m.V.resize(8, 3);
  // Stored order: not the order in which the faces first use the vertices.
  const int corner_of[8] = {5, 2, 7, 0, 3, 6, 1, 4};
  for (int i = 0; i < 8; ++i) {
    const int c = corner_of[i];
    m.V.row(i) << size * (c & 1), size * ((c >> 1) & 1), size * ((c >> 2) & 1);
  }
  int slot[8];
  for (int i = 0; i < 8; ++i) slot[corner_of[i]] = i;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.F.resize(12, 3);
  for (int q = 0; q < 6; ++q) {
    const int a = slot[quads[q][0]], b = slot[quads[q][1]], c = slot[quads[q][2]], d = slot[quads[q][3]];
    m.F.row(2 * q) << a, b, c;
    m.F.row(2 * q + 1) << a, c, d;
  }
  return m;
}

Mesh tetra(double scale, double dx) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << dx, 0, 0, dx + scale, 0, 0, dx, scale, 0, dx, 0, scale;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

/// A node of a scene written by write_test_scene.
struct TestNode {
  std::string name;
  int parent = -1;  ///< index of an earlier node, -1 = child of the root
  aiMatrix4x4 transform;
  std::vector<Mesh> meshes;
  bool quads = false;  ///< write each pair of triangles (a b c, a c d) as one quad
};

aiMesh* make_ai_mesh(const Mesh& m, const std::string& name, bool quads) {
  auto* a = new aiMesh;
  a->mName = name;
  a->mMaterialIndex = 0;
  a->mPrimitiveTypes = quads ? aiPrimitiveType_POLYGON : aiPrimitiveType_TRIANGLE;
  a->mNumVertices = static_cast<unsigned>(m.V.rows());
  a->mVertices = new aiVector3D[a->mNumVertices];
  for (unsigned i = 0; i < a->mNumVertices; ++i)
    a->mVertices[i] = aiVector3D(float(m.V(i, 0)), float(m.V(i, 1)), float(m.V(i, 2)));
  const unsigned nf = static_cast<unsigned>(quads ? m.F.rows() / 2 : m.F.rows());
  a->mNumFaces = nf;
  a->mFaces = new aiFace[nf];
  for (unsigned f = 0; f < nf; ++f) {
    aiFace& face = a->mFaces[f];
    if (quads) {
      face.mNumIndices = 4;
      face.mIndices = new unsigned[4]{unsigned(m.F(2 * f, 0)), unsigned(m.F(2 * f, 1)), unsigned(m.F(2 * f, 2)),
                                      unsigned(m.F(2 * f + 1, 2))};
    } else {
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3]{unsigned(m.F(f, 0)), unsigned(m.F(f, 1)), unsigned(m.F(f, 2))};
    }
  }
  return a;
}

void write_test_scene(const std::string& path, const char* format, const std::vector<TestNode>& nodes) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("Root");
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial;
  std::vector<aiMesh*> meshes;
  std::vector<aiNode*> made;
  std::vector<std::vector<aiNode*>> kids(nodes.size() + 1);
  for (size_t i = 0; i < nodes.size(); ++i) {
    auto* n = new aiNode(nodes[i].name);
    n->mTransformation = nodes[i].transform;
    n->mNumMeshes = static_cast<unsigned>(nodes[i].meshes.size());
    n->mMeshes = n->mNumMeshes ? new unsigned[n->mNumMeshes] : nullptr;
    for (size_t k = 0; k < nodes[i].meshes.size(); ++k) {
      n->mMeshes[k] = static_cast<unsigned>(meshes.size());
      meshes.push_back(make_ai_mesh(nodes[i].meshes[k], nodes[i].name + "_mesh" + std::to_string(k), nodes[i].quads));
    }
    made.push_back(n);
    kids[static_cast<size_t>(nodes[i].parent + 1)].push_back(n);
  }
  auto attach = [&](aiNode* parent, std::vector<aiNode*>& children) {
    parent->mNumChildren = static_cast<unsigned>(children.size());
    parent->mChildren = children.empty() ? nullptr : new aiNode*[children.size()];
    for (size_t c = 0; c < children.size(); ++c) {
      parent->mChildren[c] = children[c];
      children[c]->mParent = parent;
    }
  };
  attach(scene->mRootNode, kids[0]);
  for (size_t i = 0; i < nodes.size(); ++i) attach(made[i], kids[i + 1]);
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), scene->mMeshes);
  Assimp::Exporter ex;
  INFO(path);
  REQUIRE(ex.Export(scene.get(), format, path) == AI_SUCCESS);
}

void require_same_faces(const Mesh& got, const Mesh& want) {
  REQUIRE(got.F.rows() == want.F.rows());
  CHECK(got.F == want.F);
}

/// Positions equal row by row (so in the same order) within `tol`.
void require_same_vertices(const Mesh& got, const Mesh& want, double tol) {
  REQUIRE(got.V.rows() == want.V.rows());
  const double err = (got.V - want.V).cwiseAbs().maxCoeff();
  INFO("largest coordinate difference " << err << ", tolerance " << tol);
  CHECK(err <= tol);
}

}  // namespace

TEST_CASE("FBX made from the default scene's OBJs keeps the stored vertex order", "[io][app]") {
  const Mesh character = load_obj(std::string(CAGELAB_ASSETS) + "/character.obj");
  const Mesh cage = load_obj(std::string(CAGELAB_ASSETS) + "/cage.obj");
  TempDir dir;
  const std::string path = dir.file("scene.fbx");
  Status s = write_scene_file(path, character, cage);
  INFO(s.message);
  REQUIRE(s.ok);

  SceneFile scene;
  s = read_scene(path, scene);
  INFO(s.message);
  REQUIRE(s.ok);
  CHECK(s.warnings.empty());  // nothing had to be re-welded
  CHECK(scene.format == "FBX");
  REQUIRE(scene.meshes.size() == 2);
  for (const SceneMeshInfo& m : scene.meshes) CHECK(m.stored_order);

  Mesh ch, cg;
  s = import_scene(path, ch, cg);
  REQUIRE(s.ok);
  // The ASCII FBX writer prints coordinates with 6 decimals (after a conversion to float): each
  // coordinate is within half a unit of the 6th decimal plus one float rounding of the OBJ's.
  const double tol_ch = 0.5e-6 + 1.2e-7 * max_abs(character.V);
  const double tol_cg = 0.5e-6 + 1.2e-7 * max_abs(cage.V);
  require_same_vertices(ch, character, tol_ch);
  require_same_vertices(cg, cage, tol_cg);
  require_same_faces(ch, character);
  require_same_faces(cg, cage);
  CHECK_FALSE(ch.triangulated);
  CHECK(ch.polygon_count == character.face_count());

  // What assimp itself returns: one vertex per face corner, which the importer undid.
  std::vector<StoredPolygonMesh> stored;
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  REQUIRE(read_fbx_polygon_meshes(bytes, path, stored).ok);
  REQUIRE(stored.size() == 2);
  CHECK(stored[0].positions.size() == 3 * size_t(character.vertex_count()));
  CHECK(stored[0].corners.size() == 3 * size_t(character.face_count()));
}

TEST_CASE("FBX quads: stored order of a scrambled cube, fan split, polygon count", "[io][app]") {
  TempDir dir;
  const Mesh cube = quad_cube(2.0);
  const Mesh inner = tetra(0.5, 0.5);
  TestNode cage{"Cage", -1, aiMatrix4x4(), {cube}, true};
  TestNode character{"Character", -1, aiMatrix4x4(), {inner}, false};
  const std::string path = dir.file("quads.fbx");
  write_test_scene(path, "fbxa", {character, cage});
  Mesh ch, cg;
  const Status s = import_scene(path, ch, cg);
  INFO(s.message);
  REQUIRE(s.ok);
  CHECK(s.warnings.empty());
  require_same_vertices(cg, cube, 1e-6 * max_abs(cube.V));
  require_same_faces(cg, cube);  // the fan a b c, a c d of each quad
  CHECK(cg.triangulated);
  CHECK(cg.polygon_count == 6);
  require_same_vertices(ch, inner, 1e-6);
  require_same_faces(ch, inner);
}

TEST_CASE("binary FBX geometry: assimp's binary output and a compressed file made here", "[io][app]") {
  // assimp 5.2 cannot import the binary FBX files it writes, but their geometry arrays are well
  // formed: they must read the same as the ASCII file of the same scene.
  TempDir dir;
  const Mesh cube = quad_cube(1.5);
  TestNode cage{"Cage", -1, aiMatrix4x4(), {cube}, true};
  write_test_scene(dir.file("b.fbx"), "fbx", {cage});
  write_test_scene(dir.file("a.fbx"), "fbxa", {cage});
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  std::vector<StoredPolygonMesh> bin, txt;
  Status s = read_fbx_polygon_meshes(slurp(dir.file("b.fbx")), "b.fbx", bin);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(read_fbx_polygon_meshes(slurp(dir.file("a.fbx")), "a.fbx", txt).ok);
  REQUIRE(bin.size() == 1);
  REQUIRE(txt.size() == 1);
  CHECK(bin[0].corners == txt[0].corners);
  CHECK(bin[0].polygon_sizes == std::vector<int>(6, 4));
  REQUIRE(bin[0].positions.size() == 24);
  for (size_t i = 0; i < 24; ++i) CHECK(bin[0].positions[i] == Approx(txt[0].positions[i]).margin(1e-6));

  // A hand-made FBX 7.4 file (32-bit offsets) with zlib-compressed arrays.
  const std::vector<double> P = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.5, 1.0 / 3.0};
  const std::vector<int32_t> I = {0, 2, ~1, 0, 1, ~3, 0, 3, 1, ~2};
  auto le32 = [](std::string& b, uint32_t v) {
    for (int k = 0; k < 4; ++k) b += char((v >> (8 * k)) & 0xff);
  };
  auto array_prop = [&](char type, const void* data, size_t count, size_t elem) {
    std::vector<unsigned char> z(compressBound(uLong(count * elem)));
    uLongf zlen = uLongf(z.size());
    REQUIRE(compress(z.data(), &zlen, static_cast<const Bytef*>(data), uLong(count * elem)) == Z_OK);
    std::string p(1, type);
    le32(p, uint32_t(count));
    le32(p, 1);
    le32(p, uint32_t(zlen));
    p.append(reinterpret_cast<const char*>(z.data()), zlen);
    return p;
  };
  // node(start offset, name, properties, children) -> record bytes
  std::function<std::string(size_t, const std::string&, const std::string&, int,
                            const std::vector<std::function<std::string(size_t)>>&)>
      node = [&](size_t start, const std::string& name, const std::string& props, int nprops,
                 const std::vector<std::function<std::string(size_t)>>& children) {
        std::string body = name + props;
        std::string kids;
        for (const auto& c : children) kids += c(start + 13 + body.size() + kids.size());
        if (!children.empty()) kids += std::string(13, '\0');
        std::string rec;
        le32(rec, uint32_t(start + 13 + body.size() + kids.size()));
        le32(rec, uint32_t(nprops));
        le32(rec, uint32_t(props.size()));
        rec += char(name.size());
        return rec + body + kids;
      };
  const std::string pv = array_prop('d', P.data(), P.size(), 8), pi = array_prop('i', I.data(), I.size(), 4);
  std::string file = std::string("Kaydara FBX Binary  ") + '\0' + '\x1a' + '\0';
  le32(file, 7400);
  file += node(file.size(), "Objects", "", 0, {[&](size_t at) {
                 return node(at, "Geometry", "", 0,
                             {[&](size_t a2) { return node(a2, "Vertices", pv, 1, {}); },
                              [&](size_t a2) { return node(a2, "PolygonVertexIndex", pi, 1, {}); }});
               }});
  file += std::string(13, '\0');
  std::vector<StoredPolygonMesh> hand;
  s = read_fbx_polygon_meshes(file, "hand.fbx", hand);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(hand.size() == 1);
  CHECK(hand[0].positions == P);
  CHECK(hand[0].corners == std::vector<int>({0, 2, 1, 0, 1, 3, 0, 3, 1, 2}));
  CHECK(hand[0].polygon_sizes == std::vector<int>({3, 3, 4}));

  // Truncated: a clear error, no crash.
  std::vector<StoredPolygonMesh> none;
  CHECK_FALSE(read_fbx_polygon_meshes(file.substr(0, 60), "cut.fbx", none).ok);
}

TEST_CASE("glTF and GLB keep the stored order at float precision", "[io][app]") {
  const Mesh cage = load_obj(std::string(CAGELAB_ASSETS) + "/cage.obj");
  const Mesh cube = quad_cube(0.2);
  TempDir dir;
  TestNode c{"Cage", -1, aiMatrix4x4(), {cage}, false};
  TestNode ch{"Character", -1, aiMatrix4x4(), {cube}, false};
  for (const char* fmt : {"glb2", "gltf2"}) {
    const std::string path = dir.file(std::string("s.") + (std::string(fmt) == "glb2" ? "glb" : "gltf"));
    write_test_scene(path, fmt, {c, ch});
    Mesh got_ch, got_cg;
    const Status s = import_scene(path, got_ch, got_cg);
    INFO(path << ": " << s.message);
    REQUIRE(s.ok);
    CHECK(s.warnings.empty());
    require_same_vertices(got_cg, cage, 1.2e-7 * max_abs(cage.V));  // glTF stores float
    require_same_faces(got_cg, cage);
    require_same_vertices(got_ch, cube, 1.2e-7 * max_abs(cube.V));
    require_same_faces(got_ch, cube);
  }
}

TEST_CASE("Collada keeps the stored vertex order", "[io][app]") {
  const Mesh cage = load_obj(std::string(CAGELAB_ASSETS) + "/cage.obj");
  const Mesh cube = quad_cube(0.3);
  TempDir dir;
  const std::string path = dir.file("s.dae");
  REQUIRE(write_scene_file(path, cube, cage).ok);
  Mesh ch, cg;
  Status s = import_scene(path, ch, cg);
  INFO(s.message);
  REQUIRE(s.ok);
  CHECK(s.warnings.empty());
  // Collada stores float coordinates with 9 significant digits: exact floats.
  require_same_vertices(cg, cage, 1.2e-7 * max_abs(cage.V));
  require_same_faces(cg, cage);
  require_same_vertices(ch, cube, 1.2e-7 * max_abs(cube.V));
  require_same_faces(ch, cube);

  // Quads too.
  write_test_scene(dir.file("q.dae"), "collada",
                   {{"Cage", -1, {}, {cube}, true}, {"Character", -1, {}, {tetra(0.1, 0.1)}}});
  s = import_scene(dir.file("q.dae"), ch, cg);
  INFO(s.message);
  REQUIRE(s.ok);
  require_same_vertices(cg, cube, 1.2e-7 * max_abs(cube.V));
  require_same_faces(cg, cube);
  CHECK(cg.polygon_count == 6);
}

TEST_CASE("Collada geometry with empty polygons or negative indices is not used to match vertices", "[io][app]") {
  const auto document = [](const std::string& vcount, const std::string& p) {
    return "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry id=\"g\"><mesh>"
           "<source id=\"p\"><float_array id=\"pa\" count=\"12\">0 0 0 1 0 0 1 1 0 0 1 0</float_array></source>"
           "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
           "<polylist count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>" +
           vcount + "</vcount><p>" + p + "</p></polylist></mesh></geometry></library_geometries></COLLADA>";
  };
  std::vector<StoredPolygonMesh> out;
  REQUIRE(read_collada_polygon_meshes(document("3 3", "0 1 2 0 2 3"), "ok.dae", out).ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].polygon_sizes == std::vector<int>{3, 3});
  for (const char* bad_vcount : {"3 0", "3 -3"}) {
    out.clear();
    REQUIRE(read_collada_polygon_meshes(document(bad_vcount, "0 1 2 0 2 3"), "bad.dae", out).ok);
    CHECK(out.empty());
  }
  out.clear();
  REQUIRE(read_collada_polygon_meshes(document("3 3", "0 1 2 0 -2 3"), "bad.dae", out).ok);
  CHECK(out.empty());
}

TEST_CASE("corners the stored geometry cannot explain are re-welded in order of first use, with a warning",
          "[io][app]") {
  // Triangle strips are not followed by the stored-geometry reader: assimp's per-corner vertices are
  // re-welded, numbered in the order the faces first use them (3, 1, 2, 0 here).
  TempDir dir;
  const std::string path = dir.file("strip.dae");
  {
    std::ofstream out(path);
    out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos"><float_array id="g-pos-array" count="12">0 0 0 1 0 0 0 1 0 0 0 1</float_array>
        <technique_common><accessor source="#g-pos-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
      <tristrips count="1"><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>3 1 2 0</p></tristrips>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="Strip" name="Strip">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  }
  SceneFile scene;
  const Status s = read_scene(path, scene);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(scene.meshes.size() == 1);
  REQUIRE_FALSE(s.warnings.empty());
  CHECK(s.warnings[0].find("re-welded") != std::string::npos);
  CHECK_FALSE(scene.meshes[0].stored_order);
  const Mesh& m = scene.geometry[0];
  REQUIRE(m.vertex_count() == 4);
  CHECK(m.face_count() == 2);
  Eigen::MatrixXd want(4, 3);
  want << 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 0;
  CHECK(m.V == want);
}

TEST_CASE("files assimp rejects fail with the file's name and change nothing", "[io][app]") {
  TempDir dir;
  const std::string path = dir.file("garbage.fbx");
  {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(char((i * 7919 + 13) & 0xff));
  }
  Mesh ch = tetra(1, 0), cg = quad_cube();
  const Mesh ch0 = ch, cg0 = cg;
  Status s = import_scene(path, ch, cg);
  REQUIRE_FALSE(s.ok);
  CHECK(s.message.find(path) != std::string::npos);
  CHECK(ch.V == ch0.V);
  CHECK(cg.V == cg0.V);
  CHECK(cg.F == cg0.F);

  s = import_scene(dir.file("missing.glb"), ch, cg);
  REQUIRE_FALSE(s.ok);
  CHECK(s.message.find("missing.glb") != std::string::npos);

  SceneInput in;
  in.fbx = path;
  s = read_scene_input(in, ch, cg);
  CHECK_FALSE(s.ok);
  CHECK(ch.V == ch0.V);
  SceneFile scene;
  CHECK_FALSE(read_scene(path, scene).ok);
}

TEST_CASE("name rules: exact, any case, contains cage, largest other mesh, choice by index", "[io][app]") {
  TempDir dir;
  const Mesh big = quad_cube(1.0), small = tetra(0.3, 0.1), cage = tetra(3.0, -1.0);
  auto read = [&](const std::string& name, const std::vector<TestNode>& nodes, SceneFile& scene) {
    write_test_scene(dir.file(name), "glb2", nodes);
    const Status s = read_scene(dir.file(name), scene);
    INFO(s.message);
    REQUIRE(s.ok);
  };
  long ch = -1, cg = -1;
  SECTION("any case") {
    SceneFile s;
    read("a.glb", {{"CHARACTER", -1, {}, {small}}, {"big", -1, {}, {big}}, {"cage", -1, {}, {cage}}}, s);
    REQUIRE(pick_scene_meshes(s, {}, ch, cg).ok);
    CHECK(s.meshes[size_t(ch)].node_name == "CHARACTER");
    CHECK(s.meshes[size_t(cg)].node_name == "cage");
  }
  SECTION("exact name before any case") {
    SceneFile s;
    read("b.glb", {{"cage", -1, {}, {big}}, {"Cage", -1, {}, {cage}}, {"Character", -1, {}, {small}}}, s);
    REQUIRE(pick_scene_meshes(s, {}, ch, cg).ok);
    CHECK(s.meshes[size_t(cg)].node_name == "Cage");
  }
  SECTION("contains cage; the character is the largest other mesh") {
    SceneFile s;
    read("c.glb", {{"hat", -1, {}, {small}}, {"body", -1, {}, {big}}, {"the_CAGE_01", -1, {}, {cage}}}, s);
    REQUIRE(pick_scene_meshes(s, {}, ch, cg).ok);
    CHECK(s.meshes[size_t(cg)].node_name == "the_CAGE_01");
    CHECK(s.meshes[size_t(ch)].node_name == "body");
  }
  SECTION("no names: an error listing the meshes, then a choice by index") {
    SceneFile s;
    read("d.glb", {{"A", -1, {}, {small}}, {"B", -1, {}, {cage}}}, s);
    const Status p = pick_scene_meshes(s, {}, ch, cg);
    REQUIRE_FALSE(p.ok);
    CHECK(p.message.find("'A'") != std::string::npos);
    CHECK(p.message.find("'B'") != std::string::npos);
    std::vector<SceneMeshInfo> list;
    REQUIRE(list_scene_meshes(dir.file("d.glb"), list).ok);
    REQUIRE(list.size() == 2);
    CHECK(list[0].node_name == "A");
    CHECK(list[0].vertices == 4);
    CHECK(list[0].faces == 4);
    Mesh mc, mg;
    REQUIRE(import_scene(dir.file("d.glb"), mc, mg, SceneChoice{0, 1}).ok);
    CHECK((mc.V - small.V).cwiseAbs().maxCoeff() <= 1e-6);
    CHECK((mg.V - cage.V).cwiseAbs().maxCoeff() <= 1e-6);
    CHECK_FALSE(import_scene(dir.file("d.glb"), mc, mg, SceneChoice{1, 1}).ok);
    CHECK_FALSE(import_scene(dir.file("d.glb"), mc, mg, SceneChoice{0, 7}).ok);
    SceneInput in;
    in.fbx = dir.file("d.glb");
    in.fbx_character = 0;
    in.fbx_cage = 1;
    REQUIRE(read_scene_input(in, mc, mg).ok);
    CHECK((mg.V - cage.V).cwiseAbs().maxCoeff() <= 1e-6);
  }
  SECTION("two nodes containing cage are ambiguous") {
    SceneFile s;
    read("e.glb", {{"Character", -1, {}, {small}}, {"cage_a", -1, {}, {cage}}, {"cage_b", -1, {}, {big}}}, s);
    const Status p = pick_scene_meshes(s, {}, ch, cg);
    REQUIRE_FALSE(p.ok);
    CHECK(p.message.find("cage_a") != std::string::npos);
  }
}

TEST_CASE("global transforms, mirrored nodes and nodes with several meshes", "[io][app]") {
  TempDir dir;
  const Mesh a = tetra(1.0, 0.0), b = tetra(0.5, 2.0), cage = quad_cube(4.0);
  aiMatrix4x4 shift, scale, mirror;
  aiMatrix4x4::Translation(aiVector3D(1, 2, 3), shift);
  aiMatrix4x4::Scaling(aiVector3D(2, 2, 2), scale);
  aiMatrix4x4::Scaling(aiVector3D(-1, 1, 1), mirror);
  // Rig (shift) -> Character (scale; two meshes, merged in order); Cage mirrored. FBX gives each
  // model one geometry (assimp's FBX writer turns a node's second mesh into a child node), so there
  // the character has one mesh.
  for (const char* ext : {"glb", "dae", "fbx"}) {
    const bool fbx = std::string(ext) == "fbx";
    std::vector<Mesh> parts = {a};
    if (!fbx) parts.push_back(b);
    const std::vector<TestNode> nodes = {
        {"Rig", -1, shift, {}}, {"Character", 0, scale, parts}, {"Cage", -1, mirror, {cage}}};
    const std::string path = dir.file(std::string("t.") + ext);
    write_test_scene(path, fbx ? "fbxa" : std::string(ext) == "glb" ? "glb2" : "collada", nodes);
    SceneFile scene;
    const Status s = read_scene(path, scene);
    INFO(path << ": " << s.message);
    REQUIRE(s.ok);
    CHECK(s.warnings.empty());
    long ch = -1, cg = -1;
    REQUIRE(pick_scene_meshes(scene, {}, ch, cg).ok);
    const Mesh& m = scene.geometry[size_t(ch)];
    CHECK(scene.meshes[size_t(ch)].mesh_count == long(parts.size()));
    REQUIRE(m.vertex_count() == 4 * long(parts.size()));
    REQUIRE(m.face_count() == 4 * long(parts.size()));
    for (long i = 0; i < m.vertex_count(); ++i) {
      const Eigen::RowVector3d src = i < 4 ? a.V.row(i) : b.V.row(i - 4);
      const Eigen::RowVector3d want = 2.0 * src + Eigen::RowVector3d(1, 2, 3);
      CHECK((m.V.row(i) - want).norm() <= 1e-5);
    }
    CHECK(m.F.topRows(4) == a.F);
    if (!fbx) CHECK(m.F.bottomRows(4) == (b.F.array() + 4).matrix());
    // Mirrored: positions mirrored, triangle corners reversed so the cage still faces outward.
    const Mesh& c = scene.geometry[size_t(cg)];
    REQUIRE(c.vertex_count() == 8);
    for (long i = 0; i < 8; ++i)
      CHECK((c.V.row(i) - Eigen::RowVector3d(-cage.V(i, 0), cage.V(i, 1), cage.V(i, 2))).norm() <= 1e-5);
    for (long f = 0; f < 12; ++f) {
      CHECK(c.F(f, 0) == cage.F(f, 0));
      CHECK(c.F(f, 1) == cage.F(f, 2));
      CHECK(c.F(f, 2) == cage.F(f, 1));
    }
  }
}

TEST_CASE("print_scene_info lists nodes, meshes and the picks", "[io][app]") {
  TempDir dir;
  write_test_scene(dir.file("i.glb"), "glb2",
                   {{"Rig", -1, {}, {}}, {"Character", 0, {}, {tetra(1, 0)}}, {"Cage", -1, {}, {quad_cube(3)}}});
  SceneFile scene;
  REQUIRE(read_scene(dir.file("i.glb"), scene).ok);
  std::ostringstream out;
  print_scene_info(dir.file("i.glb"), scene, out);
  const std::string text = out.str();
  INFO(text);
  CHECK(text.find("Rig") != std::string::npos);
  CHECK(text.find("Root/Rig/Character") != std::string::npos);
  CHECK(text.find("4 vertices, 4 faces") != std::string::npos);
  CHECK(text.find("8 vertices, 12 faces") != std::string::npos);
  CHECK(text.find("character: [0] Character") != std::string::npos);
  CHECK(text.find("cage: [1] Cage") != std::string::npos);
  CHECK(is_scene_file("A.FBX"));
  CHECK(is_scene_file("x.Glb"));
  CHECK(is_scene_file("x.gltf"));
  CHECK(is_scene_file("x.dae"));
  CHECK_FALSE(is_scene_file("x.obj"));
}

TEST_CASE("ASCII FBX geometry: FBX 6 arrays across lines, odd properties, malformed files", "[io][app]") {
  const std::string fbx6 = R"(; FBX 6.1.0 project file
FBXHeaderExtension:  {
	FBXVersion: 6100
}
Objects:  {
	Model: "Model::Cage", "Mesh" {
		Vertices: 0,0,0,1,0,0,
		 0,1,0,0.25,0.5,1e-3
		PolygonVertexIndex: 0,2,-2,0,1,-4
		Shading: T
		Culling: "CullingOff"
	}
	Video: "Video::x", "Clip" {
		Content: , "QUJD"
	}
}
)";
  std::vector<StoredPolygonMesh> got;
  Status s = read_fbx_polygon_meshes(fbx6, "old.fbx", got);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(got.size() == 1);
  CHECK(got[0].positions == std::vector<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.5, 1e-3}));
  CHECK(got[0].corners == std::vector<int>({0, 2, 1, 0, 1, 3}));
  CHECK(got[0].polygon_sizes == std::vector<int>({3, 3}));

  // Indices out of range: the geometry is skipped, not an error.
  std::string bad_index = fbx6;
  bad_index.replace(bad_index.find("0,1,-4"), 6, "0,9,-4");
  REQUIRE(read_fbx_polygon_meshes(bad_index, "idx.fbx", got).ok);
  CHECK(got.empty());

  // Unbalanced braces and bad numbers: an error naming the file and line.
  s = read_fbx_polygon_meshes(fbx6.substr(0, fbx6.rfind('}')), "cut.fbx", got);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("cut.fbx:") == 0);
  std::string bad_number = fbx6;
  bad_number.replace(bad_number.find("0.25"), 4, "0.2x");
  s = read_fbx_polygon_meshes(bad_number, "num.fbx", got);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("num.fbx:8:") == 0);
}
