#include "render/gl_objects.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace cagelab::render {

namespace gl_detail {
void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
void delete_program(GLuint id) { glDeleteProgram(id); }
void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
}  // namespace gl_detail

// ---- Buffer ----

Buffer::Buffer(GLenum target) : target_(target) {
  GLuint id = 0;
  glGenBuffers(1, &id);
  name_ = GlName<gl_detail::delete_buffer>(id);
}

void Buffer::allocate(const void* data, size_t bytes, GLenum usage) {
  bind();
  glBufferData(target_, static_cast<GLsizeiptr>(bytes), data, usage);
  bytes_ = bytes;
  usage_ = usage;
}

void Buffer::update(const void* data, size_t bytes, size_t offset) {
  if (offset + bytes > bytes_) {
    if (offset == 0) {
      allocate(data, bytes, usage_ == GL_STATIC_DRAW ? GL_DYNAMIC_DRAW : usage_);
      return;
    }
    // Grow and keep nothing: callers that update part of a buffer size it first.
    allocate(nullptr, offset + bytes, GL_DYNAMIC_DRAW);
  }
  bind();
  glBufferSubData(target_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

// ---- VertexArray ----

VertexArray::VertexArray() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  name_ = GlName<gl_detail::delete_vertex_array>(id);
}

void VertexArray::attribute(GLuint location, const Buffer& buffer, int components, GLsizei stride, size_t offset,
                            GLuint divisor) {
  bind();
  glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
  glVertexAttribDivisor(location, divisor);
}

void VertexArray::constant(GLuint location, float x, float y, float z, float w) {
  bind();
  glDisableVertexAttribArray(location);
  glVertexAttrib4f(location, x, y, z, w);
}

void VertexArray::elements(const Buffer& buffer) {
  bind();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer.id());
}

// ---- ShaderProgram ----

namespace {

GLuint compile(GLenum type, const std::string& source) {
  GLuint s = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(std::max(len, 1)));
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    const char* kind = type == GL_VERTEX_SHADER ? "vertex" : type == GL_FRAGMENT_SHADER ? "fragment" : "geometry";
    throw std::runtime_error(std::string("OpenGL ") + kind + " shader does not compile: " + log.data());
  }
  return s;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::string& vertex, const std::string& fragment, const std::string& geometry) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fs = 0, gs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
    if (!geometry.empty()) gs = compile(GL_GEOMETRY_SHADER, geometry);
  } catch (...) {
    glDeleteShader(vs);
    if (fs) glDeleteShader(fs);
    throw;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  if (gs) glAttachShader(p, gs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (gs) glDeleteShader(gs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(std::max(len, 1)));
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw std::runtime_error(std::string("OpenGL program does not link: ") + log.data());
  }
  name_ = GlName<gl_detail::delete_program>(p);
}

// ---- Texture ----

Texture::Texture(int width, int height, GLenum internal_format) : width_(width), height_(height) {
  GLuint id = 0;
  glGenTextures(1, &id);
  name_ = GlName<gl_detail::delete_texture>(id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
}

// ---- Framebuffer ----

int max_framebuffer_side() {
  GLint tex = 0, rb = 0, vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &tex);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
  return std::min({tex, rb, vp[0], vp[1]});
}

Framebuffer::Framebuffer(int width, int height) {
  const int limit = max_framebuffer_side();
  if (width <= 0 || height <= 0 || width > limit || height > limit)
    throw std::runtime_error("cannot render at " + std::to_string(width) + "x" + std::to_string(height) +
                             " (this OpenGL driver allows up to " + std::to_string(limit) + " pixels a side)");
  colour_ = Texture(width, height, GL_RGBA8);
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  depth_ = GlName<gl_detail::delete_renderbuffer>(rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  GLuint fb = 0;
  glGenFramebuffers(1, &fb);
  fbo_ = GlName<gl_detail::delete_framebuffer>(fb);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_.id(), 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, rb);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("offscreen framebuffer incomplete (status 0x" + std::to_string(status) + ")");
}

std::string gl_error_text() {
  std::string first;
  for (int i = 0; i < 32; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!first.empty()) continue;
    switch (e) {
      case GL_INVALID_ENUM:
        first = "GL_INVALID_ENUM";
        break;
      case GL_INVALID_VALUE:
        first = "GL_INVALID_VALUE";
        break;
      case GL_INVALID_OPERATION:
        first = "GL_INVALID_OPERATION";
        break;
      case GL_OUT_OF_MEMORY:
        first = "GL_OUT_OF_MEMORY";
        break;
      case GL_INVALID_FRAMEBUFFER_OPERATION:
        first = "GL_INVALID_FRAMEBUFFER_OPERATION";
        break;
      default:
        first = "GL error " + std::to_string(e);
    }
  }
  return first;
}

}  // namespace cagelab::render
