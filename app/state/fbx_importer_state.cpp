#include "app/state/fbx_importer_state.h"

#include <filesystem>

#include "app/state/app_state.h"
#include "app/state/commands.h"

namespace cagelab::app {

namespace {

bool valid_entry(const FbxImporterState& f, long i) {
  return f.scene && i >= 0 && i < static_cast<long>(f.scene->meshes.size());
}

}  // namespace

bool start_scene_read(AppState& s, const std::string& path) {
  FbxImporterState& f = s.ui.fbx;
  if (scene_read_running(s)) {
    report_error(s, path + ": still reading " + f.reading + "; wait for it to finish");
    return false;
  }
  f.reading = path;
  f.error.clear();
  f.reveal = true;
  f.read_start = std::chrono::steady_clock::now();
  f.read = std::async(std::launch::async, [path] {
    FbxImporterState::ReadResult r;
    r.scene = std::make_shared<SceneFile>();
    try {
      r.status = read_scene(path, *r.scene);
    } catch (const std::exception& e) {
      r.status = Status::error(path + ": " + e.what());
    }
    return r;
  });
  return true;
}

bool scene_read_running(const AppState& s) { return s.ui.fbx.read.valid(); }

double scene_read_seconds(const AppState& s) {
  if (!scene_read_running(s)) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - s.ui.fbx.read_start).count();
}

bool poll_scene_read(AppState& s) {
  FbxImporterState& f = s.ui.fbx;
  if (!f.read.valid() || f.read.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  FbxImporterState::ReadResult r = f.read.get();
  const std::string path = f.reading;
  f.reading.clear();
  if (!r.status) {
    // The previous scene list, picks and the document stay as they were.
    f.error = r.status.message;
    report_error(s, r.status.message);
    return true;
  }
  for (const std::string& w : r.status.warnings) report(s, MessageLevel::Warning, path + ": " + w);
  f.scene = std::move(r.scene);
  f.error.clear();
  long ch = -1, cg = -1;
  const Status pick = pick_scene_meshes(*f.scene, {}, ch, cg);
  f.names_decide = pick.ok;
  f.pick_problem = pick.ok ? "" : pick.message;
  f.character = ch;
  f.cage = cg;
  if (!pick.ok && f.scene->meshes.size() == 1) {
    // One mesh (a single-mesh GLB, a Mixamo FBX): it is the character; a cage is made next.
    f.character = 0;
    f.cage = -1;
    import_picked_character(s);
    return true;
  }
  if (!pick.ok) {
    // Suggest what the name rules can still tell: the largest mesh as the character.
    for (size_t i = 0; i < f.scene->meshes.size(); ++i)
      if (f.character < 0 || f.scene->meshes[i].vertices > f.scene->meshes[static_cast<size_t>(f.character)].vertices)
        f.character = static_cast<long>(i);
    f.cage = -1;
    f.reveal = true;
    s.ui.show_fbx_importer = s.ui.show_left_column = true;
    report(s, MessageLevel::Info,
           std::filesystem::path(path).filename().string() + ": " + std::to_string(f.scene->meshes.size()) +
               " meshes; pick the character and the cage in the FBX importer");
    return true;
  }
  import_picked_meshes(s);
  return true;
}

void wait_scene_read(AppState& s) {
  if (s.ui.fbx.read.valid()) s.ui.fbx.read.wait();
  poll_scene_read(s);
}

bool read_scene_for_import(AppState& s, const std::string& path) {
  if (!start_scene_read(s, path)) return false;
  wait_scene_read(s);
  return s.ui.fbx.error.empty();
}

bool can_import_picks(const FbxImporterState& f, std::string* why) {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!f.scene) return fail("open a scene file first");
  if (!valid_entry(f, f.character)) return fail("pick the character");
  if (!valid_entry(f, f.cage)) return fail("pick the cage");
  if (f.character == f.cage) return fail("the character and the cage must be different meshes");
  if (why) why->clear();
  return true;
}

std::string scene_entry_path(const SceneFile& scene, long entry, const char* role) {
  long by_name_character = -1, by_name_cage = -1;
  const bool named = pick_scene_meshes(scene, SceneChoice{}, by_name_character, by_name_cage).ok;
  const long by_name = std::string(role) == "Cage" ? by_name_cage : by_name_character;
  return scene.path + "#" + (named && by_name == entry ? std::string(role) : std::to_string(entry));
}

bool import_picked_meshes(AppState& s) {
  FbxImporterState& f = s.ui.fbx;
  std::string why;
  if (!can_import_picks(f, &why)) {
    report_error(s, (f.scene ? f.scene->path + ": " : std::string()) + "cannot import: " + why);
    return false;
  }
  const SceneFile& scene = *f.scene;
  // Copies: the user may import other picks of the same scene later.
  auto character = std::make_shared<const Mesh>(scene.geometry[static_cast<size_t>(f.character)]);
  auto cage = std::make_shared<const Mesh>(scene.geometry[static_cast<size_t>(f.cage)]);
  return open_character_and_cage(s, std::move(character), scene_entry_path(scene, f.character, "Character"),
                                 std::move(cage), scene_entry_path(scene, f.cage, "Cage"), scene.path);
}

bool import_picked_character(AppState& s) {
  FbxImporterState& f = s.ui.fbx;
  if (!f.scene || !valid_entry(f, f.character)) {
    report_error(s, (f.scene ? f.scene->path + ": " : std::string()) + "cannot import: pick the character");
    return false;
  }
  const SceneFile& scene = *f.scene;
  auto character = std::make_shared<const Mesh>(scene.geometry[static_cast<size_t>(f.character)]);
  const std::string path = scene_entry_path(scene, f.character, "Character");
  const std::string name = std::filesystem::path(scene.path).filename().string();
  if (!apply(s, ReplaceCharacter{character, path, true})) {
    report_error(s, name + ": the mesh is empty");
    return false;
  }
  add_recent_file(s, scene.path);
  s.ui.cage_gen.open = true;  // the next step: Generate cage
  s.ui.show_left_column = true;
  report(s, MessageLevel::Info,
         name + ": imported " + std::to_string(character->vertex_count()) +
             " vertices as the character alone; Generate cage (Cage panel) makes its cage");
  return true;
}

}  // namespace cagelab::app
