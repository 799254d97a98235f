// A camera for view-dependent work (abstract's strokes, lod-chain's
// --camera): where it stands, where it looks, and the image it sees.
//
// JSON: {"position": [x, y, z], "target": [x, y, z], "up": [0, 0, 1],
//        "fov": 40 | "ortho_height": 20, "size": [width, height]}
// in the model's frame (metres, z up). `up` is optional ([0, 0, 1]); give
// `fov` (vertical field of view, degrees, in (0, 180)) for a perspective
// camera or `ortho_height` (metres of the image's height, > 0) for an
// orthographic one, not both (neither: fov 40); `size` in pixels (default
// [1024, 768]). Pixels: x to the right, y down, origin at the top left
// corner of the image, pixel (i, j) covering [i, i+1) x [j, j+1).
//
// Bad input throws InputError(where, ...): a missing or non-finite
// position or target, position == target, up zero or parallel to the view, both
// or a bad fov / ortho_height, a size below 1 x 1 or above 16384 (or not
// whole pixels). Other keys are ignored.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace gf::io {

using CameraVec3 = std::array<double, 3>;

struct Camera {
  CameraVec3 position{0, -10, 0}, target{0, 0, 0}, up{0, 0, 1};
  double fov_deg = 40;      // perspective when ortho_height == 0
  double ortho_height = 0;  // metres; > 0 = orthographic
  int width = 1024, height = 768;

  // The camera's frame: forward (unit, towards the target), right, down
  // (image y), all unit and orthogonal.
  CameraVec3 forward() const;
  CameraVec3 right() const;
  CameraVec3 down() const;
};

Camera parse_camera(const nlohmann::json& doc, const std::string& where);

// The pixel position of a world point and its depth along forward (metres);
// false when the point is behind the camera (depth <= 0, perspective; x, y
// are then left as they were). Orthographic: always true, depth may be < 0.
bool project(const Camera& camera, const CameraVec3& p, double& x, double& y, double& depth);

// The ray through image point (x, y) (pixel units, e.g. i + 0.5 for a pixel
// centre): origin and unit direction. Perspective: the origin is the
// position; orthographic: the point on the camera's plane, direction forward.
void pixel_ray(const Camera& camera, double x, double y, CameraVec3& origin, CameraVec3& direction);

}  // namespace gf::io
