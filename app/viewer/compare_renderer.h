#pragma once
// Draws the comparison view's split canvas: view 1 with the viewer's canvas, views 2–4 each with a
// canvas of its own (its own posed character, cage and colour values), uploaded only when they change.
// Needs the viewer's OpenGL context.
#include <array>
#include <cstdint>
#include <memory>

#include "app/state/app_state.h"
#include "render/canvas.h"
#include "render/image.h"

namespace cagelab::app {

class CompareRenderer {
 public:
  CompareRenderer();
  ~CompareRenderer();
  CompareRenderer(const CompareRenderer&) = delete;
  CompareRenderer& operator=(const CompareRenderer&) = delete;

  /// Every view of the layout into the bound framebuffer (`framebuffer_height` pixels tall), at the
  /// rectangles of s.compare.views; `main` draws view 1, already synchronised by the viewer.
  void draw(const AppState& s, render::Canvas& main, const render::RenderOptions& options, int framebuffer_height);
  /// The whole split canvas offscreen at `scale` × its size (snapshots, tests); top row first.
  render::Image render_image(const AppState& s, render::Canvas& main, const render::RenderOptions& options, int scale);

 private:
  struct Uploaded;
  void sync(const AppState& s, int k);
  /// Draws the views with their rectangles mapped by (scale, origin) into a framebuffer `height` tall.
  void draw_views(const AppState& s, render::Canvas& main, const render::RenderOptions& options, int scale,
                  int origin_x, int origin_y, int height);
  std::array<std::unique_ptr<Uploaded>, kMaxViews> views_;
};

}  // namespace cagelab::app
