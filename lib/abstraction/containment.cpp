// SPDX-License-Identifier: GPL-3.0-or-later
// Point-in-mesh depth; see containment.h.
#include "abstraction/containment.h"

#include <algorithm>
#include <cmath>

#include "mesh/triangle.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::scale;
using mesh::sub;

double depth_inside(const TriangleMesh& m, const Vec3& p) {
  if (m.positions.empty()) return 0;
  Vec3 lo = m.positions[0], hi = lo;
  for (const Vec3& q : m.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  for (int k = 0; k < 3; ++k)
    if (p[k] < lo[k] || p[k] > hi[k]) return 0;
  static const Vec3 dirs[3] = {{0.5773, 0.5821, 0.5725}, {-0.6133, 0.2791, 0.7390}, {0.1907, -0.9316, 0.3095}};
  int inside = 0;
  for (const Vec3& d : dirs) {
    int hits = 0;
    for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3)
      hits += std::isfinite(mesh::ray_triangle(p, d, m.positions[m.triangles[t]], m.positions[m.triangles[t + 1]],
                                               m.positions[m.triangles[t + 2]]));
    inside += hits % 2;
  }
  if (inside < 2) return 0;
  double best = INFINITY;
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3)
    best = std::min(
        best, mesh::point_triangle_distance_squared(p, m.positions[m.triangles[t]], m.positions[m.triangles[t + 1]],
                                                    m.positions[m.triangles[t + 2]]));
  return std::isfinite(best) ? std::sqrt(best) : 0.0;
}

bool behind_plate(const TriangleMesh& m, const Vec3& p, double max_depth) {
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    const Vec3 &a = m.positions[m.triangles[t]], &b = m.positions[m.triangles[t + 1]],
               &c = m.positions[m.triangles[t + 2]];
    const Vec3 n = cross(sub(b, a), sub(c, a));
    const double len = norm(n);
    if (!(len > 0)) continue;
    const Vec3 u = scale(n, 1.0 / len);
    const double depth = -dot(sub(p, a), u);  // > 0 behind
    if (depth < 0 || depth > max_depth) continue;
    const Vec3 q = add(p, scale(u, depth));  // p on the plane
    // Inside the triangle: the same side of every edge.
    if (dot(cross(sub(b, a), sub(q, a)), u) >= 0 && dot(cross(sub(c, b), sub(q, b)), u) >= 0 &&
        dot(cross(sub(a, c), sub(q, c)), u) >= 0)
      return true;
  }
  return false;
}

}  // namespace gf::abstraction
