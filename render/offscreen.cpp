#include "render/offscreen.h"

#include "render/gl_objects.h"

namespace cagelab::render {

Image render_offscreen(int width, int height, bool transparent, const std::function<void()>& draw) {
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  GLint previous_viewport[4];
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  Framebuffer fb(width, height);
  fb.bind();
  draw();
  glFinish();
  Image img = read_pixels(0, 0, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2], previous_viewport[3]);
  if (!transparent)
    for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

}  // namespace cagelab::render
