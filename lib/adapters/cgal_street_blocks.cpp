// street_blocks() on a CGAL planar arrangement of segments (exact kernel).
#include "geo/street_blocks.h"

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <unordered_set>
#include <vector>

#include "core/error.h"

namespace gf::geo {

namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Traits = CGAL::Arr_segment_traits_2<Kernel>;
using Arrangement = CGAL::Arrangement_2<Traits>;
using Point = Traits::Point_2;
using Segment = Traits::X_monotone_curve_2;
using Face = Arrangement::Face_const_handle;
using Halfedge = Arrangement::Halfedge_const_handle;

Vec2 to_vec(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

const void* key(Halfedge h) { return &*h; }

// A halfedge is part of a ring of its face when the face lies on one side
// of the edge only; otherwise the edge is a dead end or part of a road tree
// inside the face.
bool on_ring(Halfedge h) { return h->twin()->face() != h->face(); }

// The ring halfedge that follows `h` around its face: the next halfedge of
// the face, turning further around the target vertex past every dead end
// leaving it. Pairs incoming and outgoing ring halfedges at each vertex
// within the same wedge of the face, so an excursion along a dead end to a
// separate loop does not splice that loop into the ring.
Halfedge next_on_ring(Halfedge h) {
  Halfedge e = h->next();
  for (std::size_t guard = 0; !on_ring(e); ++guard) {
    e = e->twin()->next();
    if (guard > 1'000'000) break;  // cannot happen on a valid arrangement
  }
  return e;
}

void collect(Arrangement::Ccb_halfedge_const_circulator first, std::vector<Halfedge>& out) {
  auto c = first;
  do {
    Halfedge h = c;
    if (on_ring(h)) out.push_back(h);
  } while (++c != first);
}

// The block of a bounded face, or false when it has no usable outer ring.
bool face_block(Face f, Polygon& block) {
  std::vector<Halfedge> ring_edges;
  if (f->has_outer_ccb()) collect(f->outer_ccb(), ring_edges);
  for (auto it = f->inner_ccbs_begin(); it != f->inner_ccbs_end(); ++it) collect(*it, ring_edges);

  std::unordered_set<const void*> used;
  std::vector<Ring> outers;
  for (Halfedge start : ring_edges) {
    if (used.count(key(start))) continue;
    Ring ring;
    Halfedge h = start;
    do {
      used.insert(key(h));
      ring.push_back(to_vec(h->source()->point()));
      h = next_on_ring(h);
    } while (h != start && !used.count(key(h)));
    if (ring.size() < 3) continue;
    // With the face on the left, its outer boundary runs counter-clockwise
    // and the boundaries of everything inside it clockwise.
    (signed_area(ring) > 0.0 ? outers : block.holes).push_back(std::move(ring));
  }
  if (outers.empty()) return false;
  // A bounded face has one outer boundary; keep the largest ring should
  // rounding ever produce more.
  auto largest = std::max_element(outers.begin(), outers.end(),
                                  [](const Ring& a, const Ring& b) { return signed_area(a) < signed_area(b); });
  block.outer = std::move(*largest);
  return true;
}

}  // namespace

std::vector<Polygon> street_blocks(const std::vector<Polyline>& roads, const StreetBlockOptions& options) {
  std::vector<Segment> segments;
  for (std::size_t r = 0; r < roads.size(); ++r) {
    const Polyline& road = roads[r];
    for (Vec2 v : road)
      if (!std::isfinite(v.x) || !std::isfinite(v.y))
        throw InputError("road " + std::to_string(r), "non-finite coordinate");
    for (std::size_t i = 0; i + 1 < road.size(); ++i) {
      const Point a(road[i].x, road[i].y), b(road[i + 1].x, road[i + 1].y);
      if (a != b) segments.emplace_back(a, b);
    }
  }
  if (segments.empty()) return {};

  Arrangement arrangement;
  CGAL::insert(arrangement, segments.begin(), segments.end());

  struct Block {
    Polygon polygon;
    Vec2 centre;
    double area;
  };
  std::vector<Block> blocks;
  for (auto f = arrangement.faces_begin(); f != arrangement.faces_end(); ++f) {
    if (f->is_unbounded() || f->is_fictitious()) continue;
    Polygon polygon;
    if (!face_block(f, polygon)) continue;
    const double a = area(polygon);
    if (!(a >= options.min_area && a <= options.max_area)) continue;
    const Vec2 c = centroid(polygon);
    blocks.push_back({std::move(polygon), c, a});
  }
  std::sort(blocks.begin(), blocks.end(), [](const Block& p, const Block& q) {
    return std::tie(p.centre.x, p.centre.y, p.area) < std::tie(q.centre.x, q.centre.y, q.area);
  });
  std::vector<Polygon> out;
  out.reserve(blocks.size());
  for (Block& b : blocks) out.push_back(std::move(b.polygon));
  return out;
}

}  // namespace gf::geo
