// SPDX-License-Identifier: GPL-3.0-or-later
// Camera: its frame, parse_camera's JSON, and the pinhole / orthographic projection and pixel rays.
#include "io/camera.h"

#include <cmath>
#include <cstddef>
#include <string>

#include "core/error.h"

namespace gf::io {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSize = 16384;

CameraVec3 sub(const CameraVec3& a, const CameraVec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
CameraVec3 add_scaled(const CameraVec3& a, const CameraVec3& b, double s) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
}
double dot(const CameraVec3& a, const CameraVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
CameraVec3 cross(const CameraVec3& a, const CameraVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const CameraVec3& a) { return std::sqrt(dot(a, a)); }
CameraVec3 normalised(const CameraVec3& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// Pixels per unit of the image plane at depth 1 (perspective) or per metre (orthographic).
double pixel_scale(const Camera& c) {
  if (c.ortho_height > 0) return c.height / c.ortho_height;
  return 0.5 * c.height / std::tan(0.5 * c.fov_deg * kPi / 180.0);
}

CameraVec3 read_vec3(const nlohmann::json& doc, const char* key, const std::string& where) {
  const nlohmann::json& v = doc.at(key);
  const std::string bad = std::string("camera: '") + key + "' must be an array of 3 finite numbers";
  if (!v.is_array() || v.size() != 3) throw InputError(where, bad);
  CameraVec3 out{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw InputError(where, bad);
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw InputError(where, bad);
  }
  return out;
}

double read_number(const nlohmann::json& doc, const char* key, const std::string& where) {
  const nlohmann::json& v = doc.at(key);
  if (!v.is_number()) throw InputError(where, std::string("camera: '") + key + "' must be a number");
  return v.get<double>();
}

}  // namespace

CameraVec3 Camera::forward() const { return normalised(sub(target, position)); }
CameraVec3 Camera::right() const { return normalised(cross(forward(), up)); }
// forward x right is unit already: the two are unit and orthogonal.
CameraVec3 Camera::down() const { return cross(forward(), right()); }

Camera parse_camera(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object()) throw InputError(where, "camera: the document must be a JSON object");
  Camera c;
  if (!doc.contains("position")) throw InputError(where, "camera: 'position' is missing");
  if (!doc.contains("target")) throw InputError(where, "camera: 'target' is missing");
  c.position = read_vec3(doc, "position", where);
  c.target = read_vec3(doc, "target", where);
  if (doc.contains("up")) c.up = read_vec3(doc, "up", where);

  const CameraVec3 view = sub(c.target, c.position);
  if (!(norm(view) > 0) || !std::isfinite(norm(view)))
    throw InputError(where, "camera: 'position' and 'target' must be distinct points");
  if (!(norm(c.up) > 0) || !std::isfinite(norm(c.up))) throw InputError(where, "camera: 'up' must not be zero");
  // sin of the angle between the two unit vectors; below ~0.06 degrees the frame is unstable.
  if (norm(cross(normalised(view), normalised(c.up))) < 1e-6)
    throw InputError(where, "camera: 'up' is parallel to the view direction (position to target)");

  const bool has_fov = doc.contains("fov"), has_ortho = doc.contains("ortho_height");
  if (has_fov && has_ortho)
    throw InputError(where, "camera: give 'fov' (perspective) or 'ortho_height' (orthographic), not both");
  if (has_fov) {
    c.fov_deg = read_number(doc, "fov", where);
    if (!(c.fov_deg > 0 && c.fov_deg < 180))
      throw InputError(where, "camera: 'fov' must be a vertical field of view in (0, 180) degrees, got " +
                                  std::to_string(c.fov_deg));
  }
  if (has_ortho) {
    c.ortho_height = read_number(doc, "ortho_height", where);
    if (!(c.ortho_height > 0) || !std::isfinite(c.ortho_height))
      throw InputError(
          where, "camera: 'ortho_height' must be a positive number of metres, got " + std::to_string(c.ortho_height));
  }

  if (doc.contains("size")) {
    const nlohmann::json& s = doc.at("size");
    const std::string bad =
        "camera: 'size' must be [width, height], whole pixels from 1 to " + std::to_string(kMaxSize);
    if (!s.is_array() || s.size() != 2) throw InputError(where, bad);
    int wh[2] = {0, 0};
    for (std::size_t i = 0; i < 2; ++i) {
      if (!s[i].is_number()) throw InputError(where, bad);
      const double v = s[i].get<double>();
      if (!(v >= 1 && v <= kMaxSize) || v != std::floor(v)) throw InputError(where, bad);
      wh[i] = static_cast<int>(v);
    }
    c.width = wh[0];
    c.height = wh[1];
  }
  return c;
}

bool project(const Camera& camera, const CameraVec3& p, double& x, double& y, double& depth) {
  const CameraVec3 f = camera.forward(), r = camera.right(), d = camera.down();
  const CameraVec3 v = sub(p, camera.position);
  depth = dot(v, f);
  const double s = pixel_scale(camera);
  if (camera.ortho_height > 0) {
    x = 0.5 * camera.width + s * dot(v, r);
    y = 0.5 * camera.height + s * dot(v, d);
    return true;
  }
  if (!(depth > 0)) return false;
  x = 0.5 * camera.width + s * dot(v, r) / depth;
  y = 0.5 * camera.height + s * dot(v, d) / depth;
  return true;
}

void pixel_ray(const Camera& camera, double x, double y, CameraVec3& origin, CameraVec3& direction) {
  const CameraVec3 f = camera.forward(), r = camera.right(), d = camera.down();
  const double s = pixel_scale(camera);
  const double u = (x - 0.5 * camera.width) / s, v = (y - 0.5 * camera.height) / s;
  if (camera.ortho_height > 0) {
    origin = add_scaled(add_scaled(camera.position, r, u), d, v);
    direction = f;
    return;
  }
  origin = camera.position;
  direction = normalised(add_scaled(add_scaled(f, r, u), d, v));
}

}  // namespace gf::io
