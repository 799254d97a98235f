// SPDX-License-Identifier: GPL-3.0-or-later
// alpha_wrap on CGAL::alpha_wrap_3 (triangle soup input, Surface_mesh output).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "abstraction/geometry.h"
#include "core/error.h"

namespace gf::abstraction {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

}  // namespace

TriangleMesh alpha_wrap(const TriangleMesh& soup, double alpha, double offset) {
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw InputError("", "alpha_wrap: alpha must be a positive number of metres, got " + std::to_string(alpha));
  if (!(offset > 0) || !std::isfinite(offset))
    throw InputError("", "alpha_wrap: offset must be a positive number of metres, got " + std::to_string(offset));
  if (soup.triangles.size() % 3 != 0)
    throw InputError("", "alpha_wrap: the triangle index count " + std::to_string(soup.triangles.size()) +
                             " is not a multiple of 3");

  std::vector<Point> points;
  points.reserve(soup.positions.size());
  for (const Vec3& p : soup.positions) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError("", "alpha_wrap: a vertex has a non-finite coordinate");
    points.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(soup.triangle_count());
  for (std::size_t k = 0; k < soup.triangle_count(); ++k) {
    std::array<std::size_t, 3> f{};
    for (std::size_t i = 0; i < 3; ++i) {
      f[i] = soup.triangles[3 * k + i];
      if (f[i] >= points.size())
        throw InputError("", "alpha_wrap: triangle " + std::to_string(k) + " uses vertex " + std::to_string(f[i]) +
                                 " of " + std::to_string(points.size()));
    }
    // CGAL skips degenerate triangles; so does the count below.
    if (!CGAL::collinear(points[f[0]], points[f[1]], points[f[2]])) faces.push_back(f);
  }
  if (faces.empty()) throw InputError("", "alpha_wrap: the soup has no non-degenerate triangle");

  Mesh wrap;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);

  // Number the vertices by position (x, then y, then z) and list the
  // triangles sorted, each starting at its lowest index: the output depends
  // on the geometry only, not on the wrapper's internal order.
  std::vector<Mesh::Vertex_index> order(wrap.vertices().begin(), wrap.vertices().end());
  std::sort(order.begin(), order.end(),
            [&](Mesh::Vertex_index a, Mesh::Vertex_index b) { return wrap.point(a) < wrap.point(b); });
  auto index = wrap.add_property_map<Mesh::Vertex_index, std::uint32_t>("v:gf_index", 0).first;
  TriangleMesh out;
  out.positions.reserve(order.size());
  for (Mesh::Vertex_index v : order) {
    index[v] = static_cast<std::uint32_t>(out.positions.size());
    const Point& p = wrap.point(v);
    out.positions.push_back({p.x(), p.y(), p.z()});
  }
  std::vector<std::array<std::uint32_t, 3>> tris;
  tris.reserve(wrap.number_of_faces());
  for (Mesh::Face_index f : wrap.faces()) {
    // The wrap is a triangle mesh.
    const Mesh::Halfedge_index h = wrap.halfedge(f);
    std::array<std::uint32_t, 3> t{index[wrap.target(h)], index[wrap.target(wrap.next(h))], index[wrap.source(h)]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    tris.push_back(t);
  }
  std::sort(tris.begin(), tris.end());
  out.triangles.reserve(3 * tris.size());
  for (const auto& t : tris) out.triangles.insert(out.triangles.end(), t.begin(), t.end());
  return out;
}

}  // namespace gf::abstraction
