#include "render/canvas.h"

#include <glm/gtc/type_ptr.hpp>
#include <stdexcept>

#include "render/geometry.h"
#include "render/offscreen.h"
#include "render/shaders.h"

namespace cagelab::render {

namespace {

void set_matrices(const ShaderProgram& p, const glm::mat4& view, const glm::mat4& projection) {
  p.set_mat4("u_view", glm::value_ptr(view));
  p.set_mat4("u_projection", glm::value_ptr(projection));
}

}  // namespace

Canvas::Canvas()
    : mesh_program_(shaders::mesh_vertex, shaders::mesh_fragment),
      mesh_values_program_(shaders::with_values(shaders::mesh_vertex), shaders::with_values(shaders::mesh_fragment)),
      line_program_(shaders::line_vertex, shaders::line_fragment),
      sphere_program_(shaders::sphere_vertex, shaders::sphere_fragment) {
  character_vao_.attribute(0, character_positions_, 3);
  character_vao_.attribute(1, character_normals_, 3);
  character_vao_.constant(2, 0.0f);
  character_vao_.elements(character_triangles_);
  character_edges_vao_.attribute(0, character_positions_, 3);
  character_edges_vao_.elements(character_edges_);

  cage_vao_.attribute(0, cage_positions_, 3);
  cage_vao_.elements(cage_edges_);

  std::vector<float> sp;
  std::vector<std::uint32_t> st;
  icosphere(2, sp, st);
  sphere_positions_.allocate(sp.data(), sp.size() * sizeof(float));
  sphere_triangles_.allocate(st.data(), st.size() * sizeof(std::uint32_t));
  sphere_index_count_ = static_cast<GLsizei>(st.size());
  sphere_vao_.attribute(0, sphere_positions_, 3);
  sphere_vao_.attribute(1, cage_positions_, 3, 0, 0, 1);
  sphere_vao_.attribute(2, sphere_selected_, 1, 0, 0, 1);
  sphere_vao_.elements(sphere_triangles_);
  glBindVertexArray(0);
}

void Canvas::set_character(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, FrontFace front) {
  flatten_positions(V, positions_);
  triangles_ = flatten_triangles(F);
  vertex_normals(positions_, triangles_, normals_);
  const std::vector<std::uint32_t> edges = unique_edges(triangles_);
  character_positions_.allocate(positions_.data(), positions_.size() * sizeof(float), GL_DYNAMIC_DRAW);
  character_normals_.allocate(normals_.data(), normals_.size() * sizeof(float), GL_DYNAMIC_DRAW);
  character_triangles_.allocate(triangles_.data(), triangles_.size() * sizeof(std::uint32_t));
  character_edges_.allocate(edges.data(), edges.size() * sizeof(std::uint32_t));
  character_index_count_ = static_cast<GLsizei>(triangles_.size());
  character_edge_index_count_ = static_cast<GLsizei>(edges.size());
  character_vertices_ = V.rows();
  character_front_face_ = front == FrontFace::CounterClockwise ? GL_CCW : front == FrontFace::Clockwise ? GL_CW : 0;
  set_character_values({});
}

void Canvas::update_character(const Eigen::MatrixXd& V) {
  if (V.rows() != character_vertices_) throw std::logic_error("Canvas::update_character: vertex count changed");
  flatten_positions(V, positions_);
  vertex_normals(positions_, triangles_, normals_);
  character_positions_.update(positions_.data(), positions_.size() * sizeof(float));
  character_normals_.update(normals_.data(), normals_.size() * sizeof(float));
}

void Canvas::set_character_values(const std::vector<float>& values) {
  has_values_ = !values.empty() && static_cast<long>(values.size()) == character_vertices_;
  if (has_values_) {
    character_values_.allocate(values.data(), values.size() * sizeof(float), GL_DYNAMIC_DRAW);
    character_vao_.attribute(2, character_values_, 1);
  } else {
    character_vao_.constant(2, 0.0f);
  }
  glBindVertexArray(0);
}

void Canvas::set_cage(const Eigen::MatrixXd& C, const Eigen::MatrixXi& CF, const Eigen::MatrixXi& quads) {
  flatten_positions(C, cage_positions_cpu_);
  const std::vector<std::uint32_t> edges = unique_edges(flatten_triangles(CF), quads);
  cage_positions_.allocate(cage_positions_cpu_.data(), cage_positions_cpu_.size() * sizeof(float), GL_DYNAMIC_DRAW);
  cage_edges_.allocate(edges.data(), edges.size() * sizeof(std::uint32_t));
  cage_edge_index_count_ = static_cast<GLsizei>(edges.size());
  cage_vertices_ = C.rows();
  set_selection(std::vector<std::uint8_t>(static_cast<size_t>(C.rows()), 0));
}

void Canvas::update_cage(const Eigen::MatrixXd& C) {
  if (C.rows() != cage_vertices_) throw std::logic_error("Canvas::update_cage: vertex count changed");
  flatten_positions(C, cage_positions_cpu_);
  cage_positions_.update(cage_positions_cpu_.data(), cage_positions_cpu_.size() * sizeof(float));
}

void Canvas::set_selection(const std::vector<std::uint8_t>& selected) {
  std::vector<float> flags(static_cast<size_t>(cage_vertices_), 0.0f);
  for (size_t i = 0; i < flags.size() && i < selected.size(); ++i) flags[i] = selected[i] ? 1.0f : 0.0f;
  sphere_selected_.allocate(flags.data(), flags.size() * sizeof(float), GL_DYNAMIC_DRAW);
}

void Canvas::draw(const Camera& camera, const RenderOptions& o, const Viewport& vp) {
  glViewport(vp.x, vp.y, vp.width, vp.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, vp.y, vp.width, vp.height);
  glClearColor(o.background[0], o.background[1], o.background[2], o.transparent_background ? 0.0f : 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  const glm::mat4 view(camera.view_matrix());
  const glm::mat4 projection(camera.projection_matrix(double(vp.width) / std::max(vp.height, 1)));

  if (o.draw_character && character_index_count_ > 0) {
    const ShaderProgram& program = o.show_weights && has_values_ ? mesh_values_program_ : mesh_program_;
    program.use();
    set_matrices(program, view, projection);
    program.set("u_shading", o.shading == Shading::None ? 0 : o.shading == Shading::Flat ? 1 : 2);
    program.set("u_show_negative", o.show_negative ? 1 : 0);
    program.set("u_value_scale", o.weight_scale);
    program.set_vec3("u_colour", o.character_colour.data());
    program.set_vec3("u_negative_colour", o.negative_colour.data());
    // Push the surface back a little so the wireframe wins the depth test (only then: the offset
    // makes a software rasteriser noticeably slower).
    if (o.wireframe) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
    }
    if (o.cull_back_faces && character_front_face_ != 0) {
      glEnable(GL_CULL_FACE);
      glFrontFace(character_front_face_);
      glCullFace(GL_BACK);
    }
    character_vao_.bind();
    glDrawElements(GL_TRIANGLES, character_index_count_, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    if (o.wireframe && character_edge_index_count_ > 0) {
      line_program_.use();
      set_matrices(line_program_, view, projection);
      line_program_.set("u_depth_bias", 0.0f);
      line_program_.set("u_colour", o.wireframe_colour[0], o.wireframe_colour[1], o.wireframe_colour[2], 1.0f);
      character_edges_vao_.bind();
      glDrawElements(GL_LINES, character_edge_index_count_, GL_UNSIGNED_INT, nullptr);
    }
  }
  if (o.draw_cage && cage_edge_index_count_ > 0) {
    line_program_.use();
    set_matrices(line_program_, view, projection);
    line_program_.set("u_depth_bias", 0.0f);
    line_program_.set("u_colour", o.cage_colour[0], o.cage_colour[1], o.cage_colour[2], o.cage_colour[3]);
    cage_vao_.bind();
    glDrawElements(GL_LINES, cage_edge_index_count_, GL_UNSIGNED_INT, nullptr);
  }
  if (o.draw_cage && o.draw_handles && o.handle_radius > 0.0 && cage_vertices_ > 0) {
    sphere_program_.use();
    set_matrices(sphere_program_, view, projection);
    sphere_program_.set("u_radius", static_cast<float>(o.handle_radius));
    sphere_program_.set_vec3("u_colour", o.handle_colour.data());
    sphere_program_.set_vec3("u_selected_colour", o.selected_handle_colour.data());
    sphere_vao_.bind();
    glDrawElementsInstanced(GL_TRIANGLES, sphere_index_count_, GL_UNSIGNED_INT, nullptr,
                            static_cast<GLsizei>(cage_vertices_));
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

Image Canvas::render_image(const Camera& camera, const RenderOptions& options, int width, int height) {
  return render_offscreen(width, height, options.transparent_background, [&] {
    draw(camera, options, Viewport{0, 0, width, height});
  });
}

}  // namespace cagelab::render
