#pragma once
// The viewer run by script: the frame benchmark and a fixed number of frames (the command line's
// --bench-frames, --quit-after-frames and --screenshot). Viewer::run() dispatches here.
#include <string>

#include "app/viewer/viewer.h"

namespace cagelab::app {

/// Runs Viewer::bench for `frames` frames and prints its report; the exit code (1 when no frame ran).
int run_bench(Viewer& v, int frames);
/// Waits for the start-up binding, runs `frames` frames, then writes the last one's window image to
/// `screenshot_path` (unless empty); the exit code: 1 when the screenshot fails or an error was reported.
int run_frames(Viewer& v, int frames, const std::string& screenshot_path);

}  // namespace cagelab::app
