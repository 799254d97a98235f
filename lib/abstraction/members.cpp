// SPDX-License-Identifier: GPL-3.0-or-later
#include "abstraction/members.h"

#include <algorithm>
#include <cmath>

#include "mesh/vec3.h"

namespace gf::abstraction {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

Members gather_members(const mesh::Model& model, const std::vector<std::uint32_t>& ids) {
  Members m;
  m.ids = ids;
  bool first = true;
  for (const std::uint32_t id : ids) {
    const mesh::Element& e = model.elements.at(id);
    const auto base = static_cast<std::uint32_t>(m.soup.positions.size());
    for (const Vec3& p : e.positions) {
      m.soup.positions.push_back(p);
      if (first) m.lo = m.hi = p, first = false;
      for (int k = 0; k < 3; ++k) m.lo[k] = std::min(m.lo[k], p[k]), m.hi[k] = std::max(m.hi[k], p[k]);
    }
    for (const std::uint32_t t : e.triangles) m.soup.triangles.push_back(base + t);
  }
  m.triangles = m.soup.triangle_count();
  m.diagonal = norm(sub(m.hi, m.lo));
  m.pca = mesh::point_pca(m.soup.positions);
  for (int k = 0; k < 3; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : m.soup.positions) {
      const double x = dot(sub(p, m.pca.mean), m.pca.axes[k]);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    m.extents[k] = m.soup.positions.empty() ? 0.0 : hi - lo;
  }
  return m;
}

bool is_flat(const Members& m, double abs_tol, double rel_tol) {
  return m.extents[2] <= std::max(abs_tol, rel_tol * m.extents[1]);
}

FrontOf away_from(const Vec3& centre) {
  return [centre](const Vec3& point, const Vec3& n) -> Vec3 {
    const double side = dot(sub(point, centre), n);
    if (std::abs(side) < 1e-9) return n[2] < 0 ? scale(n, -1.0) : n;
    return side < 0 ? scale(n, -1.0) : n;
  };
}

Vec3 outward_normal(const Members& m, const FrontOf& front) { return front(m.pca.mean, m.pca.axes[2]); }

Vec3 mean_outward_normal(const Members& m, const FrontOf& front) {
  // Sum of area x n n^T: its main eigenvector is the way most of the
  // surface faces, whichever way each triangle is wound.
  mesh::Mat3 a{};
  double total = 0;
  const auto& P = m.soup.positions;
  const auto& T = m.soup.triangles;
  for (std::size_t t = 0; t + 2 < T.size(); t += 3) {
    const Vec3 &p = P[T[t]], &q = P[T[t + 1]], &r = P[T[t + 2]];
    const Vec3 c = cross(sub(q, p), sub(r, p));
    const double twice = norm(c);
    if (!(twice > 0)) continue;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] += 0.5 * c[i] * c[j] / twice;
    total += 0.5 * twice;
  }
  if (!(total > 0)) return outward_normal(m, front);
  Vec3 w;
  mesh::Mat3 v;
  mesh::symmetric_eigen3(a, w, v);
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (w[k] > w[best]) best = k;
  return front(m.pca.mean, Vec3{v[0][best], v[1][best], v[2][best]});
}

Vec3 surface_centroid(const mesh::Element& e) {
  if (e.positions.empty()) return {0, 0, 0};
  // Relative to the first vertex: precision for georeferenced data.
  const Vec3 o = e.positions[0];
  Vec3 first{0, 0, 0};
  double area = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    const Vec3 a = sub(e.positions[e.triangles[t]], o), b = sub(e.positions[e.triangles[t + 1]], o),
               c = sub(e.positions[e.triangles[t + 2]], o);
    const double w = 0.5 * norm(cross(sub(b, a), sub(c, a)));
    area += w;
    first = add(first, scale(add(add(a, b), c), w / 3.0));
  }
  if (area > 0) return add(o, scale(first, 1.0 / area));
  Vec3 mean{0, 0, 0};
  for (const Vec3& p : e.positions) mean = add(mean, scale(p, 1.0 / static_cast<double>(e.positions.size())));
  return mean;
}

double surface_area(const TriangleMesh& m) {
  double area = 0;
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    const Vec3& a = m.positions[m.triangles[t]];
    area += 0.5 * norm(cross(sub(m.positions[m.triangles[t + 1]], a), sub(m.positions[m.triangles[t + 2]], a)));
  }
  return area;
}

}  // namespace gf::abstraction
