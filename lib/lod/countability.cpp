// SPDX-License-Identifier: GPL-3.0-or-later
// Countability of a wall's windows in a level of detail; see countability.h.
#include "lod/countability.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "mesh/pca.h"
#include "mesh/vec3.h"

namespace gf::lod {

namespace {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

// Pixel coordinates (column, row; pixel centres at k + 0.5) of a point.
std::array<double, 2> to_pixel(const ViewSet& v, const ImageBasis& b, const Vec3& p) {
  const double px = 2.0 * v.radius / static_cast<double>(v.resolution);
  const Vec3 q = sub(p, v.centre);
  return {(dot(q, b.right) + v.radius) / px, (v.radius - dot(q, b.up)) / px};
}

// Inside a counter-clockwise or clockwise convex polygon, grown by `grow` px.
bool inside(const std::vector<std::array<double, 2>>& poly, double x, double y, double grow) {
  if (poly.size() < 3) return false;
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto &a = poly[i], &b = poly[(i + 1) % poly.size()];
    area += a[0] * b[1] - b[0] * a[1];
  }
  const double sign = area >= 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto &a = poly[i], &b = poly[(i + 1) % poly.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1], len = std::hypot(ex, ey);
    if (!(len > 0)) continue;
    const double side = sign * (ex * (y - a[1]) - ey * (x - a[0])) / len;  // > 0 inside
    if (side < -grow) return false;
  }
  return true;
}

// Areas of the 4-connected components of `mask` (res x res, row-major), in scan order.
std::vector<int> component_areas(const std::vector<std::uint8_t>& mask, int res) {
  std::vector<int> areas;
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < mask.size(); ++start) {
    if (!mask[start] || seen[start]) continue;
    int area = 0;
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      ++area;
      const int r = static_cast<int>(p / static_cast<std::size_t>(res)),
                c = static_cast<int>(p % static_cast<std::size_t>(res));
      const int nr[4] = {r - 1, r + 1, r, r}, nc[4] = {c, c, c - 1, c + 1};
      for (int k = 0; k < 4; ++k) {
        if (nr[k] < 0 || nc[k] < 0 || nr[k] >= res || nc[k] >= res) continue;
        const std::size_t q =
            static_cast<std::size_t>(nr[k]) * static_cast<std::size_t>(res) + static_cast<std::size_t>(nc[k]);
        if (mask[q] && !seen[q]) seen[q] = 1, stack.push_back(q);
      }
    }
    areas.push_back(area);
  }
  return areas;
}

// The group's pixels in `model`'s view: its class, inside its hull.
std::vector<int> group_components(const mesh::Model& model, const CountGroup& g,
                                  const abstraction::CategoryRules& rules) {
  const ViewBuffers buf = view_buffers(model, g.view).front();
  const int res = g.view.resolution;
  std::vector<std::string> cls(model.elements.size());
  for (std::size_t i = 0; i < model.elements.size(); ++i)
    cls[i] = abstraction::part_class(rules, model.elements[i].label);
  std::vector<std::uint8_t> mask(buf.hit.size(), 0);
  for (int r = 0; r < res; ++r)
    for (int c = 0; c < res; ++c) {
      const std::size_t p = static_cast<std::size_t>(r) * static_cast<std::size_t>(res) + static_cast<std::size_t>(c);
      const std::int32_t e = buf.element[p];
      if (!buf.hit[p] || e < 0 || cls[static_cast<std::size_t>(e)] != g.part_class) continue;
      mask[p] = inside(g.hull, c + 0.5, r + 0.5, 1.0) ? 1 : 0;
    }
  return component_areas(mask, res);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Count count_of(const std::vector<int>& areas, const CountGroup& g) {
  Count out;
  std::vector<double> kept;
  for (const int a : areas)
    if (a >= 0.25 * g.median_area0) kept.push_back(a);
  out.count = static_cast<int>(kept.size());
  if (kept.size() >= 2) {
    double mean = 0, var = 0;
    for (const double a : kept) mean += a;
    mean /= static_cast<double>(kept.size());
    for (const double a : kept) var += (a - mean) * (a - mean);
    out.cv = std::sqrt(var / static_cast<double>(kept.size())) / mean;
  }
  out.countable = out.count >= std::min(3, g.count0) && out.cv <= std::max(0.5, 1.2 * g.cv0);
  return out;
}

}  // namespace

std::vector<CountGroup> count_groups(const mesh::Model& level0, const abstraction::CategoryRules& rules,
                                     const std::string& part_class) {
  std::vector<CountGroup> out;
  if (level0.elements.empty()) return out;
  Vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : level0.elements)
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const Vec3 centre = scale(add(lo, hi), 0.5);

  // Parts of the class, with their outward normals and centroids.
  struct Part {
    std::uint32_t id;
    Vec3 normal, centroid;
  };
  std::vector<Part> parts;
  for (std::uint32_t i = 0; i < level0.elements.size(); ++i) {
    const mesh::Element& e = level0.elements[i];
    if (e.positions.size() < 3 || abstraction::part_class(rules, e.label) != part_class) continue;
    const mesh::PointPca pca = mesh::point_pca(e.positions);
    const Vec3 c = abstraction::surface_centroid(e);
    Vec3 n = pca.axes[2];
    if (dot(sub(c, centre), n) < 0) n = scale(n, -1.0);
    parts.push_back({i, n, c});
  }
  // Walls: normal within 20 degrees and plane within 1 m of the first part's.
  const double cos20 = std::cos(20.0 * M_PI / 180.0);
  std::vector<std::vector<std::size_t>> walls;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    std::size_t w = 0;
    for (; w < walls.size(); ++w) {
      const Part& first = parts[walls[w][0]];
      if (dot(first.normal, parts[i].normal) >= cos20 &&
          std::abs(dot(sub(parts[i].centroid, first.centroid), first.normal)) <= 1.0)
        break;
    }
    if (w == walls.size()) walls.emplace_back();
    walls[w].push_back(i);
  }

  for (const auto& wall : walls) {
    if (wall.size() < 3) continue;
    CountGroup g;
    g.part_class = part_class;
    Vec3 n{0, 0, 0}, mean{0, 0, 0};
    for (const std::size_t i : wall) {
      g.elements.push_back(parts[i].id);
      n = add(n, parts[i].normal);
      mean = add(mean, parts[i].centroid);
    }
    g.normal = normalised(n, parts[wall[0]].normal);
    mean = scale(mean, 1.0 / static_cast<double>(wall.size()));
    const Vec3 d = scale(g.normal, -1.0);
    const ImageBasis b = image_basis(d);
    // Extent in the image plane, and the median part's narrower side.
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    std::vector<double> sides;
    for (const std::uint32_t id : g.elements) {
      double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
      for (const Vec3& p : level0.elements[id].positions) {
        const double x = dot(sub(p, mean), b.right), y = dot(sub(p, mean), b.up);
        a0 = std::min(a0, x), a1 = std::max(a1, x), b0 = std::min(b0, y), b1 = std::max(b1, y);
      }
      x0 = std::min(x0, a0), x1 = std::max(x1, a1), y0 = std::min(y0, b0), y1 = std::max(y1, b1);
      sides.push_back(std::min(a1 - a0, b1 - b0));
    }
    const double side = median(sides);
    g.view.centre = add(mean, add(scale(b.right, 0.5 * (x0 + x1)), scale(b.up, 0.5 * (y0 + y1))));
    g.view.radius = std::max(0.55 * std::max(x1 - x0, y1 - y0), 1e-3);
    const double px = side > 0 ? side / 8.0 : 2.0 * g.view.radius / 256.0;
    g.view.resolution = static_cast<int>(std::clamp(std::ceil(2.0 * g.view.radius / px), 16.0, 1024.0));
    g.view.directions = {d};
    std::vector<abstraction::Vec2> pts;
    for (const std::uint32_t id : g.elements)
      for (const Vec3& p : level0.elements[id].positions) {
        const auto q = to_pixel(g.view, b, p);
        pts.push_back({q[0], q[1]});
      }
    for (const auto& q : abstraction::convex_hull_2d(pts)) g.hull.push_back({q[0], q[1]});
    // Level 0's own count sets the scale.
    const std::vector<int> areas = group_components(level0, g, rules);
    std::vector<double> as(areas.begin(), areas.end());
    g.median_area0 = median(as);
    g.count0 = std::numeric_limits<int>::max();  // count_of's min(3, count0) does not bind yet
    g.cv0 = std::numeric_limits<double>::infinity();
    const Count zero = count_of(areas, g);
    g.count0 = zero.count;
    g.cv0 = zero.cv;
    if (g.count0 < 3) continue;
    out.push_back(std::move(g));
  }
  return out;
}

Count count_in(const mesh::Model& model, const CountGroup& group, const abstraction::CategoryRules& rules) {
  return count_of(group_components(model, group, rules), group);
}

}  // namespace gf::lod
