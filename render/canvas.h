#pragma once
// The canvas: the character (shaded, wireframe, weight view), the cage wireframe and the handle
// spheres, drawn into the bound framebuffer or offscreen at any size. Needs a current OpenGL 3.3
// core context for its whole life.
//
// The GPU copies are updated piecewise: positions (and CPU-recomputed normals) go up with
// glBufferSubData while handles are dragged; topology is uploaded only by set_character / set_cage.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "render/front_face.h"
#include "render/gl_objects.h"
#include "render/image.h"
#include "render/render_options.h"

namespace cagelab::render {

/// A rectangle of the bound framebuffer in GL convention (pixels, origin bottom-left).
struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
};

class Canvas {
 public:
  Canvas();  ///< compiles the shaders; throws std::runtime_error if the driver cannot
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  /// New character topology and positions (#V×3, #F×3), with its character_front_face (back faces
  /// are culled only when it is not None).
  void set_character(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, FrontFace front);
  /// New positions for the same #V (a pose): uploads positions and recomputed normals only.
  void update_character(const Eigen::MatrixXd& V);
  /// One scalar per character vertex for the weight view (size #V), or empty to clear.
  void set_character_values(const std::vector<float>& values);
  bool has_character_values() const { return has_values_; }

  /// New cage (#C×3, #CF×3).
  /// The cage's quads (#Q×4, Mesh::Q), when given, are drawn without the diagonals of their triangles.
  void set_cage(const Eigen::MatrixXd& C, const Eigen::MatrixXi& CF,
                const Eigen::MatrixXi& quads = Eigen::MatrixXi(0, 4));
  /// New cage vertex positions (same #C): the wireframe and the spheres follow.
  void update_cage(const Eigen::MatrixXd& C);
  /// One flag per cage vertex (size #C): selected handles are drawn in the selected colour.
  void set_selection(const std::vector<std::uint8_t>& selected);

  long character_vertex_count() const { return character_vertices_; }
  /// True when the character is closed and consistently oriented, so its back faces can be culled.
  bool character_cullable() const { return character_front_face_ != 0; }
  long cage_vertex_count() const { return cage_vertices_; }

  /// Draws into the bound framebuffer's `viewport` (clears that rectangle first).
  void draw(const Camera& camera, const RenderOptions& options, const Viewport& viewport);
  /// Renders offscreen at width × height and reads the pixels back (top row first). Throws
  /// std::runtime_error when the size exceeds the driver's limits.
  Image render_image(const Camera& camera, const RenderOptions& options, int width, int height);

 private:
  ShaderProgram mesh_program_, mesh_values_program_, line_program_, sphere_program_;

  VertexArray character_vao_, character_edges_vao_;
  Buffer character_positions_{GL_ARRAY_BUFFER}, character_normals_{GL_ARRAY_BUFFER}, character_values_{GL_ARRAY_BUFFER},
      character_triangles_{GL_ELEMENT_ARRAY_BUFFER}, character_edges_{GL_ELEMENT_ARRAY_BUFFER};
  std::vector<float> positions_, normals_;
  std::vector<std::uint32_t> triangles_;
  GLsizei character_index_count_ = 0, character_edge_index_count_ = 0;
  long character_vertices_ = 0;
  bool has_values_ = false;
  /// GL_CCW / GL_CW: the winding of the outside of a closed, consistently oriented character;
  /// 0 when it is open or inconsistent (drawn two-sided).
  GLenum character_front_face_ = 0;

  VertexArray cage_vao_;
  Buffer cage_positions_{GL_ARRAY_BUFFER}, cage_edges_{GL_ELEMENT_ARRAY_BUFFER};
  GLsizei cage_edge_index_count_ = 0;
  long cage_vertices_ = 0;

  VertexArray sphere_vao_;
  Buffer sphere_positions_{GL_ARRAY_BUFFER}, sphere_triangles_{GL_ELEMENT_ARRAY_BUFFER},
      sphere_selected_{GL_ARRAY_BUFFER};
  GLsizei sphere_index_count_ = 0;
  std::vector<float> cage_positions_cpu_;
};

}  // namespace cagelab::render
