// SPDX-License-Identifier: GPL-3.0-or-later
// Point and ray queries on one triangle; see triangle.h.
#include "mesh/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/vec3.h"

namespace gf::mesh {

double point_triangle_distance_squared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto d2 = [&](const Vec3& q) {
    const Vec3 d = sub(p, q);
    return dot(d, d);
  };
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2v = dot(ac, ap);
  if (d1 <= 0 && d2v <= 0) return d2(a);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return d2(b);
  const double vc = d1 * d4 - d3 * d2v;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return d2(add(a, scale(ab, d1 / (d1 - d3))));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return d2(c);
  const double vb = d5 * d2v - d1 * d6;
  if (vb <= 0 && d2v >= 0 && d6 <= 0) return d2(add(a, scale(ac, d2v / (d2v - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return d2(add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double sum = va + vb + vc;  // |ab x ac|^2; a sliver can round it to 0
  if (!(sum > 0)) return std::min({d2(a), d2(b), d2(c)});
  return d2(add(a, add(scale(ab, vb / sum), scale(ac, vc / sum))));
}

double ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double none = std::numeric_limits<double>::infinity();
  const Vec3 e1 = sub(b, a), e2 = sub(c, a);
  const Vec3 p = cross(direction, e2);
  const double det = dot(e1, p);
  if (det == 0 || !std::isfinite(det)) return none;
  const double inv = 1.0 / det;
  const Vec3 s = sub(origin, a);
  const double u = dot(s, p) * inv;
  if (u < 0 || u > 1) return none;
  const Vec3 q = cross(s, e1);
  const double v = dot(direction, q) * inv;
  if (v < 0 || u + v > 1) return none;
  const double t = dot(e2, q) * inv;
  return t > 0 ? t : none;
}

}  // namespace gf::mesh
