// Arithmetic on mesh::Vec3 (std::array<double, 3>), shared by the mesh and
// gestalt code.
#pragma once

#include <cmath>

#include "mesh/model.h"

namespace gf::mesh {

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
// a / |a|, or `fallback` for a zero (or NaN) vector.
inline Vec3 normalised(const Vec3& a, const Vec3& fallback) {
  const double l = norm(a);
  return l > 0 ? scale(a, 1.0 / l) : fallback;
}

}  // namespace gf::mesh
