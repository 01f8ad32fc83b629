#pragma once
// Generate cage… in the viewer: cage_gen/generate_cage.h on a background thread with progress and
// Cancel. The finished cage is kept in a file at once (so that sessions and the autosave can refer to
// it), replaces the cage as one undoable step and is bound with the current coordinates.
#include <memory>
#include <string>

#include "app/state/background_task.h"
#include "cagelab/cage_gen/generate_cage.h"
#include "cagelab/mesh.h"
#include "cagelab/status.h"

namespace cagelab::app {

struct AppState;

/// The Generate cage section of the Cage panel and its running job.
struct CageGenUi {
  bool open = false;            ///< the section's fields are shown
  int vertices = 150;           ///< target vertex count
  float offset_percent = 0.5f;  ///< smallest distance to the character, % of its diagonal
  int resolution = 0;           ///< voxels on the longest side; 0: chosen from the target
  // The running job: its input, and what it writes (read once task.take_finished() says so).
  std::shared_ptr<const Mesh> character;
  std::string character_path;
  std::shared_ptr<Mesh> cage;
  CageGenStats stats;
  Status status;
  double seconds = 0.0;
  BackgroundTask task;  ///< last: destroyed (cancelled and joined) before what its job writes
};

/// Where generated cages are kept: `generated/` in the state folder, else in the temporary folder.
std::string generated_cage_folder(const AppState& s);
/// True for a cage file that generation wrote (and that no user file holds yet).
bool is_generated_cage_path(const AppState& s, const std::string& path);
/// Starts generating a cage around the character with the section's settings; false (with a message)
/// without a character, or while a cage is being generated.
bool start_generate_cage(AppState& s);
void cancel_generate_cage(AppState& s);
/// Call every frame: applies a finished cage (ReplaceCage, then binding with the current coordinates)
/// or reports why there is none. True when the document changed.
bool poll_generate_cage(AppState& s);
/// Blocks until the running generation (if any) has ended, then polls it.
void wait_for_generate_cage(AppState& s);

}  // namespace cagelab::app
