// SPDX-License-Identifier: GPL-3.0-or-later
// Point-in-mesh depth; see containment.h.
#include "abstraction/containment.h"

#include <algorithm>
#include <cmath>

#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::scale;
using mesh::sub;

// Moeller-Trumbore: does the ray p + t d, t > 0, cross triangle abc?
bool crosses(const Vec3& p, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = sub(b, a), e2 = sub(c, a), h = cross(d, e2);
  const double det = dot(e1, h);
  if (std::abs(det) < 1e-14) return false;
  const Vec3 s = sub(p, a);
  const double u = dot(s, h) / det;
  if (u < 0 || u > 1) return false;
  const Vec3 q = cross(s, e1);
  const double v = dot(d, q) / det;
  if (v < 0 || u + v > 1) return false;
  return dot(e2, q) / det > 0;
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(ap);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(sub(p, add(a, scale(ab, d1 / (d1 - d3)))));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(sub(p, add(a, scale(ac, d2 / (d2 - d6)))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm(sub(p, add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))))));
  const double denom = 1 / (va + vb + vc);
  return norm(sub(p, add(a, add(scale(ab, vb * denom), scale(ac, vc * denom)))));
}

}  // namespace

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
      hits += crosses(p, d, m.positions[m.triangles[t]], m.positions[m.triangles[t + 1]], m.positions[m.triangles[t + 2]]);
    inside += hits % 2;
  }
  if (inside < 2) return 0;
  double best = INFINITY;
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3)
    best = std::min(best, distance_to_triangle(p, m.positions[m.triangles[t]], m.positions[m.triangles[t + 1]],
                                               m.positions[m.triangles[t + 2]]));
  return std::isfinite(best) ? best : 0.0;
}

bool behind_plate(const TriangleMesh& m, const Vec3& p, double max_depth) {
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    const Vec3 &a = m.positions[m.triangles[t]], &b = m.positions[m.triangles[t + 1]], &c = m.positions[m.triangles[t + 2]];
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
