// SPDX-License-Identifier: GPL-3.0-or-later
// convex_hull, convex_hull_2d and oriented_bounding_box on CGAL's 3D and 2D
// convex hulls (CGAL::convex_hull_3, CGAL::ch_graham_andrew), its optimal
// bounding box (CGAL::oriented_bounding_box) and its rotating-calipers
// minimum rectangle (CGAL::min_rectangle_2).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/ch_graham_andrew.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/min_quadrilateral_2.h>
#include <CGAL/optimal_bounding_box.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "abstraction/geometry.h"
#include "core/error.h"

namespace gf::abstraction {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalised(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}
Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

// CGAL's default OBB traits need Eigen, which the library is not built
// with; a 3x3 matrix with Gram-Schmidt orthonormalisation models
// OrientedBoundingBoxTraits_3 just as well (the optimiser needs a rotation
// close to the matrix it hands over, not Householder's signs).
struct ObbTraits : Kernel {
  using Aff_transformation_3 = CGAL::Aff_transformation_3<Kernel>;

  struct Vector {
    Vector() = default;
    explicit Vector(std::size_t /*size, always 3*/) {}
    void set(std::size_t i, double x) { v[i] = x; }
    double operator()(std::size_t i) const { return v[i]; }
    std::array<double, 3> v{};
  };

  struct Matrix {
    static constexpr std::size_t number_of_rows() { return 3; }  // checked by CGAL's assertions
    static constexpr std::size_t number_of_columns() { return 3; }
    void set(std::size_t i, std::size_t j, double x) { m[i][j] = x; }
    double operator()(std::size_t i, std::size_t j) const { return m[i][j]; }
    friend Matrix operator+(const Matrix& a, const Matrix& b) {
      Matrix r;
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) r.m[i][j] = a.m[i][j] + b.m[i][j];
      return r;
    }
    friend Matrix operator*(double s, const Matrix& a) {
      Matrix r;
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) r.m[i][j] = s * a.m[i][j];
      return r;
    }
    friend Matrix operator*(const Matrix& a, const Matrix& b) {
      Matrix r;
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j)
          for (std::size_t k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
      return r;
    }
    friend Vector operator*(const Matrix& a, const Vector& x) {
      Vector r;
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t k = 0; k < 3; ++k) r.v[i] += a.m[i][k] * x.v[k];
      return r;
    }
    std::array<std::array<double, 3>, 3> m{};
  };

  // The orthogonal factor Q of m = QR (columns orthonormalised in order).
  static Matrix get_Q(const Matrix& a) {
    std::array<Vec3, 3> q{};
    for (std::size_t j = 0; j < 3; ++j) {
      Vec3 c{a.m[0][j], a.m[1][j], a.m[2][j]};
      for (std::size_t k = 0; k < j; ++k) c = sub(c, scaled(q[k], dot(c, q[k])));
      if (!(dot(c, c) > 1e-300)) {  // rank-deficient: any unit vector orthogonal to the previous ones
        if (j == 2) {
          c = cross(q[0], q[1]);
        } else {
          std::size_t least = 0;  // the axis least along q[0] (any axis if j == 0)
          for (std::size_t i = 1; i < 3; ++i)
            if (std::abs(q[0][i]) < std::abs(q[0][least])) least = i;
          c = Vec3{0, 0, 0};
          c[least] = 1;
          if (j == 1) c = sub(c, scaled(q[0], dot(c, q[0])));
        }
      }
      q[j] = normalised(c);
    }
    // A rotation, never a reflection: the optimiser averages and reflects
    // these matrices, which only makes sense among rotations.
    if (dot(cross(q[0], q[1]), q[2]) < 0) q[2] = scaled(q[2], -1);
    Matrix r;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) r.m[i][j] = q[j][i];
    return r;
  }
};

Point3 to_point(const Vec3& p) { return {p[0], p[1], p[2]}; }
Vec3 to_vec(const Point3& p) { return {p.x(), p.y(), p.z()}; }

void require_finite(const std::vector<Vec3>& points, const char* what) {
  for (const Vec3& p : points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError("", std::string(what) + ": a point has a non-finite coordinate");
}

// The affine dimension of a point set (0 to 3, exact predicates) and
// points spanning it: i[1] farthest from i[0], i[2] farthest from their
// line, i[3] off their plane. Far-apart spanning points keep the frames
// built from them accurate.
struct Span {
  int dim = 0;
  std::array<std::size_t, 4> i{0, 0, 0, 0};
};

Span affine_span(const std::vector<Point3>& p) {
  Span s;
  if (p.empty()) return s;
  double best = 0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const double d = CGAL::squared_distance(p[0], p[k]);
    if (p[k] != p[0] && (s.dim == 0 || d > best)) s = {1, {0, k, 0, 0}}, best = d;
  }
  if (s.dim < 1) return s;
  best = 0;
  const Vec3 a = to_vec(p[s.i[0]]), ab = sub(to_vec(p[s.i[1]]), a);
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (CGAL::collinear(p[s.i[0]], p[s.i[1]], p[k])) continue;
    const Vec3 c = cross(ab, sub(to_vec(p[k]), a));
    const double d = dot(c, c);
    if (s.dim == 1 || d > best) s.dim = 2, s.i[2] = k, best = d;
  }
  if (s.dim < 2) return s;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!CGAL::coplanar(p[s.i[0]], p[s.i[1]], p[s.i[2]], p[k])) return s.dim = 3, s.i[3] = k, s;
  return s;
}

std::vector<Point3> to_points(const std::vector<Vec3>& points) {
  std::vector<Point3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(to_point(p));
  return out;
}

// Hull vertices and outward triangles.
struct IndexedHull {
  std::vector<Point3> vertices;
  std::vector<std::array<std::size_t, 3>> faces;
};

// Triangulates a convex facet polygon (outward order). Vertices inside one
// of its sides (collinear with both neighbours) are dropped first: such a
// point lies inside a hull edge, so the facet on the edge's other side drops
// it too (no T-junction), and CGAL keeps or drops these points depending on
// the order it met them. What is left is strictly convex: a fan from its
// lowest-numbered vertex. The result depends only on the polygon's corners.
void triangulate_facet(const std::vector<std::size_t>& loop, const std::vector<Point3>& p,
                       std::vector<std::array<std::size_t, 3>>& out) {
  const std::size_t n = loop.size();
  std::vector<std::size_t> poly;
  for (std::size_t i = 0; i < n; ++i)
    if (!CGAL::collinear(p[loop[(i + n - 1) % n]], p[loop[i]], p[loop[(i + 1) % n]])) poly.push_back(loop[i]);
  if (poly.size() < 3) return;
  std::rotate(poly.begin(), std::min_element(poly.begin(), poly.end()), poly.end());
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
}

IndexedHull hull_3(const std::vector<Point3>& points) {
  // Into a Surface_mesh, whose overload tests points against faces exactly
  // (Convex_hull_traits_3); the vertices-and-faces overload builds face
  // planes with the plain kernel's inexact constructions and fails CGAL's
  // assertion "it != border.end()" on hulls with coplanar facets (a grid of
  // boxes).
  CGAL::Surface_mesh<Point3> sm;
  CGAL::convex_hull_3(points.begin(), points.end(), sm);
  using Mesh = CGAL::Surface_mesh<Point3>;

  // CGAL's quickhull starts each step at the first entry of a map keyed by
  // vertex addresses, so how it splits a facet of several coplanar points
  // into triangles, and which points on the facets it keeps, change from run
  // to run. Its triangles are merged back into facets (neighbours on one
  // plane, exactly) and every facet is triangulated again from its corners,
  // numbered in coordinate order.
  std::vector<Mesh::Vertex_index> by_point(sm.vertices().begin(), sm.vertices().end());
  std::sort(by_point.begin(), by_point.end(), [&](auto a, auto b) { return sm.point(a) < sm.point(b); });
  std::vector<std::size_t> number(sm.num_vertices() + sm.number_of_removed_vertices(), 0);
  IndexedHull h;
  for (std::size_t k = 0; k < by_point.size(); ++k) {
    number[by_point[k].idx()] = k;
    h.vertices.push_back(sm.point(by_point[k]));
  }
  const std::size_t face_slots = sm.num_faces() + sm.number_of_removed_faces();
  std::vector<std::size_t> root(face_slots);
  std::iota(root.begin(), root.end(), std::size_t{0});
  auto find = [&](std::size_t f) {
    while (root[f] != f) f = root[f] = root[root[f]];
    return f;
  };
  for (const auto f : sm.faces())
    for (const auto hf : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const auto g = sm.face(sm.opposite(hf));
      if (g == Mesh::null_face()) continue;
      const Point3 &a = sm.point(sm.source(hf)), &b = sm.point(sm.target(hf)), &c = sm.point(sm.target(sm.next(hf))),
                   &d = sm.point(sm.target(sm.next(sm.opposite(hf))));
      if (CGAL::coplanar(a, b, c, d)) root[find(f.idx())] = find(g.idx());
    }
  // Each facet's boundary: the directed edges whose opposite face lies on
  // another facet, chained into one outward loop.
  std::map<std::size_t, std::map<std::size_t, std::size_t>> next_of;  // facet -> (from -> to)
  for (const auto f : sm.faces())
    for (const auto hf : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const auto g = sm.face(sm.opposite(hf));
      if (g != Mesh::null_face() && find(g.idx()) == find(f.idx())) continue;
      next_of[find(f.idx())][number[sm.source(hf).idx()]] = number[sm.target(hf).idx()];
    }
  std::vector<std::vector<std::size_t>> facets;
  for (auto& [facet, next] : next_of) {
    std::vector<std::size_t> loop;
    std::size_t v = next.begin()->first;
    for (std::size_t guard = 0; guard <= next.size(); ++guard) {
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) throw InputError("", "convex_hull: a hull facet's boundary is not one loop");
      v = it->second;
      if (v == loop.front()) break;
    }
    if (loop.size() != next.size()) throw InputError("", "convex_hull: a hull facet's boundary is not one loop");
    facets.push_back(std::move(loop));
  }
  for (const auto& loop : facets) triangulate_facet(loop, h.vertices, h.faces);
  // Points inside a facet or one of its sides (CGAL keeps some) are no
  // corner of the hull: dropped.
  std::vector<std::size_t> kept(h.vertices.size(), SIZE_MAX);
  std::vector<Point3> used;
  for (auto& f : h.faces)
    for (std::size_t& v : f) {
      if (kept[v] == SIZE_MAX) kept[v] = 0;
    }
  for (std::size_t v = 0; v < h.vertices.size(); ++v)
    if (kept[v] != SIZE_MAX) kept[v] = used.size(), used.push_back(h.vertices[v]);
  for (auto& f : h.faces)
    for (std::size_t& v : f) v = kept[v];
  h.vertices = std::move(used);
  // Each triangle from its lowest vertex (winding kept), the list sorted.
  for (auto& f : h.faces) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  std::sort(h.faces.begin(), h.faces.end());

  // CGAL winds hull faces outward; make sure of it at no real cost.
  const Vec3 o = to_vec(h.vertices[0]);
  double six_volume = 0;
  for (const auto& f : h.faces) {
    const Vec3 a = sub(to_vec(h.vertices[f[0]]), o), b = sub(to_vec(h.vertices[f[1]]), o),
               c = sub(to_vec(h.vertices[f[2]]), o);
    six_volume += dot(a, cross(b, c));
  }
  if (six_volume < 0)
    for (auto& f : h.faces) std::swap(f[1], f[2]);
  return h;
}

// ---- oriented bounding box ------------------------------------------------

using Frame = std::array<Vec3, 3>;  // orthonormal axes

// The tight box of `points` with the given axes.
OrientedBox box_along(const std::vector<Point3>& points, const Frame& axes) {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = scaled(lo, -1);
  for (const Point3& p : points) {
    const Vec3 v = to_vec(p);
    for (std::size_t k = 0; k < 3; ++k) {
      const double t = dot(v, axes[k]);
      lo[k] = std::min(lo[k], t);
      hi[k] = std::max(hi[k], t);
    }
  }
  OrientedBox box;
  box.axes = axes;
  box.centre = {0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    box.half[k] = 0.5 * (hi[k] - lo[k]);
    const Vec3 c = scaled(axes[k], 0.5 * (lo[k] + hi[k]));
    for (std::size_t i = 0; i < 3; ++i) box.centre[i] += c[i];
  }
  return box;
}

double volume(const OrientedBox& b) { return 8 * b.half[0] * b.half[1] * b.half[2]; }

// Any unit vector orthogonal to the unit vector n, chosen deterministically.
Vec3 orthogonal(const Vec3& n) {
  std::size_t least = 0;
  for (std::size_t k = 1; k < 3; ++k)
    if (std::abs(n[k]) < std::abs(n[least])) least = k;
  Vec3 e{0, 0, 0};
  e[least] = 1;
  return normalised(sub(e, scaled(n, dot(e, n))));
}

// The frame with third axis n (unit) whose first two axes are those of the
// minimum-area rectangle around the points projected on n's plane.
Frame frame_flush_with(const std::vector<Point3>& points, const Vec3& n) {
  const Vec3 u = orthogonal(n), v = cross(n, u);
  std::vector<Point2> flat, ring;
  flat.reserve(points.size());
  for (const Point3& p : points) flat.emplace_back(dot(to_vec(p), u), dot(to_vec(p), v));
  CGAL::ch_graham_andrew(flat.begin(), flat.end(), std::back_inserter(ring));
  Vec3 a = u;
  if (ring.size() == 2) {
    const double dx = ring[1].x() - ring[0].x(), dy = ring[1].y() - ring[0].y();
    a = normalised(Vec3{dx * u[0] + dy * v[0], dx * u[1] + dy * v[1], dx * u[2] + dy * v[2]});
  } else if (ring.size() > 2) {
    std::vector<Point2> rect;
    CGAL::min_rectangle_2(ring.begin(), ring.end(), std::back_inserter(rect));
    // A side of the minimum rectangle lies along a hull edge; the first
    // side gives the rectangle's direction.
    const double dx = rect[1].x() - rect[0].x(), dy = rect[1].y() - rect[0].y();
    if (dx != 0 || dy != 0) a = normalised(Vec3{dx * u[0] + dy * v[0], dx * u[1] + dy * v[1], dx * u[2] + dy * v[2]});
  }
  return {a, cross(n, a), n};
}

// Flip a so that its largest component (the first of near-equal ones) is
// positive: the same box always reports the same axes.
Vec3 canonical_sign(const Vec3& a) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < 3; ++i)
    if (std::abs(a[i]) > std::abs(a[k]) + 1e-12) k = i;
  return a[k] < 0 ? scaled(a, -1) : a;
}

// Axes by decreasing extent, signs canonical, right-handed.
OrientedBox canonical(const OrientedBox& box) {
  std::array<std::size_t, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box.half[a] > box.half[b]; });
  OrientedBox out;
  out.centre = box.centre;
  for (std::size_t k = 0; k < 3; ++k) out.half[k] = box.half[order[k]];
  out.axes[0] = canonical_sign(box.axes[order[0]]);
  out.axes[1] = canonical_sign(box.axes[order[1]]);
  out.axes[2] = cross(out.axes[0], out.axes[1]);
  return out;
}

// CGAL's optimiser is stochastic and stops near, not at, the optimum; a
// minimum box has a face flush with a hull face in most inputs (always for a
// box's own corners), so hull faces nearly parallel to a face of CGAL's box
// are tried as exact candidates. 10 degrees is far wider than CGAL's error.
OrientedBox refine_flush(const IndexedHull& hull, OrientedBox best) {
  const double cos_limit = std::cos(10.0 * 3.14159265358979323846 / 180.0);
  const Frame cgal_axes = best.axes;
  double best_volume = volume(best);
  for (const auto& f : hull.faces) {
    const Vec3 a = to_vec(hull.vertices[f[0]]);
    const Vec3 n = cross(sub(to_vec(hull.vertices[f[1]]), a), sub(to_vec(hull.vertices[f[2]]), a));
    if (!(dot(n, n) > 0)) continue;
    const Vec3 nu = normalised(n);
    bool near = false;
    for (const Vec3& axis : cgal_axes) near = near || std::abs(dot(nu, axis)) > cos_limit;
    if (!near) continue;
    const OrientedBox candidate = box_along(hull.vertices, frame_flush_with(hull.vertices, nu));
    if (volume(candidate) < best_volume) best = candidate, best_volume = volume(candidate);
  }
  return best;
}

}  // namespace

TriangleMesh convex_hull(const std::vector<Vec3>& points) {
  require_finite(points, "convex_hull");
  const std::vector<Point3> pts = to_points(points);
  if (affine_span(pts).dim < 3)
    throw InputError("", "convex_hull: needs four points not on one plane (got " + std::to_string(points.size()) +
                             " points, all on one plane)");
  const IndexedHull hull = hull_3(pts);

  // Number the hull vertices in the order they first appear in the input.
  std::map<Point3, std::size_t> cgal_index;
  for (std::size_t k = 0; k < hull.vertices.size(); ++k) cgal_index.emplace(hull.vertices[k], k);
  std::vector<std::uint32_t> renumber(hull.vertices.size(), 0);
  TriangleMesh mesh;
  for (const Point3& p : pts) {
    auto it = cgal_index.find(p);
    if (it == cgal_index.end()) continue;
    renumber[it->second] = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(to_vec(p));
    cgal_index.erase(it);
  }
  mesh.triangles.reserve(3 * hull.faces.size());
  for (const auto& f : hull.faces)
    for (std::size_t k = 0; k < 3; ++k) mesh.triangles.push_back(renumber[f[k]]);
  return mesh;
}

std::vector<Vec2> convex_hull_2d(const std::vector<Vec2>& points) {
  std::vector<Point2> pts, ring;
  pts.reserve(points.size());
  for (const Vec2& p : points) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw InputError("", "convex_hull_2d: a point has a non-finite coordinate");
    pts.emplace_back(p[0], p[1]);
  }
  // Andrew's monotone chain: counter-clockwise, extreme points only.
  CGAL::ch_graham_andrew(pts.begin(), pts.end(), std::back_inserter(ring));
  const auto first = std::min_element(ring.begin(), ring.end(), [](const Point2& a, const Point2& b) {
    return a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
  });
  std::rotate(ring.begin(), first, ring.end());
  std::vector<Vec2> out;
  out.reserve(ring.size());
  for (const Point2& p : ring) out.push_back({p.x(), p.y()});
  return out;
}

OrientedBox oriented_bounding_box(const std::vector<Vec3>& points) {
  if (points.empty()) throw InputError("", "oriented_bounding_box: no points");
  require_finite(points, "oriented_bounding_box");
  const std::vector<Point3> pts = to_points(points);
  const Span span = affine_span(pts);
  const Vec3 p0 = points[span.i[0]];

  if (span.dim == 0) return canonical(box_along(pts, Frame{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}));
  if (span.dim == 1) {
    const Vec3 d = normalised(sub(points[span.i[1]], p0)), u = orthogonal(d);
    return canonical(box_along(pts, Frame{d, u, cross(d, u)}));
  }
  if (span.dim == 2) {
    // CGAL's optimiser needs a solid; a flat set's box is its minimum rectangle.
    const Vec3 n = normalised(cross(sub(points[span.i[1]], p0), sub(points[span.i[2]], p0)));
    return canonical(box_along(pts, frame_flush_with(pts, n)));
  }

  const IndexedHull hull = hull_3(pts);
  ObbTraits::Aff_transformation_3 rotation;
  CGAL::oriented_bounding_box(hull.vertices, rotation,
                              CGAL::parameters::geom_traits(ObbTraits()).use_convex_hull(false).random_seed(20110101u));
  // The rotation maps the points into the frame where their box is axis-aligned:
  // its rows are the box's axes.
  Frame axes;
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3 row{rotation.m(static_cast<int>(k), 0), rotation.m(static_cast<int>(k), 1),
                   rotation.m(static_cast<int>(k), 2)};
    axes[k] = normalised(row);
  }
  // Re-orthonormalise: the rows are orthonormal only to rounding.
  axes[1] = normalised(sub(axes[1], scaled(axes[0], dot(axes[1], axes[0]))));
  axes[2] = cross(axes[0], axes[1]);
  return canonical(refine_flush(hull, box_along(hull.vertices, axes)));
}

}  // namespace gf::abstraction
