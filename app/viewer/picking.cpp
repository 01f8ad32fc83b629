#include "app/viewer/picking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "app/state/commands.h"

namespace cagelab::app {

namespace {
glm::dvec3 to_glm(const Eigen::RowVector3d& p) { return {p[0], p[1], p[2]}; }
}  // namespace

Eigen::Vector3d project_to_canvas(const AppState& s, const Eigen::RowVector3d& p) {
  const glm::dvec3 q = s.view.camera.project(to_glm(p), s.ui.canvas_width, s.ui.canvas_height);
  return {q.x, q.y, q.z};
}

int pick_handle(const AppState& s, double x, double y) {
  if (!s.has_cage()) return -1;
  const Eigen::MatrixXd& C = s.document.cage_pose;
  const double radius = handle_radius(s);
  const double min_pixels = 6.0 * s.ui.pixel_scale;
  int best = -1;
  double best_depth = std::numeric_limits<double>::infinity();
  for (long i = 0; i < C.rows(); ++i) {
    const Eigen::Vector3d q = project_to_canvas(s, C.row(i));
    if (q.z() < 0.0 || q.z() > 1.0) continue;
    const double r = std::max(min_pixels, radius / s.view.camera.pixel_size_at(to_glm(C.row(i)), s.ui.canvas_height));
    const double d2 = (q.x() - x) * (q.x() - x) + (q.y() - y) * (q.y() - y);
    if (d2 <= r * r && q.z() < best_depth) {
      best_depth = q.z();
      best = static_cast<int>(i);
    }
  }
  return best;
}

int pick_pin(const AppState& s, double x, double y) {
  const Eigen::MatrixXd P = pinned_vertex_positions(s);
  const double r = kPinRadiusPixels * s.ui.pixel_scale + 2.0;
  int best = -1;
  double best_depth = std::numeric_limits<double>::infinity();
  for (long k = 0; k < P.rows(); ++k) {
    const Eigen::Vector3d q = project_to_canvas(s, P.row(k));
    if (q.z() < 0.0 || q.z() > 1.0) continue;
    const double d2 = (q.x() - x) * (q.x() - x) + (q.y() - y) * (q.y() - y);
    if (d2 <= r * r && q.z() < best_depth) {
      best_depth = q.z();
      best = static_cast<int>(k);
    }
  }
  return best;
}

std::vector<int> handles_in_rectangle(const AppState& s, double x0, double y0, double x1, double y1) {
  if (!s.has_cage()) return {};
  return points_in_rectangle(s.view.camera, s, s.document.cage_pose, x0, y0, x1, y1);
}

std::vector<int> points_in_rectangle(const render::Camera& cam, const AppState& s, const Eigen::MatrixXd& P, double x0,
                                     double y0, double x1, double y1) {
  std::vector<int> out;
  const double lx = std::min(x0, x1), hx = std::max(x0, x1), ly = std::min(y0, y1), hy = std::max(y0, y1);
  for (long i = 0; i < P.rows(); ++i) {
    const glm::dvec3 q = cam.project(to_glm(P.row(i)), s.ui.canvas_width, s.ui.canvas_height);
    if (q.z < 0.0 || q.z > 1.0) continue;
    if (q.x >= lx && q.x <= hx && q.y >= ly && q.y <= hy) out.push_back(static_cast<int>(i));
  }
  return out;
}

int probe_vertex(const AppState& s, double x, double y) {
  if (!s.has_character()) return -1;
  const Eigen::MatrixXd& V = character_vertices(s);
  const Eigen::MatrixXi& F = s.document.character->F;
  const render::Ray ray = s.view.camera.ray(x, y, s.ui.canvas_width, s.ui.canvas_height);
  const Eigen::Vector3d o(ray.origin.x, ray.origin.y, ray.origin.z);
  const Eigen::Vector3d d(ray.direction.x, ray.direction.y, ray.direction.z);
  double best_t = std::numeric_limits<double>::infinity();
  long best_f = -1;
  double best_u = 0, best_v = 0;
  // Möller–Trumbore against every triangle; the tolerance is relative to each triangle's size.
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose();
    const Eigen::Vector3d e1 = V.row(F(f, 1)).transpose() - a;
    const Eigen::Vector3d e2 = V.row(F(f, 2)).transpose() - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::fabs(det) <= 1e-14 * e1.squaredNorm()) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d tv = o - a;
    const double u = tv.dot(p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = tv.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) * inv;
    if (t > 0.0 && t < best_t) {
      best_t = t;
      best_f = f;
      best_u = u;
      best_v = v;
    }
  }
  if (best_f < 0) return -1;
  const double w0 = 1.0 - best_u - best_v;
  if (w0 >= best_u && w0 >= best_v) return F(best_f, 0);
  return best_u >= best_v ? F(best_f, 1) : F(best_f, 2);
}

}  // namespace cagelab::app
