#pragma once
// The FBX importer: a scene file (FBX, glTF / GLB, Collada) read on a worker thread, the meshes it
// holds, which of them are the character and the cage, and the import into the document. No ImGui
// here: the panel (panels/fbx_importer_panel.cpp), file drops, `cagelab view --fbx` and the tests
// drive the same functions.
//
//   start_scene_read(s, "walk.fbx");    // or read_scene_for_import(s, path) to block
//   poll_scene_read(s);                 // once a frame: lists the meshes, picks by name and, when
//                                       // the names decide, imports at once
//   s.ui.fbx.character = 2; s.ui.fbx.cage = 0;
//   import_picked_meshes(s);            // one undo step (ReplaceScene), marks the document dirty
//   import_picked_character(s);         // a scene with one mesh: the character alone
#include <chrono>
#include <future>
#include <memory>
#include <string>

#include "app/io/scene_import.h"
#include "cagelab/status.h"

namespace cagelab::app {

struct AppState;

struct FbxImporterState {
  std::shared_ptr<const SceneFile> scene;  ///< the last scene read (its mesh list and geometry)
  long character = -1;                     ///< picked entries of scene->meshes (-1: none)
  long cage = -1;
  bool names_decide = false;  ///< the nodes' names picked both (see pick_scene_meshes)
  std::string pick_problem;   ///< why the names did not decide (empty when they did)
  std::string error;          ///< the last read or import failure, shown in the panel
  bool reveal = false;        ///< the panel should open (a scene is being read or waits for a pick)

  // The read in progress.
  std::string reading;  ///< its path (empty when idle)
  std::chrono::steady_clock::time_point read_start;
  struct ReadResult {
    Status status;
    std::shared_ptr<SceneFile> scene;
  };
  std::future<ReadResult> read;
};

/// Starts reading a scene file on a worker thread; false (with a message) while another read runs.
bool start_scene_read(AppState& s, const std::string& path);
bool scene_read_running(const AppState& s);
/// Seconds since the running read started (0 when idle).
double scene_read_seconds(const AppState& s);
/// Collects a finished read (call once a frame): a failure is reported naming the file and changes
/// nothing else; a success replaces the mesh list, picks by name and imports when the names decide.
/// True when a read finished.
bool poll_scene_read(AppState& s);
/// Blocks until the running read has finished, then polls.
void wait_scene_read(AppState& s);
/// start_scene_read + wait_scene_read; true when the file was read (imported or waiting for a pick).
bool read_scene_for_import(AppState& s, const std::string& path);

/// Whether the picks can be imported; otherwise `why` says what is missing.
bool can_import_picks(const FbxImporterState& f, std::string* why = nullptr);
/// Loads the picked character and cage into the document as one undoable change (like opening a
/// character and a cage file together). False, changing nothing, with a message when the picks are
/// missing, out of range or the same mesh.
bool import_picked_meshes(AppState& s);
/// Loads the picked character alone (a scene without a cage, e.g. a single-mesh GLB): the document's
/// old cage is closed, and the Cage panel's Generate cage section opens to make one. One undo step.
bool import_picked_character(AppState& s);
/// The document path of a scene entry: "walk.fbx#Character" (or "#Cage") when `entry` is the mesh
/// the name rules pick for `role`, else "walk.fbx#N" with N its index, as sessions store picks.
std::string scene_entry_path(const SceneFile& scene, long entry, const char* role);

}  // namespace cagelab::app
