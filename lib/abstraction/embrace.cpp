// SPDX-License-Identifier: GPL-3.0-or-later
// Embracing objects (thesis 3.5.1); see embrace.h.
#include "abstraction/embrace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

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

std::string fixed(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A basis of the group's plane: n outward, e1 horizontal where the plane is
// not horizontal (so a box of a facade stands upright), e2 = n x e1.
struct PlaneFrame {
  Vec3 origin, e1, e2, n;
  double front = 0;  // the plate's offset along n from origin
};

PlaneFrame plane_frame(const Members& m, const FrontOf& front) {
  PlaneFrame f;
  f.origin = m.pca.mean;
  f.n = outward_normal(m, front);
  const Vec3 horizontal = cross(Vec3{0, 0, 1}, f.n);
  f.e1 = norm(horizontal) > 0.1 ? normalised(horizontal, m.pca.axes[0]) : m.pca.axes[0];
  f.e2 = cross(f.n, f.e1);
  f.front = -INFINITY;
  for (const Vec3& p : m.soup.positions) f.front = std::max(f.front, dot(sub(p, f.origin), f.n));
  if (!std::isfinite(f.front)) f.front = 0;
  return f;
}

std::vector<Vec2> project(const std::vector<Vec3>& points, const PlaneFrame& f) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 d = sub(p, f.origin);
    out.push_back({dot(d, f.e1), dot(d, f.e2)});
  }
  return out;
}

// A convex polygon (counter-clockwise in e1, e2) as a fan facing n.
TriangleMesh plate(const std::vector<Vec2>& polygon, const PlaneFrame& f) {
  TriangleMesh out;
  for (const Vec2& q : polygon)
    out.positions.push_back(add(f.origin, add(add(scale(f.e1, q[0]), scale(f.e2, q[1])), scale(f.n, f.front))));
  for (std::uint32_t i = 1; i + 1 < polygon.size(); ++i) out.triangles.insert(out.triangles.end(), {0u, i, i + 1});
  return out;
}

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// The bounding rectangle of `hull` along direction (c, s) and its normal.
std::vector<Vec2> rectangle_along(const std::vector<Vec2>& hull, double c, double s, double* area) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Vec2& p : hull) {
    const double x = c * p[0] + s * p[1], y = -s * p[0] + c * p[1];
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (area) *area = (x1 - x0) * (y1 - y0);
  std::vector<Vec2> r;
  for (const Vec2& q : rectangle(x0, y0, x1, y1)) r.push_back({c * q[0] - s * q[1], s * q[0] + c * q[1]});
  return r;
}

// Smallest-area rectangle: one side on a hull edge (Freeman and Shapira 1975).
std::vector<Vec2> min_area_rectangle(const std::vector<Vec2>& hull) {
  std::vector<Vec2> best = rectangle_along(hull, 1, 0, nullptr);
  double best_area = INFINITY;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 &a = hull[i], &b = hull[(i + 1) % hull.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
    if (!(l > 0)) continue;
    double area = 0;
    std::vector<Vec2> r = rectangle_along(hull, dx / l, dy / l, &area);
    if (area < best_area - 1e-12) best_area = area, best = std::move(r);
  }
  return best;
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return 0.5 * std::abs(a);
}

double hull_volume(const std::vector<Vec3>& points) {
  try {
    const TriangleMesh h = convex_hull(points);
    // Relative to a vertex: georeferenced coordinates would swamp the sum.
    const Vec3 o = h.positions.empty() ? Vec3{0, 0, 0} : h.positions[0];
    double v = 0;
    for (std::size_t t = 0; t + 2 < h.triangles.size(); t += 3)
      v += dot(sub(h.positions[h.triangles[t]], o),
               cross(sub(h.positions[h.triangles[t + 1]], o), sub(h.positions[h.triangles[t + 2]], o))) /
           6.0;
    return std::abs(v);
  } catch (const InputError&) {
    return 0.0;  // flat or too few points: no volume
  }
}

// Up to `cap` vertices spread evenly over an element's vertex list.
std::vector<Vec3> spread_vertices(const mesh::Element& e, std::size_t cap) {
  if (e.positions.size() <= cap) return e.positions;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < cap; ++i) out.push_back(e.positions[i * e.positions.size() / cap]);
  return out;
}

double closest_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double best = INFINITY;
  for (const Vec3& p : a)
    for (const Vec3& q : b) {
      const Vec3 d = sub(p, q);
      best = std::min(best, dot(d, d));
    }
  return std::sqrt(best);
}

}  // namespace

const char* embrace_shape_name(EmbraceShape s) {
  switch (s) {
    case EmbraceShape::box:
      return "box";
    case EmbraceShape::aabb:
      return "aabb";
    case EmbraceShape::obb:
      return "obb";
    case EmbraceShape::hull:
      return "hull";
    case EmbraceShape::wrap:
      return "wrap";
  }
  return "box";
}

TriangleMesh box_mesh(const OrientedBox& b) {
  TriangleMesh out;
  for (int i = 0; i < 8; ++i) {
    Vec3 p = b.centre;
    for (int k = 0; k < 3; ++k) p = add(p, scale(b.axes[k], ((i >> k) & 1) ? b.half[k] : -b.half[k]));
    out.positions.push_back(p);
  }
  // Faces as corner quads (bit k fixed); each split in two and wound outward.
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      const int a = (k + 1) % 3, c = (k + 2) % 3;
      auto corner = [&](int ba, int bc) { return static_cast<std::uint32_t>((side << k) | (ba << a) | (bc << c)); };
      std::uint32_t q[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
      // (a, c, k) is a cyclic permutation of (0, 1, 2): q turns counter-clockwise about +axes[k].
      if (side == 0) std::swap(q[1], q[3]);
      out.triangles.insert(out.triangles.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    }
  return out;
}

OrientedBox upright_box(const std::vector<Vec3>& points) {
  if (points.empty()) throw InputError("", "a box of no points");
  double mx = 0, my = 0;
  const double n = static_cast<double>(points.size());
  for (const Vec3& p : points) mx += p[0] / n, my += p[1] / n;
  double sxx = 0, syy = 0, sxy = 0;
  for (const Vec3& p : points) {
    const double dx = p[0] - mx, dy = p[1] - my;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
  OrientedBox b;
  b.axes = {Vec3{std::cos(theta), std::sin(theta), 0}, Vec3{-std::sin(theta), std::cos(theta), 0}, Vec3{0, 0, 1}};
  const Vec3 o{mx, my, points[0][2]};
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : points)
    for (int k = 0; k < 3; ++k) {
      const double x = dot(sub(p, o), b.axes[k]);
      lo[k] = std::min(lo[k], x), hi[k] = std::max(hi[k], x);
    }
  b.centre = o;
  for (int k = 0; k < 3; ++k) {
    b.centre = add(b.centre, scale(b.axes[k], (lo[k] + hi[k]) / 2));
    b.half[k] = (hi[k] - lo[k]) / 2;
  }
  return b;
}

Embraced embrace(const mesh::Model& model, const Members& m, EmbraceShape shape, const FrontOf& front) {
  if (m.soup.positions.empty()) throw InputError("", "a group without vertices cannot be embraced");
  Embraced out;
  out.shape = shape;
  out.flat = shape != EmbraceShape::wrap && is_flat(m);
  if (out.flat) {
    const PlaneFrame f = plane_frame(m, front);
    const std::vector<Vec2> hull = convex_hull_2d(project(m.soup.positions, f));
    if (hull.size() < 3) throw InputError("", "the group's vertices lie on a line: no shape holds them");
    switch (shape) {
      case EmbraceShape::hull:
        out.mesh = plate(hull, f);
        break;
      case EmbraceShape::obb:
        out.mesh = plate(min_area_rectangle(hull), f);
        break;
      case EmbraceShape::aabb: {
        const Vec3 d = sub(m.hi, m.lo);
        if (std::min({d[0], d[1], d[2]}) > 1e-9 * std::max(1.0, m.diagonal)) {
          out.flat = false;  // a tilted plane: its axis-aligned box has volume
          OrientedBox b;
          b.centre = scale(add(m.lo, m.hi), 0.5);
          b.half = scale(d, 0.5);
          out.mesh = box_mesh(b);
          break;
        }
        // Flat along an axis: the rectangle along the world axes that lie in the plane.
        const Vec3 x = std::abs(f.n[0]) > 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
        const double c = dot(x, f.e1), s = dot(x, f.e2), l = std::hypot(c, s);
        out.mesh = plate(rectangle_along(hull, l > 0 ? c / l : 1.0, l > 0 ? s / l : 0.0, nullptr), f);
        break;
      }
      default:
        out.mesh = plate(rectangle_along(hull, 1, 0, nullptr), f);
        break;
    }
    return out;
  }
  switch (shape) {
    case EmbraceShape::box:
      out.mesh = box_mesh(upright_box(m.soup.positions));
      break;
    case EmbraceShape::aabb: {
      OrientedBox b;
      b.centre = scale(add(m.lo, m.hi), 0.5);
      b.half = scale(sub(m.hi, m.lo), 0.5);
      out.mesh = box_mesh(b);
      break;
    }
    case EmbraceShape::obb:
      out.mesh = box_mesh(oriented_bounding_box(m.soup.positions));
      break;
    case EmbraceShape::hull:
      out.mesh = convex_hull(m.soup.positions);
      break;
    case EmbraceShape::wrap:
      out.alpha = wrap_alpha(model, m);
      out.offset = out.alpha / 30.0;
      out.mesh = alpha_wrap(m.soup, out.alpha, out.offset);
      break;
  }
  return out;
}

double hull_fill(const mesh::Model& model, const Members& m) {
  if (m.soup.positions.empty()) return 0;
  if (is_flat(m)) {
    const PlaneFrame f = plane_frame(m, away_from(m.pca.mean));
    const double whole = polygon_area(convex_hull_2d(project(m.soup.positions, f)));
    double parts = 0;
    for (const std::uint32_t id : m.ids)
      parts += polygon_area(convex_hull_2d(project(model.elements.at(id).positions, f)));
    return whole > 0 ? std::clamp(parts / whole, 0.0, 1.0) : 0.0;
  }
  const double whole = hull_volume(m.soup.positions);
  double parts = 0;
  for (const std::uint32_t id : m.ids) parts += hull_volume(model.elements.at(id).positions);
  return whole > 0 ? std::clamp(parts / whole, 0.0, 1.0) : 0.0;
}

double wrap_alpha(const mesh::Model& model, const Members& m) {
  const double floor = 0.01 * m.diagonal;
  if (model.elements.empty() || m.ids.size() < 2) return std::max(floor, 1e-6);
  // Closest vertex pairs between members (up to 64 vertices each); all pairs
  // up to 200 members, else each member's 8 nearest by centre.
  const std::size_t n = m.ids.size();
  std::vector<std::vector<Vec3>> pts(n);
  std::vector<Vec3> centre(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (model.elements.at(m.ids[i]).positions.empty())
      throw InputError("", "member " + model.elements[m.ids[i]].name + " has no vertices");
    pts[i] = spread_vertices(model.elements.at(m.ids[i]), 64);
    centre[i] = surface_centroid(model.elements.at(m.ids[i]));
  }
  struct Link {
    double d;
    std::uint32_t a, b;
  };
  std::vector<Link> links;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> others(n);
    std::iota(others.begin(), others.end(), 0u);
    if (n > 200) {
      std::partial_sort(others.begin(), others.begin() + 9, others.end(), [&](std::uint32_t x, std::uint32_t y) {
        const double dx = norm(sub(centre[x], centre[i])), dy = norm(sub(centre[y], centre[i]));
        return dx < dy || (dx == dy && x < y);
      });
      others.resize(9);
    }
    for (const std::uint32_t j : others)
      if (j > i || (n > 200 && j != i))
        links.push_back({closest_distance(pts[i], pts[j]), std::min(i, j), std::max(i, j)});
  }
  std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) {
    return x.d < y.d || (x.d == y.d && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  double largest = 0;
  std::size_t joined = 1;
  for (const Link& l : links) {
    const std::uint32_t a = find(l.a), b = find(l.b);
    if (a == b) continue;
    parent[std::max(a, b)] = std::min(a, b);
    largest = std::max(largest, l.d);
    ++joined;
  }
  // Parts the neighbour links did not join: their centres' spread bounds the gap.
  if (joined < n) largest = std::max(largest, m.diagonal);
  return std::max({largest, floor, 1e-6});
}

EmbraceChoice choose_embrace_shape(const mesh::Model& model, const Members& m, double dominance) {
  EmbraceChoice c;
  c.fill = hull_fill(model, m);
  if (dominance < 1.0 / 3.0) {
    c.shape = EmbraceShape::box;
    c.reason = "dominance " + fixed(dominance) + " < 1/3: little of it is seen, a box will do";
  } else if (c.fill >= 0.6) {
    c.shape = EmbraceShape::hull;
    c.reason = "dominance " + fixed(dominance) + ", members fill " + fixed(c.fill) + " >= 0.6 of their hull: hull";
  } else {
    c.shape = EmbraceShape::wrap;
    c.reason = "dominance " + fixed(dominance) + ", members fill " + fixed(c.fill) + " < 0.6 of their hull: wrap";
  }
  return c;
}

}  // namespace gf::abstraction
