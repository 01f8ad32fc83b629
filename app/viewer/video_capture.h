#pragma once
// The GL side of the Animator's recording: an offscreen canvas that draws each recorded frame of the
// character and the cage as the state shows them (start_recording in app/state/animation_state.h).
#include <memory>

#include "app/state/animation_state.h"

namespace cagelab::app {

/// A FrameRenderer on its own offscreen canvas, made on the first frame (with the GL context current).
std::unique_ptr<FrameRenderer> make_canvas_frame_renderer();

}  // namespace cagelab::app
