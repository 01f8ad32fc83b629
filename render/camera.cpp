#include "render/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cagelab/io/atomic_write.h"
#include "cagelab/unit_quaternion.h"
#include "cagelab/value_limits.h"

namespace cagelab::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
const glm::dvec3 kWorldUp{0.0, 1.0, 0.0};
}  // namespace

glm::dquat default_camera_rotation() {
  const glm::dquat yaw = glm::angleAxis(glm::radians(25.0), kWorldUp);
  const glm::dquat pitch = glm::angleAxis(glm::radians(-12.0), glm::dvec3(1, 0, 0));
  return glm::normalize(yaw * pitch);
}

glm::dvec3 Camera::right() const { return rotation * glm::dvec3(1, 0, 0); }
glm::dvec3 Camera::up() const { return rotation * glm::dvec3(0, 1, 0); }
glm::dvec3 Camera::forward() const { return rotation * glm::dvec3(0, 0, -1); }
glm::dvec3 Camera::eye() const { return target - distance * forward(); }

glm::dmat4 Camera::view_matrix() const {
  const glm::dmat4 R = glm::mat4_cast(glm::conjugate(rotation));
  return glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, -distance)) * R * glm::translate(glm::dmat4(1.0), -target);
}

double Camera::far_plane() const {
  const double r = std::max(scene_radius, 1e-12);
  const double d = glm::dot(scene_centre - eye(), forward());
  return std::max(d + 1.5 * r, 1e-9);
}

double Camera::near_plane() const {
  const double r = std::max(scene_radius, 1e-12);
  const double d = glm::dot(scene_centre - eye(), forward());
  return std::max(d - 1.5 * r, far_plane() * 1e-4);
}

glm::dmat4 Camera::projection_matrix(double aspect) const {
  return glm::perspective(glm::radians(fov_y_degrees), std::max(aspect, 1e-6), near_plane(), far_plane());
}

void Camera::orbit(double dx, double dy, double height) {
  const double k = kPi / std::max(height, 1.0);  // half a turn per viewport height
  const glm::dquat yaw = glm::angleAxis(-dx * k, kWorldUp);
  const glm::dquat pitch = glm::angleAxis(-dy * k, glm::dvec3(1, 0, 0));
  rotation = glm::normalize(yaw * rotation * pitch);
}

double Camera::pixel_size_at(const glm::dvec3& p, double height) const {
  const double depth = std::max(glm::dot(p - eye(), forward()), near_plane());
  return 2.0 * depth * std::tan(glm::radians(fov_y_degrees) * 0.5) / std::max(height, 1.0);
}

void Camera::pan(double dx, double dy, double height) {
  const double s = pixel_size_at(target, height);
  target += (-dx * s) * right() + (dy * s) * up();
}

void Camera::zoom(double notches) { distance = std::clamp(distance * std::pow(0.9, notches), 1e-9, 1e12); }

void Camera::frame(const glm::dvec3& box_min, const glm::dvec3& box_max, double aspect) {
  target = 0.5 * (box_min + box_max);
  const double radius = std::max(0.5 * glm::length(box_max - box_min), 1e-9);
  scene_radius = radius;
  scene_centre = target;
  const double half_y = glm::radians(fov_y_degrees) * 0.5;
  const double half_x = std::atan(std::tan(half_y) * std::max(aspect, 1e-6));
  const double half = std::min(half_x, half_y);
  distance = radius / std::sin(half) * 1.02;
}

glm::dvec3 Camera::project(const glm::dvec3& p, double width, double height) const {
  const glm::dvec4 c = projection_matrix(width / std::max(height, 1.0)) * view_matrix() * glm::dvec4(p, 1.0);
  if (c.w <= 1e-300) return {0.0, 0.0, -1.0};
  const glm::dvec3 ndc = glm::dvec3(c) / c.w;
  return {(ndc.x * 0.5 + 0.5) * width, (0.5 - ndc.y * 0.5) * height, ndc.z * 0.5 + 0.5};
}

Ray Camera::ray(double x, double y, double width, double height) const {
  const double aspect = width / std::max(height, 1.0);
  const double t = std::tan(glm::radians(fov_y_degrees) * 0.5);
  const double nx = (2.0 * x / std::max(width, 1.0) - 1.0) * t * aspect;
  const double ny = (1.0 - 2.0 * y / std::max(height, 1.0)) * t;
  Ray r;
  r.origin = eye();
  r.direction = glm::normalize(forward() + nx * right() + ny * up());
  return r;
}

std::string Camera::to_json() const {
  nlohmann::json j;
  j["cagelab_camera"] = 1;
  j["target"] = {target.x, target.y, target.z};
  j["distance"] = distance;
  j["rotation"] = {rotation.w, rotation.x, rotation.y, rotation.z};
  j["fov_y_degrees"] = fov_y_degrees;
  const glm::dvec3 e = eye(), u = up();
  j["eye"] = {e.x, e.y, e.z};
  j["up"] = {u.x, u.y, u.z};
  return j.dump(2) + "\n";
}

namespace {

bool read_vec(const nlohmann::json& j, const char* key, int n, double* out, std::string& why) {
  if (!j.contains(key)) {
    why = std::string("missing \"") + key + "\"";
    return false;
  }
  const auto& a = j.at(key);
  if (!a.is_array() || static_cast<int>(a.size()) != n) {
    why = std::string("\"") + key + "\" must be an array of " + std::to_string(n) + " numbers";
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!a[static_cast<size_t>(i)].is_number()) {
      why = std::string("\"") + key + "\" must hold numbers";
      return false;
    }
    out[i] = a[static_cast<size_t>(i)].get<double>();
    if (!std::isfinite(out[i])) {
      why = std::string("\"") + key + "\" is not finite";
      return false;
    }
  }
  return true;
}

}  // namespace

Status Camera::from_json(const std::string& text, const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::error(name + ": not a camera (expected a JSON object)");
  if (!j.contains("cagelab_camera")) return Status::error(name + ": not a CageLab camera (no \"cagelab_camera\")");
  double t[3], d = 0, fov = 35.0;
  std::array<double, 4> q;
  std::string why;
  if (!read_vec(j, "target", 3, t, why) || !read_vec(j, "rotation", 4, q.data(), why))
    return Status::error(name + ": " + why);
  if (!j.contains("distance") || !j["distance"].is_number()) return Status::error(name + ": missing \"distance\"");
  d = j["distance"].get<double>();
  if (!std::isfinite(d) || d <= 0.0) return Status::error(name + ": \"distance\" must be a positive number");
  if (d > kMaxCameraDistance) return Status::error(name + ": " + too_large_text("\"distance\"", d, kMaxCameraDistance));
  for (int i = 0; i < 3; ++i)
    if (!within_limit(t[i], kMaxCoordinate))
      return Status::error(name + ": " + too_large_text("\"target\"", t[i], kMaxCoordinate));
  if (j.contains("fov_y_degrees")) {
    if (!j["fov_y_degrees"].is_number()) return Status::error(name + ": \"fov_y_degrees\" must be a number");
    fov = j["fov_y_degrees"].get<double>();
    if (!std::isfinite(fov) || fov < 1.0 || fov > 170.0)
      return Status::error(name + ": \"fov_y_degrees\" must lie between 1 and 170");
  }
  if (!unit_quaternion(q)) return Status::error(name + ": \"rotation\" is not a rotation (zero quaternion)");
  target = {t[0], t[1], t[2]};
  rotation = glm::dquat(q[0], q[1], q[2], q[3]);
  distance = d;
  fov_y_degrees = fov;
  return Status::success();
}

Status read_camera(const std::string& path, Camera& out) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Status::error(path + ": is a folder, not a camera file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (1u << 20)) return Status::error(path + ": too large for a camera file");
  return out.from_json(ss.str(), path);
}

Status write_camera(const std::string& path, const Camera& camera) {
  return write_file_atomically(path, camera.to_json());
}

}  // namespace cagelab::render
