// Files: opening a file by its kind, and loading and saving meshes, weights, cameras and cage poses.
// Errors go to report(); a failed load changes nothing.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "app/io/scene_import.h"
#include "app/state/commands.h"
#include "app/state/fbx_importer_state.h"
#include "app/state/session.h"
#include "cagelab/binding.h"
#include "cagelab/cage_pose.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/read_binding.h"
#include "cagelab/weights_io.h"

namespace cagelab::app {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

void add_recent_file(AppState& s, const std::string& path) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) abs = path;
  auto& r = s.ui.recent_files;
  r.erase(std::remove(r.begin(), r.end(), abs), r.end());
  r.insert(r.begin(), abs);
  if (r.size() > 12) r.resize(12);
}

void open_file(AppState& s, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    report_error(s, path + ": is a folder");
    return;
  }
  if (is_session_file(path)) {
    open_session(s, path);
    return;
  }
  if (ext == ".json") {
    load_camera(s, path);
    return;
  }
  if (ext == ".txt") {
    load_weights(s, path);
    return;
  }
  if (is_scene_file(path)) {
    start_scene_read(s, path);  // the FBX importer panel lists its meshes
    return;
  }
  if (!is_mesh_file(path)) {
    report_error(
        s,
        path + ": unknown file type '" + ext +
            "' (meshes .obj .off .ply, scenes .fbx .glb .gltf .dae, sessions .cagelab, weights .txt, cameras .json)");
    return;
  }
  if (!s.has_character()) {
    load_character(s, path);
    return;
  }
  Mesh probe;
  const Status st = read_mesh(path, probe);
  if (!st) {
    report_error(s, st.message);
    return;
  }
  if (!s.has_cage()) {
    if (probe.vertex_count() < s.document.character->vertex_count())
      load_cage(s, path);
    else
      load_character(s, path);
    return;
  }
  if (probe.vertex_count() > s.cage_vertex_count()) {
    load_character(s, path);
    return;
  }
  s.ui.pending_drop = path;
}

std::shared_ptr<const Mesh> read_mesh_file(AppState& s, const std::string& path) {
  auto m = std::make_shared<Mesh>();
  const Status st = read_mesh(path, *m);
  if (!st) {
    report_error(s, st.message);
    return nullptr;
  }
  for (const auto& w : st.warnings) report(s, MessageLevel::Warning, path + ": " + w);
  return m;
}

bool load_character(AppState& s, const std::string& path) {
  const std::shared_ptr<const Mesh> m = read_mesh_file(s, path);
  if (!m) return false;
  if (!apply(s, ReplaceCharacter{m, path})) {
    report_error(s, path + ": the mesh is empty");
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info,
         "character " + file_name(path) + ": " + std::to_string(m->vertex_count()) + " vertices, " +
             std::to_string(m->face_count()) + " triangles");
  maybe_auto_bind(s);
  return true;
}

bool load_cage(AppState& s, const std::string& path) {
  const std::shared_ptr<const Mesh> m = read_mesh_file(s, path);
  if (!m) return false;
  if (!apply(s, ReplaceCage{m, path})) {
    report_error(s, path + ": the mesh is empty");
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info, "cage " + file_name(path) + ": " + cage_report_summary(s.scene.cage_report));
  if (!s.scene.cage_report.ok())
    report(s, MessageLevel::Warning, path + ": " + cage_report_summary(s.scene.cage_report));
  maybe_auto_bind(s);
  return true;
}

bool load_scene(AppState& s, const std::string& character_path, const std::string& cage_path) {
  auto m = std::make_shared<Mesh>();
  auto c = std::make_shared<Mesh>();
  Status st = read_mesh(character_path, *m);
  if (st) st = read_mesh(cage_path, *c);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  if (!open_character_and_cage(s, m, character_path, c, cage_path)) return false;
  s.dirty = false;  // a start-up scene is not an edit
  return true;
}

bool open_character_and_cage(AppState& s, std::shared_ptr<const Mesh> character, const std::string& character_path,
                             std::shared_ptr<const Mesh> cage, const std::string& cage_path,
                             const std::string& recent) {
  const long nv = character ? character->vertex_count() : 0, nf = character ? character->face_count() : 0;
  if (!apply(s, ReplaceScene{std::move(character), character_path, std::move(cage), cage_path})) {
    report_error(s, "cannot open an empty character or cage (" + character_path + ", " + cage_path + ")");
    return false;
  }
  if (recent.empty()) {
    add_recent_file(s, character_path);
    add_recent_file(s, cage_path);
  } else {
    add_recent_file(s, recent);
  }
  report(s, MessageLevel::Info,
         "character " + file_name(character_path) + ": " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
             " triangles; cage " + file_name(cage_path) + ": " + cage_report_summary(s.scene.cage_report));
  if (!s.scene.cage_report.ok())
    report(s, MessageLevel::Warning, cage_path + ": " + cage_report_summary(s.scene.cage_report));
  maybe_auto_bind(s);
  return true;
}

bool save_character(AppState& s, const std::string& path) {
  if (!s.has_character()) {
    report_error(s, "no character to save");
    return false;
  }
  const Mesh out = with_positions(*s.document.character, character_vertices(s));
  const Status st = write_mesh(path, out);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info, "saved the character to " + path);
  return true;
}

bool save_cage(AppState& s, const std::string& path) {
  if (!s.has_cage()) {
    report_error(s, "no cage to save");
    return false;
  }
  const Mesh out = with_positions(*s.document.cage, s.document.cage_pose);
  const Status st = write_mesh(path, out);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  add_recent_file(s, path);
  report(s, MessageLevel::Info, "saved the cage to " + path);
  return true;
}

bool load_weights(AppState& s, const std::string& path) {
  if (!s.has_character() || !s.has_cage()) {
    report_error(s, path + ": load a character and a cage first");
    return false;
  }
  const Mesh& cage = *s.document.cage;
  auto b = std::make_shared<Binding>();
  // The file's width decides its type; of the types with that width, the chosen one is preferred.
  Status st = s.document.coords == CoordKind::None
                  ? Status::error("")
                  : read_binding(path, *s.document.character, cage, *b, s.document.coords);
  if (!st) st = read_binding(path, *s.document.character, cage, *b);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  const CoordKind kind = b->kind();
  replace_cached_binding(s, b, file_name(path));
  if (s.document.coords == kind)
    rebuild_pose(s);
  else
    apply(s, SetCoords{kind});
  add_recent_file(s, path);
  report(s, MessageLevel::Info, std::string(coord_kind_label(kind)) + " weights loaded from " + file_name(path));
  return true;
}

bool save_weights(AppState& s, const std::string& path) {
  if (!s.scene.binding) {
    report_error(s, "no weights to save: compute them first");
    return false;
  }
  const Status st = write_weights(path, s.scene.binding->W(), s.scene.binding->Psi());
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  report(s, MessageLevel::Info, "saved the weights to " + path);
  return true;
}

bool load_camera(AppState& s, const std::string& path) {
  render::Camera c = s.view.camera;
  const Status st = render::read_camera(path, c);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.view.camera = c;
  report(s, MessageLevel::Info, "camera loaded from " + path);
  return true;
}

bool save_camera(AppState& s, const std::string& path) {
  const Status st = render::write_camera(path, s.view.camera);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  report(s, MessageLevel::Info, "camera saved to " + path);
  return true;
}

std::string camera_text(const AppState& s) { return s.view.camera.to_json(); }

bool paste_camera(AppState& s, const std::string& text) {
  render::Camera c = s.view.camera;
  const Status st = c.from_json(text, "clipboard");
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  s.view.camera = c;
  return true;
}

bool load_pose(AppState& s, const std::string& path) {
  if (!s.has_cage()) {
    report_error(s, path + ": load a cage first");
    return false;
  }
  Mesh m;
  const Status st = read_mesh(path, m);
  if (!st) {
    report_error(s, st.message);
    return false;
  }
  const Status fit = check_cage_pose(path, m, *s.document.cage);
  if (!fit) {
    report_error(s, fit.message);
    return false;
  }
  if (s.ui.cage_locked) {
    report_error(s, "the cage is locked");
    return false;
  }
  for (const std::string& w : fit.warnings) report(s, MessageLevel::Warning, w);
  return apply(s, SetCagePose{m.V});
}

}  // namespace cagelab::app
