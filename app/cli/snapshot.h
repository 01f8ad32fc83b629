#pragma once
// `cagelab snapshot`: a PNG of a posed, bound character rendered offscreen (hidden window + FBO),
// with the camera framing the character unless a camera file is given.
#include <string>
#include <vector>

#include "app/cli/options.h"

namespace cagelab::app {

struct SnapshotOptions {
  SceneInput scene;
  BindInput bind;            ///< --coords (a type of the table or none), --weights, --grid, --threads
  std::string pose;          ///< posed cage file (same vertex count as the cage)
  std::string camera;        ///< camera JSON
  std::string show_weights;  ///< "i,j,k": weight view of the summed weights of these handles
  std::string size = "1280x960";
  std::string output;
  std::string shading = "smooth";  ///< none | flat | smooth
  bool transparent = false;
  bool wireframe = false;
  bool hide_cage = false;
  bool normalise = false;  ///< weight view scaled to its maximum
};

struct AppState;

/// Binds the document's character to its cage for a command that renders through the document
/// (snapshot, render): from `in.weights` or by computing `kind` (nothing for None), through
/// bind_for_command. Prints the failure or the warnings; false on failure.
bool bind_document(AppState& s, const BindInput& in, CoordKind kind, const std::string& cage_name);

/// Runs the snapshot; the process exit code (0 written, 1 bad input, kExitNoDisplay no OpenGL).
int run_snapshot(const SnapshotOptions& options);

/// "1280x720" → 1280, 720 (each side 1..16384).
bool parse_size(const std::string& text, int& width, int& height);
/// "3,7,12" → {3, 7, 12}; false with a message on anything else.
bool parse_index_list(const std::string& text, std::vector<int>& out, std::string& error);

}  // namespace cagelab::app
