#include "render/gl_context.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>

#include "render/gl.h"

namespace cagelab::render {

namespace {
std::string last_glfw_error;
void record_glfw_error(int code, const char* text) {
  last_glfw_error = std::string(text ? text : "unknown error") + " (GLFW error " + std::to_string(code) + ")";
}
}  // namespace

void set_gl_window_hints() {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  glfwWindowHint(GLFW_ALPHA_BITS, 8);
}

bool init_glfw(std::string& error) {
  static bool initialised = false;
  if (initialised) return true;
  glfwSetErrorCallback(record_glfw_error);
  if (!glfwInit()) {
    error =
        "cannot open a window: " + (last_glfw_error.empty() ? std::string("GLFW failed to start") : last_glfw_error);
    return false;
  }
  initialised = true;
  std::atexit([] { glfwTerminate(); });
  return true;
}

std::unique_ptr<OffscreenContext> OffscreenContext::create(std::string& error) {
  if (!init_glfw(error)) return nullptr;
  glfwDefaultWindowHints();
  set_gl_window_hints();
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  last_glfw_error.clear();
  GLFWwindow* w = glfwCreateWindow(64, 64, "CageLab offscreen", nullptr, nullptr);
  if (!w) {
    error = "cannot create an OpenGL 3.3 core context: " +
            (last_glfw_error.empty() ? std::string("unknown reason") : last_glfw_error);
    return nullptr;
  }
  glfwMakeContextCurrent(w);
  return std::unique_ptr<OffscreenContext>(new OffscreenContext(w));
}

OffscreenContext::~OffscreenContext() {
  if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
  glfwDestroyWindow(window_);
}

std::string OffscreenContext::describe_current() {
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return "OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

}  // namespace cagelab::render
