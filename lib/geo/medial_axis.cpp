// Medial axis as the inner part of the Voronoi diagram of the polygon's
// boundary segments (D. T. Lee, "Medial axis transformation of a planar
// shape", IEEE TPAMI 4(4), 1982): every Voronoi edge inside the polygon that
// is not incident to a segment's own endpoint (a "secondary" edge) belongs to
// the medial axis. Boost.Polygon builds the segment Voronoi diagram on an
// integer grid; we keep the primary, finite edges inside the polygon, turn
// them into a graph and chain degree-2 nodes into branches.
//
// Pruning: the raw medial axis has a spur to every convex corner. A leaf
// branch (one end of degree 1, the other a junction) is dropped when its
// length is below prune_ratio * clearance at its junction end. For a corner
// of interior angle t the spur is r / sin(t/2) long (r the junction's
// clearance), so the default ratio 2 removes the spurs of corners wider than
// 60 degrees and keeps those into sharp corners (long narrow tips). Passes
// repeat, re-chaining in between so that junctions left with two branches
// merge them, until no branch is dropped.
//
// Cost: clearances use geo::distance_to_boundary (linear in the vertex
// count), so the whole run is quadratic in the vertex count; fine for the
// few-hundred-vertex polygons of urban plots.
#include "geo/medial_axis.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>

#include "core/error.h"

namespace gf::geo {
namespace {

namespace bp = boost::polygon;

using VoronoiDiagram = bp::voronoi_diagram<double>;
using VoronoiVertex = VoronoiDiagram::vertex_type;
using VoronoiEdge = VoronoiDiagram::edge_type;
using VoronoiCell = VoronoiDiagram::cell_type;

// Grid coordinates stay within [0, 2^30]: fits Boost's int32 input and keeps
// the exact int64 orientation tests below free of overflow.
constexpr std::int64_t kMaxCoord = std::int64_t{1} << 30;
// Safety cap on the points of one discretised parabolic edge.
constexpr long kMaxCurvePoints = 100000;

[[noreturn]] void fail(const std::string& what) { throw InputError("medial axis", what); }

struct IPoint {
  std::int64_t x = 0;
  std::int64_t y = 0;
};
bool operator==(IPoint a, IPoint b) { return a.x == b.x && a.y == b.y; }

struct ISeg {
  IPoint a, b;
};

// Sign of cross(b - a, c - a), exact.
int orient(IPoint a, IPoint b, IPoint c) {
  const std::int64_t v = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return (v > 0) - (v < 0);
}

// p is collinear with segment ab: is it within the segment's box?
bool within(IPoint a, IPoint b, IPoint p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// True when two boundary segments meet anywhere but at one shared endpoint
// (crossing, touching an interior, overlapping, or duplicated): input that the
// Voronoi builder does not support.
bool bad_pair(const ISeg& s, const ISeg& t) {
  const bool aa = s.a == t.a, ab = s.a == t.b, ba = s.b == t.a, bb = s.b == t.b;
  if ((aa && bb) || (ab && ba)) return true;
  if (aa || ab || ba || bb) {
    const IPoint p = (aa || ab) ? s.a : s.b;
    const IPoint q = (aa || ab) ? s.b : s.a;
    const IPoint r = (aa || ba) ? t.b : t.a;
    // Two distinct lines through p meet only at p; collinear ones overlap
    // when the other ends lie on the same side of p.
    if (orient(p, q, r) != 0) return false;
    return (q.x - p.x) * (r.x - p.x) + (q.y - p.y) * (r.y - p.y) > 0;
  }
  const int o1 = orient(s.a, s.b, t.a), o2 = orient(s.a, s.b, t.b);
  const int o3 = orient(t.a, t.b, s.a), o4 = orient(t.a, t.b, s.b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && within(s.a, s.b, t.a)) || (o2 == 0 && within(s.a, s.b, t.b)) ||
         (o3 == 0 && within(t.a, t.b, s.a)) || (o4 == 0 && within(t.a, t.b, s.b));
}

// Sweep over x intervals; throws on the first bad pair.
void check_segments(const std::vector<ISeg>& segs, double snap) {
  std::vector<std::size_t> order(segs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto min_x = [&](std::size_t i) { return std::min(segs[i].a.x, segs[i].b.x); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return min_x(i) < min_x(j); });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const ISeg& s = segs[order[k]];
    const std::int64_t max_x = std::max(s.a.x, s.b.x);
    const std::int64_t lo_y = std::min(s.a.y, s.b.y), hi_y = std::max(s.a.y, s.b.y);
    for (std::size_t m = k + 1; m < order.size() && min_x(order[m]) <= max_x; ++m) {
      const ISeg& t = segs[order[m]];
      if (std::max(t.a.y, t.b.y) < lo_y || std::min(t.a.y, t.b.y) > hi_y) continue;
      if (bad_pair(s, t))
        fail("polygon rings cross, overlap or touch along an edge once snapped to a " + std::to_string(snap) +
             " m grid");
    }
  }
}

bool lex_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
bool same_point(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

// Grid frame: metres = origin + grid * snap.
struct Frame {
  Vec2 origin;
  double snap = 1.0;
  Vec2 to_metres(Vec2 g) const { return {origin.x + g.x * snap, origin.y + g.y * snap}; }
};

Vec2 to_vec(IPoint p) { return {static_cast<double>(p.x), static_cast<double>(p.y)}; }

// Interior points (grid units) of the parabolic arc from v0 to v1 between the
// point site p and the segment site ab: the points q with |q - p| equal to the
// distance from q to the line ab. In the frame with the u axis along ab and
// the origin at the foot of p (p = (0, h), h > 0), that is
//   v = (u^2 + h^2) / (2 h).
// Samples are uniform in u; the chord between samples is at most
// du * sqrt(1 + (max |u| / h)^2), which is kept below `step`.
std::vector<Vec2> parabola_interior(Vec2 p, Vec2 a, Vec2 b, Vec2 v0, Vec2 v1, double step) {
  std::vector<Vec2> out;
  const Vec2 d = b - a;
  const double len = length(d);
  if (!(len > 0.0)) return out;
  const Vec2 t = d * (1.0 / len);
  Vec2 n{-t.y, t.x};
  double h = dot(p - a, n);
  if (h < 0.0) {
    n = n * -1.0;
    h = -h;
  }
  if (!(h > 1e-9)) return out;  // degenerate: straight chord
  const Vec2 foot = a + t * dot(p - a, t);
  const double u0 = dot(v0 - foot, t), u1 = dot(v1 - foot, t);
  const double u_max = std::max(std::abs(u0), std::abs(u1));
  const double bound = std::abs(u1 - u0) * std::sqrt(1.0 + (u_max / h) * (u_max / h));
  const double want = std::ceil(bound / step);
  if (!(want > 1.0)) return out;
  const long count = want < static_cast<double>(kMaxCurvePoints) ? static_cast<long>(want) : kMaxCurvePoints;
  out.reserve(static_cast<std::size_t>(count - 1));
  for (long k = 1; k < count; ++k) {
    const double u = u0 + (u1 - u0) * static_cast<double>(k) / static_cast<double>(count);
    const double v = (u * u + h * h) / (2.0 * h);
    out.push_back(foot + t * u + n * v);
  }
  return out;
}

struct GraphEdge {
  int a = 0, b = 0;       // node indices
  std::vector<Vec2> pts;  // metres, from node a to node b
  double len = 0.0;
  bool alive = true;
};

struct Chain {
  std::vector<int> edges;
  std::vector<bool> reversed;
  int start = 0, end = 0;
  bool cycle = false;  // a loop through degree-2 nodes only
};

// Chains the alive edges into maximal paths between nodes of degree != 2,
// then the remaining pure cycles. `degree` receives the alive degrees.
std::vector<Chain> chain_edges(const std::vector<GraphEdge>& edges, std::size_t num_nodes, std::vector<int>& degree) {
  std::vector<std::vector<int>> adj(num_nodes);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (!edges[e].alive) continue;
    adj[static_cast<std::size_t>(edges[e].a)].push_back(static_cast<int>(e));
    adj[static_cast<std::size_t>(edges[e].b)].push_back(static_cast<int>(e));
  }
  degree.assign(num_nodes, 0);
  for (std::size_t i = 0; i < num_nodes; ++i) degree[i] = static_cast<int>(adj[i].size());

  std::vector<char> visited(edges.size(), 0);
  auto walk = [&](int start, int e) {
    Chain c;
    c.start = start;
    int cur = start;
    while (true) {
      visited[static_cast<std::size_t>(e)] = 1;
      const GraphEdge& g = edges[static_cast<std::size_t>(e)];
      const bool rev = g.a != cur;
      c.edges.push_back(e);
      c.reversed.push_back(rev);
      cur = rev ? g.a : g.b;
      const std::vector<int>& here = adj[static_cast<std::size_t>(cur)];
      if (here.size() != 2) break;
      const int next = here[0] == e ? here[1] : here[0];
      if (visited[static_cast<std::size_t>(next)]) break;
      e = next;
    }
    c.end = cur;
    return c;
  };

  std::vector<Chain> chains;
  for (std::size_t i = 0; i < num_nodes; ++i) {
    if (adj[i].empty() || adj[i].size() == 2) continue;
    for (int e : adj[i])
      if (!visited[static_cast<std::size_t>(e)]) chains.push_back(walk(static_cast<int>(i), e));
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (!edges[e].alive || visited[e]) continue;
    chains.push_back(walk(edges[e].a, static_cast<int>(e)));
    chains.back().cycle = true;
  }
  return chains;
}

double chain_length(const Chain& c, const std::vector<GraphEdge>& edges) {
  double len = 0.0;
  for (int e : c.edges) len += edges[static_cast<std::size_t>(e)].len;
  return len;
}

std::vector<Vec2> chain_points(const Chain& c, const std::vector<GraphEdge>& edges) {
  std::vector<Vec2> pts;
  for (std::size_t k = 0; k < c.edges.size(); ++k) {
    const std::vector<Vec2>& src = edges[static_cast<std::size_t>(c.edges[k])].pts;
    auto add = [&](Vec2 p) {
      if (pts.empty() || !same_point(pts.back(), p)) pts.push_back(p);
    };
    if (c.reversed[k])
      for (auto it = src.rbegin(); it != src.rend(); ++it) add(*it);
    else
      for (Vec2 p : src) add(p);
  }
  return pts;
}

// Deterministic orientation: an open branch starts at its smaller end; a pure
// cycle starts at its smallest point; a closed polyline runs towards the
// smaller of its two neighbours of the first point.
void orient_points(std::vector<Vec2>& pts, bool cycle) {
  if (pts.size() < 2) return;
  const bool closed = same_point(pts.front(), pts.back());
  if (!closed) {
    if (lex_less(pts.back(), pts.front())) std::reverse(pts.begin(), pts.end());
    return;
  }
  if (cycle) {
    pts.pop_back();
    const auto smallest = std::min_element(pts.begin(), pts.end(), lex_less);
    std::rotate(pts.begin(), smallest, pts.end());
    pts.push_back(pts.front());
  }
  if (pts.size() >= 4 && lex_less(pts[pts.size() - 2], pts[1])) std::reverse(pts.begin(), pts.end());
}

}  // namespace

std::vector<MedialBranch> medial_axis(const Polygon& polygon, const MedialAxisOptions& options) {
  if (!(std::isfinite(options.prune_ratio) && options.prune_ratio >= 0.0))
    fail("prune_ratio must be a finite number >= 0");
  if (!(std::isfinite(options.curve_step) && options.curve_step > 0.0)) fail("curve_step must be a finite number > 0");
  if (!(std::isfinite(options.snap) && options.snap > 0.0)) fail("snap must be a finite number > 0");
  if (polygon.outer.size() < 3) fail("outer ring has fewer than 3 vertices");

  Box box;
  auto scan = [&](const Ring& ring) {
    for (Vec2 p : ring) {
      if (!(std::isfinite(p.x) && std::isfinite(p.y))) fail("polygon has a non-finite coordinate");
      box.extend(p);
    }
  };
  scan(polygon.outer);
  for (const Ring& h : polygon.holes) scan(h);
  const double extent = std::max(box.width(), box.height());
  if (!(extent / options.snap <= static_cast<double>(kMaxCoord)))
    fail("polygon extent " + std::to_string(extent) + " m is too large for a " + std::to_string(options.snap) +
         " m grid");

  const Frame frame{box.min, options.snap};
  // Points closer than this to the (un-snapped) boundary count as on it:
  // snapping moves the boundary by up to ~0.7 snap.
  const double eps = std::max(options.snap, 1e-6 * extent);

  // Snap the rings; drop consecutive duplicates and rings that collapse to a
  // line or a point.
  std::vector<ISeg> segs;
  auto add_ring = [&](const Ring& ring) {
    std::vector<IPoint> g;
    g.reserve(ring.size());
    for (Vec2 p : ring) {
      const IPoint q{std::llround((p.x - box.min.x) / options.snap), std::llround((p.y - box.min.y) / options.snap)};
      if (g.empty() || !(g.back() == q)) g.push_back(q);
    }
    while (g.size() > 1 && g.back() == g.front()) g.pop_back();
    if (g.size() < 3) return;
    bool flat = true;
    for (std::size_t i = 1; i + 1 < g.size() && flat; ++i) flat = orient(g[0], g[i], g[i + 1]) == 0;
    if (flat) return;
    for (std::size_t i = 0; i < g.size(); ++i) segs.push_back({g[i], g[(i + 1) % g.size()]});
  };
  add_ring(polygon.outer);
  for (const Ring& h : polygon.holes) add_ring(h);
  check_segments(segs, options.snap);

  // Voronoi diagram of the segments (grid units).
  VoronoiDiagram vd;
  if (!segs.empty()) {
    std::vector<bp::segment_data<std::int32_t>> input;
    input.reserve(segs.size());
    for (const ISeg& s : segs)
      input.emplace_back(
          bp::point_data<std::int32_t>(static_cast<std::int32_t>(s.a.x), static_cast<std::int32_t>(s.a.y)),
          bp::point_data<std::int32_t>(static_cast<std::int32_t>(s.b.x), static_cast<std::int32_t>(s.b.y)));
    bp::construct_voronoi(input.begin(), input.end(), &vd);
  }

  // Vertex classification, cached by vertex pointer.
  struct VertexInfo {
    Vec2 pos;             // metres
    bool usable = false;  // inside the polygon or on its boundary
    int node = -1;
  };
  std::unordered_map<const VoronoiVertex*, VertexInfo> vinfo;
  auto info = [&](const VoronoiVertex* v) -> VertexInfo& {
    auto [it, fresh] = vinfo.try_emplace(v);
    if (fresh) {
      it->second.pos = frame.to_metres({v->x(), v->y()});
      it->second.usable = distance_to_boundary(polygon, it->second.pos) < eps || contains(polygon, it->second.pos);
    }
    return it->second;
  };
  auto point_site = [&](const VoronoiCell* c) {
    const ISeg& s = segs[c->source_index()];
    return to_vec(c->source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT ? s.a : s.b);
  };
  const double step = options.curve_step / options.snap;

  std::vector<Vec2> node_pos;
  std::vector<double> node_clear;
  std::vector<GraphEdge> edges;
  for (const VoronoiEdge& e : vd.edges()) {
    if (e.twin() < &e) continue;  // each edge once
    if (!e.is_primary() || !e.is_finite()) continue;
    const VoronoiVertex* v0 = e.vertex0();
    const VoronoiVertex* v1 = e.vertex1();
    if (v0 == v1) continue;
    VertexInfo& i0 = info(v0);
    VertexInfo& i1 = info(v1);
    if (!i0.usable || !i1.usable) continue;

    GraphEdge g;
    g.pts.push_back(i0.pos);
    if (e.is_curved()) {
      const VoronoiCell* pc = e.cell();
      const VoronoiCell* sc = e.twin()->cell();
      if (pc->contains_segment()) std::swap(pc, sc);
      if (pc->contains_point() && sc->contains_segment()) {
        const ISeg& s = segs[sc->source_index()];
        for (Vec2 q :
             parabola_interior(point_site(pc), to_vec(s.a), to_vec(s.b), {v0->x(), v0->y()}, {v1->x(), v1->y()}, step))
          g.pts.push_back(frame.to_metres(q));
      }
    }
    g.pts.push_back(i1.pos);

    // The whole edge lies on one side of the boundary: test a middle point.
    const std::size_t m = g.pts.size() / 2;
    const Vec2 mid = g.pts.size() % 2 == 1 ? g.pts[m] : (g.pts[m - 1] + g.pts[m]) * 0.5;
    if (!contains(polygon, mid) || distance_to_boundary(polygon, mid) < eps) continue;

    for (std::size_t k = 1; k < g.pts.size(); ++k) g.len += distance(g.pts[k - 1], g.pts[k]);
    for (VertexInfo* vi : {&i0, &i1}) {
      if (vi->node < 0) {
        vi->node = static_cast<int>(node_pos.size());
        node_pos.push_back(vi->pos);
        node_clear.push_back(distance_to_boundary(polygon, vi->pos));
      }
    }
    g.a = i0.node;
    g.b = i1.node;
    edges.push_back(std::move(g));
  }

  // Prune leaf branches and re-chain until nothing changes: a polygon that
  // approximates a circle sheds its tree of small spurs down to one point.
  std::vector<int> degree;
  for (int pass = 0; pass < 64; ++pass) {
    bool changed = false;
    for (const Chain& c : chain_edges(edges, node_pos.size(), degree)) {
      if (c.cycle || c.start == c.end) continue;
      const bool leaf_start = degree[static_cast<std::size_t>(c.start)] == 1;
      const bool leaf_end = degree[static_cast<std::size_t>(c.end)] == 1;
      if (leaf_start == leaf_end) continue;  // inner branch or an isolated path
      const int junction = leaf_start ? c.end : c.start;
      if (chain_length(c, edges) < options.prune_ratio * node_clear[static_cast<std::size_t>(junction)]) {
        for (int e : c.edges) edges[static_cast<std::size_t>(e)].alive = false;
        changed = true;
      }
    }
    if (!changed) break;
  }

  std::vector<MedialBranch> out;
  for (const Chain& c : chain_edges(edges, node_pos.size(), degree)) {
    MedialBranch b;
    b.points = chain_points(c, edges);
    orient_points(b.points, c.cycle);
    out.push_back(std::move(b));
  }

  if (out.empty()) {
    MedialBranch b;
    if (!node_pos.empty()) {
      const auto best = std::max_element(node_clear.begin(), node_clear.end());
      b.points.push_back(node_pos[static_cast<std::size_t>(best - node_clear.begin())]);
    } else {
      b.points.push_back(centroid(polygon));
    }
    out.push_back(std::move(b));
  }

  for (MedialBranch& b : out) {
    b.clearance.reserve(b.points.size());
    for (Vec2 p : b.points) b.clearance.push_back(distance_to_boundary(polygon, p));
  }
  std::sort(out.begin(), out.end(), [](const MedialBranch& x, const MedialBranch& y) {
    return std::lexicographical_compare(x.points.begin(), x.points.end(), y.points.begin(), y.points.end(), lex_less);
  });
  return out;
}

}  // namespace gf::geo
