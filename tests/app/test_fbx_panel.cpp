// The FBX importer panel's logic, headless: scene files are written at test time from the project's
// OBJs with assimp's ASCII FBX exporter (write_scene_file), read on the worker thread, and imported into
// the document as one undoable change; unnamed meshes wait for a pick; a bad file changes nothing.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "app/app_test_util.h"
#include "app/state/commands.h"
#include "app/state/fbx_importer_state.h"
#include "app/io/gltf_export.h"
#include "app/io/scene_import.h"
#include "app/state/cage_gen_state.h"

using namespace cagelab;
using namespace cagelab::app;

namespace {

/// The default scene's meshes (to write scene files from) and a document holding it, clean (the state
/// a user imports over).
struct Fixture {
  Mesh character, cage;
  std::string dir;
  AppState s;
  Fixture() {
    const auto& d = cagelab_test::default_scene();
    character = *d.character;
    cage = *d.cage;
    dir = cagelab_test::temp_folder("fbx_panel");
    cagelab_test::open_default_scene(s);
    s.dirty = false;
  }
  ~Fixture() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& character_node, const std::string& cage_node) const {
    const std::string path = dir + "/" + name;
    const Status st = write_scene_file(path, character, cage, character_node, cage_node);
    INFO(st.message);
    REQUIRE(st.ok);
    return path;
  }
};

/// Same vertices in the same order, within the ASCII FBX writer's 6 decimals (after a float rounding).
void require_same_vertices(const Mesh& got, const Mesh& want) {
  REQUIRE(got.V.rows() == want.V.rows());
  const double tol = 0.5e-6 + 1.2e-7 * want.V.cwiseAbs().maxCoeff();
  const double err = (got.V - want.V).cwiseAbs().maxCoeff();
  INFO("largest coordinate difference " << err << ", tolerance " << tol);
  CHECK(err <= tol);
  CHECK(got.F == want.F);
}

bool has_error_naming(const AppState& s, const std::string& name) {
  for (const Message& m : s.ui.messages)
    if (m.level == MessageLevel::Error && m.text.find(name) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("a scene with nodes named Character and Cage imports at once, as one undo step", "[app][io]") {
  Fixture fx;
  // Nodes named in another case: the name rules still decide.
  const std::string path = fx.write("walk.fbx", "character", "CAGE");
  AppState& s = fx.s;
  const auto before_character = s.document.character;
  const auto before_cage = s.document.cage;
  const size_t undo_before = s.undo_stack.size();

  REQUIRE(start_scene_read(s, path));
  CHECK(scene_read_running(s));
  CHECK_FALSE(start_scene_read(s, path));  // one read at a time
  s.ui.messages.clear();
  wait_scene_read(s);
  CHECK_FALSE(scene_read_running(s));
  REQUIRE(s.ui.fbx.scene);
  CHECK(s.ui.fbx.names_decide);
  CHECK(s.ui.fbx.error.empty());
  REQUIRE(s.ui.fbx.scene->meshes.size() == 2);

  require_same_vertices(*s.document.character, fx.character);
  require_same_vertices(*s.document.cage, fx.cage);
  CHECK(s.document.cage_pose == s.document.cage->V);
  CHECK(s.document.character_path == path + "#Character");  // picked by the name rules
  CHECK(s.document.cage_path == path + "#Cage");
  CHECK(s.dirty);
  CHECK(s.undo_stack.size() == undo_before + 1);
  CHECK(s.ui.recent_files.front() == std::filesystem::absolute(path).lexically_normal().string());
  CHECK(s.ui.messages.empty());

  REQUIRE(undo(s));
  CHECK(s.document.character == before_character);
  CHECK(s.document.cage == before_cage);
  REQUIRE(redo(s));
  require_same_vertices(*s.document.cage, fx.cage);
}

TEST_CASE("meshes the names do not decide wait for a pick, then import", "[app][io]") {
  Fixture fx;
  const std::string path = fx.write("props.fbx", "Body", "Shell");
  AppState& s = fx.s;
  const auto before_character = s.document.character;
  const size_t undo_before = s.undo_stack.size();

  REQUIRE(read_scene_for_import(s, path));
  FbxImporterState& f = s.ui.fbx;
  REQUIRE(f.scene);
  CHECK_FALSE(f.names_decide);
  CHECK_FALSE(f.pick_problem.empty());
  CHECK(f.reveal);
  // Nothing imported yet; the list holds both meshes with their counts.
  CHECK(s.document.character == before_character);
  CHECK(s.undo_stack.size() == undo_before);
  CHECK_FALSE(s.dirty);
  REQUIRE(f.scene->meshes.size() == 2);
  CHECK(f.scene->meshes[0].node_name == "Body");
  CHECK(f.scene->meshes[0].vertices == fx.character.vertex_count());
  CHECK(f.scene->meshes[1].node_name == "Shell");
  CHECK(f.scene->meshes[1].faces == fx.cage.face_count());

  // The largest mesh is suggested as the character; the cage must be picked.
  CHECK(f.character == 0);
  std::string why;
  CHECK_FALSE(can_import_picks(f, &why));
  CHECK(why == "pick the cage");
  CHECK_FALSE(import_picked_meshes(s));
  CHECK(s.document.character == before_character);
  f.cage = 0;
  CHECK_FALSE(can_import_picks(f, &why));  // the same mesh twice

  f.cage = 1;
  REQUIRE(import_picked_meshes(s));
  require_same_vertices(*s.document.character, fx.character);
  require_same_vertices(*s.document.cage, fx.cage);
  CHECK(s.document.cage_path == path + "#1");  // picked by hand: its index
  CHECK(s.dirty);
  CHECK(s.undo_stack.size() == undo_before + 1);

  // Picked the other way round: the small mesh becomes the character.
  f.character = 1;
  f.cage = 0;
  REQUIRE(import_picked_meshes(s));
  CHECK(s.document.character->vertex_count() == fx.cage.vertex_count());
  CHECK(s.undo_stack.size() == undo_before + 2);
  REQUIRE(undo(s));
  REQUIRE(undo(s));
  CHECK(s.document.character == before_character);

  // Nodes without names: listed the same, and named by their place in the file once imported.
  const std::string anonymous = fx.write("anonymous.fbx", "", "");
  REQUIRE(read_scene_for_import(s, anonymous));
  CHECK_FALSE(f.names_decide);
  CHECK(s.document.character == before_character);
  REQUIRE(f.scene->meshes.size() == 2);
  f.character = 0;
  f.cage = 1;
  REQUIRE(import_picked_meshes(s));
  require_same_vertices(*s.document.character, fx.character);
  require_same_vertices(*s.document.cage, fx.cage);
  CHECK(s.document.character_path == anonymous + "#0");
  CHECK(s.document.cage_path == anonymous + "#1");
}

TEST_CASE("a file that cannot be read leaves the document and the mesh list unchanged", "[app][io]") {
  Fixture fx;
  const std::string good = fx.write("walk.fbx", "Character", "Cage");
  const std::string bad = fx.dir + "/broken.fbx";
  {
    std::ofstream out(bad);
    for (int i = 0; i < 150; ++i) out << "not a scene: { 3.14 \"\n";
  }
  AppState& s = fx.s;
  REQUIRE(read_scene_for_import(s, good));
  const auto scene = s.ui.fbx.scene;
  const auto character = s.document.character;
  const auto cage = s.document.cage;
  const size_t undo_before = s.undo_stack.size();
  const bool dirty = s.dirty;

  for (const std::string& path : {bad, fx.dir + "/missing.fbx"}) {
    s.ui.messages.clear();
    CHECK_FALSE(read_scene_for_import(s, path));
    CHECK(has_error_naming(s, std::filesystem::path(path).filename().string()));
    CHECK(s.ui.fbx.error.find(std::filesystem::path(path).filename().string()) != std::string::npos);
    CHECK(s.ui.fbx.scene == scene);
    CHECK(s.document.character == character);
    CHECK(s.document.cage == cage);
    CHECK(s.undo_stack.size() == undo_before);
    CHECK(s.dirty == dirty);
  }
}

TEST_CASE("a dropped scene file goes to the FBX importer", "[app][io]") {
  Fixture fx;
  const std::string path = fx.write("DROPPED.FBX", "Character", "Cage");
  AppState& s = fx.s;
  open_file(s, path);
  CHECK(s.ui.messages.empty());
  wait_scene_read(s);
  require_same_vertices(*s.document.character, fx.character);
  require_same_vertices(*s.document.cage, fx.cage);
}

TEST_CASE("a single-mesh GLB imports as the character alone, and Generate cage makes its cage", "[app][io]") {
  Fixture fx;
  AppState& s = fx.s;
  // A GLB holding the character alone (the glTF exporter without the cage).
  KeyframeTrack track(fx.cage.vertex_count());
  REQUIRE(track.add(0.0, fx.cage.V).ok);
  const std::string path = fx.dir + "/fox.glb";
  REQUIRE(export_animation_gltf(fx.character, *cagelab_test::default_scene().mvc, track, GltfExportOptions{}, path).ok);
  REQUIRE(read_scene_for_import(s, path));
  REQUIRE(s.has_character());
  CHECK_FALSE(s.has_cage());  // the bundled cage does not stay around a different character
  CHECK(s.document.character->vertex_count() == fx.character.vertex_count());
  CHECK(s.document.character_path.find("fox.glb") != std::string::npos);
  CHECK(s.ui.cage_gen.open);  // Generate cage is offered
  CHECK(s.ui.messages.empty());
  // Undo brings the bundled scene back in one step.
  REQUIRE(undo(s));
  CHECK(s.has_cage());
  REQUIRE(redo(s));
  CHECK_FALSE(s.has_cage());
  // Generate cage: a cage around it, then bound.
  s.ui.cage_gen.vertices = 60;
  REQUIRE(start_generate_cage(s));
  wait_for_generate_cage(s);
  REQUIRE(s.has_cage());
  CHECK(s.cage_vertex_count() >= 45);
  CHECK(s.cage_vertex_count() <= 75);
}
