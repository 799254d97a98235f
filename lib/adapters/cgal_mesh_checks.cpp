// SPDX-License-Identifier: GPL-3.0-or-later
// check_mesh: topology (closed, manifold, orientation, components) from the
// index triples themselves; self-intersection with CGAL's box intersection
// and exact triangle predicates, on the soup as it is. Working on the soup
// rather than converting it to a CGAL::Surface_mesh keeps non-manifold
// input (the kind worth checking) from failing the conversion, and
// triangles that share a vertex index count as adjacent exactly as given.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Triangle_3_Triangle_3.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "abstraction/geometry.h"
#include "core/error.h"

namespace gf::abstraction {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Segment = Kernel::Segment_3;
using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;

using Tri = std::array<std::uint32_t, 3>;

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
  std::vector<std::size_t> parent;
};

// Whether two triangles meet anywhere but in the vertices and edge they
// share by index (the test CGAL's Polygon_mesh_processing applies to
// adjacent faces, here by shared indices).
bool triangles_intersect(const Tri& t, const Tri& u, const std::vector<Point>& p) {
  std::array<int, 3> in_u{-1, -1, -1};  // position in u of each vertex of t, or -1
  int shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (t[i] == u[j]) in_u[i] = j, ++shared;
  if (shared == 3) return true;  // the same triangle twice
  if (shared == 2) {
    // They overlap only when coplanar with the third vertices on the same side.
    int lone_t = 0;
    while (in_u[lone_t] >= 0) ++lone_t;
    int lone_u = 0;
    while (u[lone_u] == t[(lone_t + 1) % 3] || u[lone_u] == t[(lone_t + 2) % 3]) ++lone_u;
    const Point& a = p[t[(lone_t + 1) % 3]];
    const Point& b = p[t[(lone_t + 2) % 3]];
    const Point& c = p[t[lone_t]];
    const Point& d = p[u[lone_u]];
    return CGAL::coplanar(a, b, c, d) && CGAL::coplanar_orientation(a, b, c, d) == CGAL::POSITIVE;
  }
  const Triangle tt(p[t[0]], p[t[1]], p[t[2]]);
  const Triangle tu(p[u[0]], p[u[1]], p[u[2]]);
  if (shared == 1) {
    // Meeting beyond the shared vertex means an edge opposite it crosses the
    // other triangle.
    int i = 0;
    while (in_u[i] < 0) ++i;
    const int j = in_u[i];
    const Segment st(p[t[(i + 1) % 3]], p[t[(i + 2) % 3]]);
    const Segment su(p[u[(j + 1) % 3]], p[u[(j + 2) % 3]]);
    return CGAL::do_intersect(tt, su) || CGAL::do_intersect(tu, st);
  }
  return CGAL::do_intersect(tt, tu);
}

bool self_intersecting(const std::vector<Tri>& tris, const std::vector<Point>& p) {
  std::vector<Box> boxes;
  boxes.reserve(tris.size());
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const Tri& t = tris[k];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // no triangle to intersect
    if (CGAL::collinear(p[t[0]], p[t[1]], p[t[2]])) continue;    // no area: CGAL's predicates refuse it
    boxes.emplace_back(p[t[0]].bbox() + p[t[1]].bbox() + p[t[2]].bbox(), k);
  }
  // Stop at the first intersection: the callback throws a small marker.
  struct Found {};
  try {
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
      if (triangles_intersect(tris[a.handle()], tris[b.handle()], p)) throw Found{};
    });
  } catch (const Found&) {
    return true;
  }
  return false;
}

// Whether the triangles around every vertex form one fan (one cycle of
// link edges); only called on closed meshes, where every link is a union of
// cycles.
bool every_vertex_one_fan(const std::vector<Tri>& tris, std::size_t vertex_count) {
  std::vector<std::size_t> start(vertex_count + 1, 0);
  for (const Tri& t : tris)
    for (std::uint32_t v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1), incident(start.back());
  for (std::size_t k = 0; k < tris.size(); ++k)
    for (std::uint32_t v : tris[k]) incident[fill[v]++] = k;

  std::vector<std::array<std::uint32_t, 2>> link;
  std::vector<std::uint32_t> nodes;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    link.clear();
    nodes.clear();
    for (std::size_t e = start[v]; e < start[v + 1]; ++e) {
      const Tri& t = tris[incident[e]];
      int i = 0;
      while (t[i] != v) ++i;
      link.push_back({t[(i + 1) % 3], t[(i + 2) % 3]});
      nodes.push_back(t[(i + 1) % 3]);
      nodes.push_back(t[(i + 2) % 3]);
    }
    if (link.empty()) continue;
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    const auto local = [&](std::uint32_t w) {
      return static_cast<std::size_t>(std::lower_bound(nodes.begin(), nodes.end(), w) - nodes.begin());
    };
    UnionFind uf(nodes.size());
    for (const auto& l : link) uf.unite(local(l[0]), local(l[1]));
    for (std::size_t k = 1; k < nodes.size(); ++k)
      if (uf.find(k) != uf.find(0)) return false;
  }
  return true;
}

}  // namespace

MeshCheck check_mesh(const TriangleMesh& mesh) {
  if (mesh.triangles.size() % 3 != 0)
    throw InputError("", "check_mesh: the triangle index count " + std::to_string(mesh.triangles.size()) +
                             " is not a multiple of 3");
  const std::size_t n = mesh.positions.size();
  for (const Vec3& q : mesh.positions)
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
      throw InputError("", "check_mesh: a vertex has a non-finite coordinate");
  std::vector<Tri> tris(mesh.triangle_count());
  bool repeated_index = false;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      tris[k][i] = mesh.triangles[3 * k + i];
      if (tris[k][i] >= n)
        throw InputError("", "check_mesh: triangle " + std::to_string(k) + " uses vertex " +
                                 std::to_string(tris[k][i]) + " of " + std::to_string(n));
    }
    const Tri& t = tris[k];
    repeated_index = repeated_index || t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
  }

  MeshCheck check;
  if (tris.empty()) return check;

  std::vector<Point> points;
  points.reserve(n);
  for (const Vec3& q : mesh.positions) points.emplace_back(q[0], q[1], q[2]);

  // Components and area.
  UnionFind vertices(n);
  for (const Tri& t : tris) vertices.unite(t[0], t[1]), vertices.unite(t[1], t[2]);
  std::vector<char> used(n, 0), root_seen(n, 0);
  for (const Tri& t : tris)
    for (std::uint32_t v : t) used[v] = 1;
  for (std::size_t v = 0; v < n; ++v)
    if (used[v] && !root_seen[vertices.find(v)]) root_seen[vertices.find(v)] = 1, ++check.components;
  for (const Tri& t : tris)
    check.area += std::sqrt(CGAL::to_double(Triangle(points[t[0]], points[t[1]], points[t[2]]).squared_area()));

  // Edges: each undirected edge must be used twice, once in each direction
  // for a consistent orientation.
  std::vector<std::array<std::uint32_t, 3>> edges;  // {low, high, 1 if it runs low->high}
  edges.reserve(3 * tris.size());
  for (const Tri& t : tris)
    for (std::size_t i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), a < b ? 1u : 0u});
    }
  std::sort(edges.begin(), edges.end());
  bool closed = !repeated_index, consistent = true;
  for (std::size_t e = 0; e < edges.size() && closed;) {
    std::size_t f = e;
    while (f < edges.size() && edges[f][0] == edges[e][0] && edges[f][1] == edges[e][1]) ++f;
    if (f - e != 2)
      closed = false;
    else if (edges[e][2] == edges[e + 1][2])
      consistent = false;
    e = f;
  }
  check.closed = closed;
  check.manifold = closed && every_vertex_one_fan(tris, n);

  // Volume by the divergence theorem, per component about a point of it
  // (small numbers, little cancellation).
  if (closed && consistent) {
    std::vector<double> component_volume(n, 0.0);
    for (const Tri& t : tris) {
      const std::size_t root = vertices.find(t[0]);
      const Vec3& o = mesh.positions[root];
      const Vec3& a = mesh.positions[t[0]];
      const Vec3& b = mesh.positions[t[1]];
      const Vec3& c = mesh.positions[t[2]];
      const double ax = a[0] - o[0], ay = a[1] - o[1], az = a[2] - o[2];
      const double bx = b[0] - o[0], by = b[1] - o[1], bz = b[2] - o[2];
      const double cx = c[0] - o[0], cy = c[1] - o[1], cz = c[2] - o[2];
      component_volume[root] += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0;
    }
    check.outward = true;
    for (std::size_t v = 0; v < n; ++v) {
      if (!root_seen[v]) continue;
      check.volume += component_volume[v];
      check.outward = check.outward && component_volume[v] > 0;
    }
  }
  check.self_intersecting = self_intersecting(tris, points);
  return check;
}

}  // namespace gf::abstraction
