#pragma once
// Offscreen rendering: draw into a framebuffer of any size and read the pixels back.
#include <functional>

#include "render/image.h"

namespace cagelab::render {

/// Binds a width × height framebuffer, runs `draw` (which sets its own viewports), and reads the pixels
/// back top row first; the previous framebuffer and viewport are restored. Alpha is made opaque unless
/// `transparent`. Throws std::runtime_error when the size exceeds the driver's limits.
Image render_offscreen(int width, int height, bool transparent, const std::function<void()>& draw);

}  // namespace cagelab::render
