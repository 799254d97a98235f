// geo/offset.h through CGAL's straight skeleton.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/create_offset_polygons_from_polygon_with_holes_2.h>

#include <algorithm>
#include <tuple>

#include "geo/offset.h"

namespace gf::geo {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPolygon = CGAL::Polygon_2<K>;
using CgalPolygonWithHoles = CGAL::Polygon_with_holes_2<K>;

CgalPolygon to_cgal(const Ring& ring, bool ccw) {
  CgalPolygon p;
  for (Vec2 v : ring) p.push_back(K::Point_2(v.x, v.y));
  if (p.size() >= 3 && p.is_counterclockwise_oriented() != ccw) p.reverse_orientation();
  return p;
}

Ring from_cgal(const CgalPolygon& p) {
  Ring r;
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it) r.push_back({it->x(), it->y()});
  return r;
}

}  // namespace

std::vector<Polygon> inset(const Polygon& polygon, double d) {
  if (!(d > 0.0) || polygon.outer.size() < 3) return {polygon};
  CgalPolygonWithHoles in(to_cgal(polygon.outer, true));
  for (const Ring& h : polygon.holes)
    if (h.size() >= 3) in.add_hole(to_cgal(h, false));
  const auto parts = CGAL::create_interior_skeleton_and_offset_polygons_with_holes_2(d, in);
  std::vector<Polygon> out;
  for (const auto& part : parts) {
    Polygon p;
    p.outer = from_cgal(part->outer_boundary());
    for (auto h = part->holes_begin(); h != part->holes_end(); ++h) p.holes.push_back(from_cgal(*h));
    if (p.outer.size() >= 3 && std::abs(signed_area(p.outer)) > 1e-9) out.push_back(std::move(p));
  }
  // A fixed order: by the lowest-leftmost vertex of the outer ring.
  auto key = [](const Polygon& p) {
    const Vec2 m = *std::min_element(p.outer.begin(), p.outer.end(),
                                     [](Vec2 a, Vec2 b) { return std::tie(a.x, a.y) < std::tie(b.x, b.y); });
    return std::make_pair(m.x, m.y);
  };
  std::sort(out.begin(), out.end(), [&](const Polygon& a, const Polygon& b) { return key(a) < key(b); });
  return out;
}

}  // namespace gf::geo
