// SPDX-License-Identifier: GPL-3.0-or-later
// triangulate_polygon and constrained_triangulation on CGAL's constrained
// Delaunay triangulation (CGAL::Constrained_Delaunay_triangulation_2 with
// exact predicates, so that crossing constraints become new vertices).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "abstraction/geometry.h"
#include "core/error.h"

namespace gf::abstraction {

namespace {

constexpr std::uint32_t no_index = std::numeric_limits<std::uint32_t>::max();

// Index into the caller's points; CGAL leaves it unset on the vertices it
// creates where constraints cross.
struct VertexId {
  std::uint32_t index = no_index;
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexId, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, CGAL::Triangulation_face_base_with_info_2<int, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Kernel::Point_2;
using Loop = std::vector<Point>;

Loop to_loop(const std::vector<Vec2>& ring, const char* what) {
  Loop loop;
  loop.reserve(ring.size());
  for (const Vec2& p : ring) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw InputError("", std::string(what) + ": a point has a non-finite coordinate");
    loop.emplace_back(p[0], p[1]);
  }
  return loop;
}

// Inserts every point (numbered in order over all loops; a repeated point
// keeps its first number) and then every loop's edges, closing edge
// included, as constraints.
void insert_loops(Cdt& cdt, const std::vector<Loop>& loops) {
  std::vector<std::vector<Cdt::Vertex_handle>> handles(loops.size());
  std::uint32_t next = 0;
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (const Point& p : loops[l]) {
      Cdt::Vertex_handle v = cdt.insert(p);
      if (v->info().index == no_index) v->info().index = next;
      ++next;
      handles[l].push_back(v);
    }
  for (const auto& ring : handles)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Cdt::Vertex_handle a = ring[k], b = ring[(k + 1) % ring.size()];
      if (a != b) cdt.insert_constraint(a, b);
    }
}

// Even-odd point-in-loop test with exact orientation predicates; points on
// the boundary count as outside (the callers test interior points only).
bool inside(const Loop& loop, const Point& p) {
  bool in = false;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Point& a = loop[k];
    const Point& b = loop[(k + 1) % loop.size()];
    if ((a.y() > p.y()) == (b.y() > p.y())) continue;
    const CGAL::Orientation o = CGAL::orientation(a, b, p);
    if (b.y() > a.y() ? o == CGAL::LEFT_TURN : o == CGAL::RIGHT_TURN) in = !in;
  }
  return in;
}

// The finite triangles (counter-clockwise vertex numbers) of the regions
// where `in_domain(interior point)` holds. A region is a maximal set of
// faces connected across unconstrained edges; constraints bound the loops,
// so every region lies wholly inside or outside each loop and one interior
// point, the centroid of its largest triangle, decides for all its faces.
// This replaces the nesting-level parity of CGAL's polygon_triangulation
// example, which needs properly nested loops: holes that overlap, lie
// outside the outer loop, or loops used only as constraints would break it.
template <typename InDomain>
std::vector<std::uint32_t> domain_triangles(Cdt& cdt, const InDomain& in_domain) {
  std::vector<std::uint32_t> triangles;
  if (cdt.dimension() < 2) return triangles;
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info() = -1;

  struct Region {
    bool unbounded = false;
    double largest = -1;
    Cdt::Face_handle representative;
  };
  std::vector<Region> regions;
  std::vector<Cdt::Face_handle> stack;
  for (Cdt::Face_handle seed : cdt.all_face_handles()) {
    if (seed->info() >= 0) continue;
    const int id = static_cast<int>(regions.size());
    regions.emplace_back();
    Region& region = regions.back();
    seed->info() = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Cdt::Face_handle f = stack.back();
      stack.pop_back();
      if (cdt.is_infinite(f)) {
        region.unbounded = true;
      } else {
        const double area = std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
        if (area > region.largest) region.largest = area, region.representative = f;
      }
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle g = f->neighbor(i);
        if (g->info() < 0 && !f->is_constrained(i)) g->info() = id, stack.push_back(g);
      }
    }
  }
  std::vector<char> keep(regions.size(), 0);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const Region& region = regions[r];
    if (region.unbounded || !(region.largest > 0)) continue;
    const Cdt::Face_handle f = region.representative;
    keep[r] = in_domain(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
  }
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    if (!keep[static_cast<std::size_t>(f->info())]) continue;
    for (int i = 0; i < 3; ++i) triangles.push_back(f->vertex(i)->info().index);
  }
  return triangles;
}

}  // namespace

std::vector<std::uint32_t> triangulate_polygon(const std::vector<Vec2>& outer,
                                               const std::vector<std::vector<Vec2>>& holes) {
  if (outer.size() < 3) return {};
  std::vector<Loop> loops{to_loop(outer, "triangulate_polygon")};
  for (const auto& hole : holes) loops.push_back(to_loop(hole, "triangulate_polygon"));
  Cdt cdt;
  insert_loops(cdt, loops);
  for (Cdt::Vertex_handle v : cdt.finite_vertex_handles())
    if (v->info().index == no_index)
      throw InputError("", "triangulate_polygon: the polygon's loops cross each other (near " +
                               std::to_string(v->point().x()) + ", " + std::to_string(v->point().y()) +
                               "); it is not a simple polygon with holes");
  return domain_triangles(cdt, [&](const Point& p) {
    if (!inside(loops[0], p)) return false;
    for (std::size_t h = 1; h < loops.size(); ++h)
      if (inside(loops[h], p)) return false;
    return true;
  });
}

Subdivision constrained_triangulation(const std::vector<Vec2>& outer, const std::vector<std::vector<Vec2>>& loops) {
  Subdivision out;
  std::vector<Loop> rings{to_loop(outer, "constrained_triangulation")};
  for (const auto& loop : loops) rings.push_back(to_loop(loop, "constrained_triangulation"));
  out.points = outer;
  for (const auto& loop : loops) out.points.insert(out.points.end(), loop.begin(), loop.end());
  if (outer.size() < 3) return out;

  Cdt cdt;
  insert_loops(cdt, rings);
  // Crossings, numbered after the input points in (x, y) order.
  std::vector<Cdt::Vertex_handle> crossings;
  for (Cdt::Vertex_handle v : cdt.finite_vertex_handles())
    if (v->info().index == no_index) crossings.push_back(v);
  std::sort(crossings.begin(), crossings.end(),
            [](Cdt::Vertex_handle a, Cdt::Vertex_handle b) { return a->point() < b->point(); });
  for (Cdt::Vertex_handle v : crossings) {
    v->info().index = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back({v->point().x(), v->point().y()});
  }
  out.triangles = domain_triangles(cdt, [&](const Point& p) { return inside(rings[0], p); });
  return out;
}

}  // namespace gf::abstraction
