// SPDX-License-Identifier: GPL-3.0-or-later
// Base shape substitution (thesis 3.5.1-3.5.2); see relief.h.
#include "abstraction/relief.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/error.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

bool inside_convex(const std::vector<Vec2>& poly, const Vec2& p) {
  if (poly.size() < 3) return false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    if ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < 0) return false;
  }
  return true;
}

}  // namespace

double planarity(const Members& m) { return m.pca.sigma[1] > 0 ? m.pca.sigma[2] / m.pca.sigma[1] : 1.0; }

Relief base_shape(const mesh::Model& model, const Members& m, const FrontOf& front, const ReliefOptions& options) {
  Relief r;
  r.planarity = planarity(m);
  const bool given = norm(options.normal) > 0;
  if (!given && r.planarity > 0.1) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the group is not on a plane: sigma3/sigma2 = %.3f (a base shape needs at most 0.1)",
                  r.planarity);
    throw InputError("", buf);
  }
  // Frame: n to the outside, e1 horizontal where it can be.
  const Vec3 o = m.pca.mean;
  const Vec3 n = given ? normalised(options.normal, Vec3{0, 0, 1}) : outward_normal(m, front);
  const Vec3 horizontal = cross(Vec3{0, 0, 1}, n);
  const Vec3 e1 = norm(horizontal) > 0.1 ? normalised(horizontal, m.pca.axes[0]) : m.pca.axes[0];
  const Vec3 e2 = cross(n, e1);
  auto to2 = [&](const Vec3& p) { return Vec2{dot(sub(p, o), e1), dot(sub(p, o), e2)}; };

  std::vector<Vec2> all;
  for (const Vec3& p : m.soup.positions) all.push_back(to2(p));
  const std::vector<Vec2> hull = convex_hull_2d(all);
  if (hull.size() < 3) throw InputError("", "the group's vertices lie on a line: no plate holds them");
  for (std::size_t i = 0; i < hull.size(); ++i)
    for (std::size_t j = i + 1; j < hull.size(); ++j)
      r.diameter = std::max(r.diameter, std::hypot(hull[i][0] - hull[j][0], hull[i][1] - hull[j][1]));
  r.thickness = std::max(0.02 * r.diameter, options.min_thickness);
  // d at most t / 2: an engraving never reaches the plate's back.
  r.depth = options.depth > 0 ? std::min(options.depth, r.thickness / 2) : r.thickness / 2;
  const double d = r.depth, t = r.thickness;

  // Outlines and heights: the front-most offset, compressed into [-d, d].
  std::vector<std::vector<Vec2>> outlines;
  std::vector<double> offset;
  std::vector<bool> flat;
  for (const std::uint32_t id : m.ids) {
    const mesh::Element& e = model.elements.at(id);
    std::vector<Vec2> pts;
    double front = -INFINITY, back = INFINITY;
    for (const Vec3& p : e.positions) {
      pts.push_back(to2(p));
      front = std::max(front, dot(sub(p, o), n)), back = std::min(back, dot(sub(p, o), n));
    }
    std::vector<Vec2> outline = convex_hull_2d(pts);
    if (outline.size() < 3) continue;  // a part without area in the plane leaves no mark
    outlines.push_back(std::move(outline));
    offset.push_back(front);
    flat.push_back(front - back < 0.01);
  }
  double largest = 0;
  for (const double x : offset) largest = std::max(largest, std::abs(x));
  std::vector<double> height(offset.size());
  for (std::size_t i = 0; i < offset.size(); ++i) {
    double h = largest > d ? offset[i] * d / largest : offset[i];
    if (std::abs(h) < d / 4) h = d / 4;
    if (!options.plate) h = std::max(h, d / 4);
    height[i] = h;
    (h > 0 ? r.raised : r.engraved) += 1;
  }
  auto at = [&](const Vec2& q, double h) { return add(o, add(add(scale(e1, q[0]), scale(e2, q[1])), scale(n, h))); };
  if (!options.plate) {
    // One closed prism per member: the outline (counter-clockwise in e1, e2)
    // at h facing n, at 0 facing back, and a quad per edge facing out.
    for (std::size_t i = 0; i < outlines.size(); ++i) {
      const std::vector<Vec2>& poly = outlines[i];
      const auto base = static_cast<std::uint32_t>(r.mesh.positions.size());
      const auto m3 = static_cast<std::uint32_t>(poly.size());
      for (const Vec2& q : poly) r.mesh.positions.push_back(at(q, height[i]));
      for (const Vec2& q : poly) r.mesh.positions.push_back(at(q, 0));
      for (std::uint32_t k = 1; k + 1 < m3; ++k) {
        r.mesh.triangles.insert(r.mesh.triangles.end(), {base, base + k, base + k + 1});
        if (!flat[i]) r.mesh.triangles.insert(r.mesh.triangles.end(), {base + m3, base + m3 + k + 1, base + m3 + k});
      }
      if (flat[i]) {
        r.mesh.positions.resize(base + m3);  // the outline face only
        continue;
      }
      for (std::uint32_t k = 0; k < m3; ++k) {
        const std::uint32_t a = k, b = (k + 1) % m3;
        r.mesh.triangles.insert(r.mesh.triangles.end(), {base + a, base + m3 + a, base + m3 + b});
        r.mesh.triangles.insert(r.mesh.triangles.end(), {base + a, base + m3 + b, base + b});
      }
    }
    return r;
  }

  const Subdivision sub2 = constrained_triangulation(hull, outlines);
  const std::size_t nt = sub2.triangles.size() / 3;
  std::vector<double> tri_h(nt, 0.0);
  for (std::size_t t3 = 0; t3 < nt; ++t3) {
    const Vec2 &a = sub2.points[sub2.triangles[3 * t3]], &b = sub2.points[sub2.triangles[3 * t3 + 1]],
               &c = sub2.points[sub2.triangles[3 * t3 + 2]];
    const Vec2 g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    double best = 0;
    for (std::size_t i = 0; i < outlines.size(); ++i)
      if (inside_convex(outlines[i], g) && std::abs(height[i]) > std::abs(best)) best = height[i];
    tri_h[t3] = best;
  }

  // Heights met at each 2D point: its triangles', and the back for points on the rim.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>>
      edge_tris;  // undirected edge -> triangles
  for (std::size_t t3 = 0; t3 < nt; ++t3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = sub2.triangles[3 * t3 + k], b = sub2.triangles[3 * t3 + (k + 1) % 3];
      edge_tris[{std::min(a, b), std::max(a, b)}].push_back(t3);
    }
  std::vector<std::set<double>> levels(sub2.points.size());
  for (std::size_t t3 = 0; t3 < nt; ++t3)
    for (int k = 0; k < 3; ++k) levels[sub2.triangles[3 * t3 + k]].insert(tri_h[t3]);
  for (const auto& [edge, tris] : edge_tris)
    if (tris.size() == 1) levels[edge.first].insert(-t), levels[edge.second].insert(-t);

  std::map<std::pair<std::uint32_t, double>, std::uint32_t> vertex;
  auto v = [&](std::uint32_t p, double h) {
    const auto [it, fresh] = vertex.try_emplace({p, h}, static_cast<std::uint32_t>(r.mesh.positions.size()));
    if (fresh) {
      r.mesh.positions.push_back(at(sub2.points[p], h));
    }
    return it->second;
  };
  // Top: each triangle at its height (counter-clockwise in e1, e2 = facing n).
  for (std::size_t t3 = 0; t3 < nt; ++t3)
    for (int k = 0; k < 3; ++k) r.mesh.triangles.push_back(v(sub2.triangles[3 * t3 + k], tri_h[t3]));
  // Back: the same triangles at -t, turned.
  for (std::size_t t3 = 0; t3 < nt; ++t3)
    for (int k = 2; k >= 0; --k) r.mesh.triangles.push_back(v(sub2.triangles[3 * t3 + k], -t));
  // Walls, seen from the higher side: along the higher triangle's edge a -> b
  // the wall faces to the right (away from it). Columns are split at every
  // height met at a and b, and zipped.
  for (std::size_t t3 = 0; t3 < nt; ++t3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = sub2.triangles[3 * t3 + k], b = sub2.triangles[3 * t3 + (k + 1) % 3];
      const auto& tris = edge_tris.at({std::min(a, b), std::max(a, b)});
      double lo = -t;
      if (tris.size() == 2) {
        const std::size_t other = tris[0] == t3 ? tris[1] : tris[0];
        lo = tri_h[other];
      }
      const double hi = tri_h[t3];
      if (!(hi > lo)) continue;
      std::vector<double> ca, cb;
      for (const double h : levels[a])
        if (h >= lo && h <= hi) ca.push_back(h);
      for (const double h : levels[b])
        if (h >= lo && h <= hi) cb.push_back(h);
      std::size_t i = 0, j = 0;
      while (i + 1 < ca.size() || j + 1 < cb.size()) {
        const bool up_b = i + 1 >= ca.size() || (j + 1 < cb.size() && cb[j + 1] <= ca[i + 1]);
        if (up_b) {
          r.mesh.triangles.insert(r.mesh.triangles.end(), {v(a, ca[i]), v(b, cb[j]), v(b, cb[j + 1])});
          ++j;
        } else {
          r.mesh.triangles.insert(r.mesh.triangles.end(), {v(a, ca[i]), v(b, cb[j]), v(a, ca[i + 1])});
          ++i;
        }
      }
    }
  return r;
}

}  // namespace gf::abstraction
