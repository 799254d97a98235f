#include "geo/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

namespace gf::geo {

namespace {

constexpr double kMinArea = 1e-6;  // m²

std::string ring_name(std::size_t ring) { return ring == 0 ? "outer ring" : "hole " + std::to_string(ring); }

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string format_point(Vec2 p) { return "(" + format_number(p.x) + ", " + format_number(p.y) + ")"; }

const PointFormat& default_format() {
  static const PointFormat f = format_point;
  return f;
}

// Keeps a vertex unless it is within `tolerance` of the previous kept one
// (a NaN vertex is always kept), then drops closing repeats.
void dedupe_ring(Ring& ring, double tolerance) {
  Ring out;
  out.reserve(ring.size());
  for (Vec2 p : ring)
    if (out.empty() || !(distance(out.back(), p) <= tolerance)) out.push_back(p);
  while (out.size() > 1 && distance(out.back(), out.front()) <= tolerance) out.pop_back();
  ring = std::move(out);
}

bool finite(const Ring& ring) {
  return std::all_of(ring.begin(), ring.end(), [](Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); });
}

struct Edge {
  Vec2 a, b;
  std::uint32_t part = 0;
  std::uint32_t ring = 0;
  std::uint32_t index = 0;  // position of `a` in its ring
  std::uint32_t ring_size = 0;
};

void add_ring_edges(std::vector<Edge>& edges, const Ring& ring, std::uint32_t part, std::uint32_t ring_index) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i)
    edges.push_back(
        {ring[i], ring[(i + 1) % n], part, ring_index, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n)});
}

Box edge_box(const Edge& e, double pad) {
  return {{std::min(e.a.x, e.b.x) - pad, std::min(e.a.y, e.b.y) - pad},
          {std::max(e.a.x, e.b.x) + pad, std::max(e.a.y, e.b.y) + pad}};
}

// Calls f(i, j) (indices into `edges`, i < j) once for every pair of edges
// whose boxes, grown by `pad`, overlap. Stops early when f returns true.
// Edges go into the cells of a uniform grid their box covers; a pair that
// shares several cells is reported only from the cell holding the low corner
// of the overlap of their cell ranges.
template <class F>
void for_each_close_pair(const std::vector<Edge>& edges, double pad, F&& f) {
  const std::size_t n = edges.size();
  if (n < 2) return;
  Box all;
  double total_length = 0.0;
  std::vector<Box> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    boxes[i] = edge_box(edges[i], pad);
    all.extend(boxes[i]);
    total_length += distance(edges[i].a, edges[i].b);
  }
  const double w = std::max(all.width(), 0.0), h = std::max(all.height(), 0.0);
  const double nd = static_cast<double>(n);
  double cell = std::max({std::sqrt(w * h / nd), total_length / nd, std::max(w, h) / nd});
  if (!(cell > 0.0)) cell = 1.0;
  std::size_t nx = 0, ny = 0;
  for (;;) {
    nx = static_cast<std::size_t>(w / cell) + 1;
    ny = static_cast<std::size_t>(h / cell) + 1;
    if (static_cast<double>(nx) * static_cast<double>(ny) <= 4.0 * nd + 64.0) break;
    cell *= 1.5;
  }
  auto cell_x = [&](double x) {
    const double c = std::floor((x - all.min.x) / cell);
    return static_cast<std::size_t>(std::clamp(c, 0.0, static_cast<double>(nx - 1)));
  };
  auto cell_y = [&](double y) {
    const double c = std::floor((y - all.min.y) / cell);
    return static_cast<std::size_t>(std::clamp(c, 0.0, static_cast<double>(ny - 1)));
  };
  struct Range {
    std::size_t x0, y0, x1, y1;
  };
  std::vector<Range> ranges(n);
  std::vector<std::size_t> start(nx * ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ranges[i] = {cell_x(boxes[i].min.x), cell_y(boxes[i].min.y), cell_x(boxes[i].max.x), cell_y(boxes[i].max.y)};
    for (std::size_t y = ranges[i].y0; y <= ranges[i].y1; ++y)
      for (std::size_t x = ranges[i].x0; x <= ranges[i].x1; ++x) ++start[y * nx + x + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> items(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t y = ranges[i].y0; y <= ranges[i].y1; ++y)
      for (std::size_t x = ranges[i].x0; x <= ranges[i].x1; ++x)
        items[fill[y * nx + x]++] = static_cast<std::uint32_t>(i);
  for (std::size_t y = 0; y < ny; ++y)
    for (std::size_t x = 0; x < nx; ++x) {
      const std::size_t c = y * nx + x;
      for (std::size_t u = start[c]; u < start[c + 1]; ++u)
        for (std::size_t v = u + 1; v < start[c + 1]; ++v) {
          const std::size_t i = items[u], j = items[v];
          if (std::max(ranges[i].x0, ranges[j].x0) != x || std::max(ranges[i].y0, ranges[j].y0) != y) continue;
          if (!boxes[i].overlaps(boxes[j])) continue;
          if (f(i, j)) return;
        }
    }
}

// Signed distance of c from the line through a and b (positive on the left).
double side(Vec2 a, Vec2 b, Vec2 c) {
  const double len = distance(a, b);
  return len > 0.0 ? cross(b - a, c - a) / len : distance(a, c);
}

struct Contact {
  bool hit = false;
  bool proper = false;  // the segments cross at one interior point
  Vec2 at;
};

// Whether segments pq and rs come within `tol` of each other.
Contact contact(Vec2 p, Vec2 q, Vec2 r, Vec2 s, double tol) {
  const double d1 = side(p, q, r), d2 = side(p, q, s);
  const double d3 = side(r, s, p), d4 = side(r, s, q);
  auto opposite = [tol](double u, double v) { return (u > tol && v < -tol) || (u < -tol && v > tol); };
  if (opposite(d1, d2) && opposite(d3, d4)) return {true, true, p + (q - p) * (d3 / (d3 - d4))};
  if (distance_to_segment(r, p, q) <= tol) return {true, false, r};
  if (distance_to_segment(s, p, q) <= tol) return {true, false, s};
  if (distance_to_segment(p, r, s) <= tol) return {true, false, p};
  if (distance_to_segment(q, r, s) <= tol) return {true, false, q};
  return {};
}

// Edges a->b and b->c of one ring: do they run back over each other?
bool doubles_back(Vec2 a, Vec2 b, Vec2 c, double tol) {
  if (dot(a - b, c - b) <= 0.0) return false;
  return distance_to_segment(c, a, b) <= tol || distance_to_segment(a, b, c) <= tol;
}

// The problem (if any) of two edges of one polygon.
std::string edge_pair_problem(const Edge& e, const Edge& f, double tol, const PointFormat& fmt) {
  if (e.ring == f.ring) {
    const std::uint32_t n = e.ring_size;
    if ((e.index + 1) % n == f.index || (f.index + 1) % n == e.index) {
      const Edge& first = (e.index + 1) % n == f.index ? e : f;
      const Edge& second = &first == &e ? f : e;
      if (doubles_back(first.a, first.b, second.b, tol))
        return ring_name(e.ring) + ": self-intersection near " + fmt(first.b);
      return {};
    }
  }
  const Contact c = contact(e.a, e.b, f.a, f.b, tol);
  if (!c.hit) return {};
  if (e.ring == f.ring) return ring_name(e.ring) + ": self-intersection near " + fmt(c.at);
  const std::uint32_t lo = std::min(e.ring, f.ring), hi = std::max(e.ring, f.ring);
  if (lo == 0) return ring_name(hi) + (c.proper ? " crosses" : " touches") + " the outer ring near " + fmt(c.at);
  return "holes " + std::to_string(lo) + " and " + std::to_string(hi) + (c.proper ? " overlap" : " touch") + " near " +
         fmt(c.at);
}

// Whether the triangles fanned out from the first vertex all but vanish.
bool flat(const Ring& ring) {
  double sum = 0.0;
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) sum += std::abs(cross(ring[i] - ring[0], ring[i + 1] - ring[0]));
  return 0.5 * sum < kMinArea;
}

// Checks a polygon whose rings are already deduplicated.
std::string clean_polygon_problem(const Polygon& polygon, double tol, const PointFormat& fmt) {
  const std::size_t rings = 1 + polygon.holes.size();
  auto ring_at = [&](std::size_t k) -> const Ring& { return k == 0 ? polygon.outer : polygon.holes[k - 1]; };
  for (std::size_t k = 0; k < rings; ++k)
    if (ring_at(k).size() < 3) return ring_name(k) + ": fewer than 3 distinct vertices";
  auto zero_area = [](std::size_t k) { return k == 0 ? std::string("zero area") : ring_name(k) + ": zero area"; };
  // A flat ring (all vertices on one line) is reported as zero area rather
  // than as running back over itself; a bow-tie, whose signed area may also
  // vanish, is left to the intersection test.
  for (std::size_t k = 0; k < rings; ++k)
    if (flat(ring_at(k))) return zero_area(k);

  std::vector<Edge> edges;
  for (std::size_t k = 0; k < rings; ++k) add_ring_edges(edges, ring_at(k), 0, static_cast<std::uint32_t>(k));
  std::string problem;
  for_each_close_pair(edges, tol, [&](std::size_t i, std::size_t j) {
    problem = edge_pair_problem(edges[i], edges[j], tol, fmt);
    return !problem.empty();
  });
  if (!problem.empty()) return problem;
  for (std::size_t k = 0; k < rings; ++k)
    if (std::abs(signed_area(ring_at(k))) < kMinArea) return zero_area(k);

  // No ring touches another now, so one vertex tells where a whole hole lies.
  for (std::size_t k = 1; k < rings; ++k)
    if (!contains(polygon.outer, ring_at(k).front())) return ring_name(k) + " lies outside the outer ring";

  const std::size_t holes = polygon.holes.size();
  std::vector<Box> boxes(holes);
  std::vector<std::size_t> order(holes);
  for (std::size_t k = 0; k < holes; ++k) {
    boxes[k] = bounds(polygon.holes[k]);
    order[k] = k;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return boxes[a].min.x < boxes[b].min.x || (boxes[a].min.x == boxes[b].min.x && a < b);
  });
  for (std::size_t inner : order) {
    const Vec2 v = polygon.holes[inner].front();
    for (std::size_t outer : order) {
      if (boxes[outer].min.x > boxes[inner].min.x) break;
      if (outer == inner || !boxes[outer].contains(v)) continue;
      if (contains(polygon.holes[outer], v)) {
        const std::size_t lo = std::min(inner, outer) + 1, hi = std::max(inner, outer) + 1;
        return "holes " + std::to_string(lo) + " and " + std::to_string(hi) + " overlap (hole " +
               std::to_string(inner + 1) + " lies inside hole " + std::to_string(outer + 1) + ")";
      }
    }
  }
  return {};
}

bool polygon_finite(const Polygon& polygon, std::string& problem) {
  if (!finite(polygon.outer)) {
    problem = "outer ring: non-finite coordinate";
    return false;
  }
  for (std::size_t k = 0; k < polygon.holes.size(); ++k)
    if (!finite(polygon.holes[k])) {
      problem = ring_name(k + 1) + ": non-finite coordinate";
      return false;
    }
  return true;
}

std::string parts_overlap(std::size_t i, std::size_t j, Vec2 at, const PointFormat& fmt) {
  return "parts " + std::to_string(std::min(i, j)) + " and " + std::to_string(std::max(i, j)) + " overlap near " +
         fmt(at);
}

}  // namespace

void remove_duplicate_vertices(Polygon& polygon, double tolerance) {
  dedupe_ring(polygon.outer, tolerance);
  for (Ring& h : polygon.holes) dedupe_ring(h, tolerance);
}

std::string polygon_problem(const Polygon& polygon, double tolerance, const PointFormat& format) {
  const PointFormat& fmt = format ? format : default_format();
  std::string problem;
  if (!polygon_finite(polygon, problem)) return problem;
  Polygon clean = polygon;
  remove_duplicate_vertices(clean, tolerance);
  return clean_polygon_problem(clean, tolerance, fmt);
}

std::string multipolygon_problem(const MultiPolygon& polygons, double tolerance, const PointFormat& format) {
  const PointFormat& fmt = format ? format : default_format();
  const double tol = tolerance;
  MultiPolygon parts = polygons;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    std::string problem;
    if (!polygon_finite(parts[k], problem)) return "part " + std::to_string(k) + ": " + problem;
    remove_duplicate_vertices(parts[k], tol);
    problem = clean_polygon_problem(parts[k], tol, fmt);
    if (!problem.empty()) return "part " + std::to_string(k) + ": " + problem;
  }
  if (parts.size() < 2) return {};

  std::vector<Edge> edges;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const auto part = static_cast<std::uint32_t>(k);
    add_ring_edges(edges, parts[k].outer, part, 0);
    for (std::size_t h = 0; h < parts[k].holes.size(); ++h)
      add_ring_edges(edges, parts[k].holes[h], part, static_cast<std::uint32_t>(h + 1));
  }

  // Boundaries of two parts may meet, but not cross. Where they meet, an
  // edge is cut at the contact points and each piece is tested against the
  // other part: strictly inside means overlap, and a piece lying on the other
  // part's boundary overlaps when both parts lie on the same side of it.
  struct Touch {
    std::uint32_t other;
    double t;
  };
  std::vector<std::vector<Touch>> touches(edges.size());
  std::set<std::pair<std::size_t, std::size_t>> outer_touched;  // (part whose outer ring touched, other part)
  std::string problem;
  auto param = [](const Edge& e, Vec2 p) {
    const Vec2 d = e.b - e.a;
    return std::clamp(dot(p - e.a, d) / dot(d, d), 0.0, 1.0);
  };
  for_each_close_pair(edges, tol, [&](std::size_t i, std::size_t j) {
    const Edge& e = edges[i];
    const Edge& f = edges[j];
    if (e.part == f.part) return false;
    const Contact c = contact(e.a, e.b, f.a, f.b, tol);
    if (!c.hit) return false;
    if (c.proper) {
      problem = parts_overlap(e.part, f.part, c.at, fmt);
      return true;
    }
    auto record = [&](std::size_t k, const Edge& mine, const Edge& theirs) {
      touches[k].push_back({theirs.part, 0.0});
      for (Vec2 p : {theirs.a, theirs.b})
        if (distance_to_segment(p, mine.a, mine.b) <= tol) touches[k].push_back({theirs.part, param(mine, p)});
      if (mine.ring == 0) outer_touched.insert({mine.part, theirs.part});
    };
    record(i, e, f);
    record(j, f, e);
    return false;
  });
  if (!problem.empty()) return problem;

  const double probe_base = std::max(10.0 * tol, 1e-6);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (touches[k].empty()) continue;
    const Edge& e = edges[k];
    std::vector<Touch>& list = touches[k];
    std::sort(list.begin(), list.end(),
              [](const Touch& a, const Touch& b) { return a.other < b.other || (a.other == b.other && a.t < b.t); });
    const double len = distance(e.a, e.b);
    const Vec2 normal = Vec2{-(e.b.y - e.a.y), e.b.x - e.a.x} * (1.0 / len);
    for (std::size_t s = 0; s < list.size();) {
      const std::uint32_t other = list[s].other;
      std::vector<double> cuts{0.0, 1.0};
      for (; s < list.size() && list[s].other == other; ++s) cuts.push_back(list[s].t);
      std::sort(cuts.begin(), cuts.end());
      const Polygon& theirs = parts[other];
      const Polygon& mine = parts[e.part];
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        const double piece = (cuts[c + 1] - cuts[c]) * len;
        if (piece <= tol) continue;
        const Vec2 m = e.a + (e.b - e.a) * (0.5 * (cuts[c] + cuts[c + 1]));
        if (distance_to_boundary(theirs, m) > tol) {
          if (contains(theirs, m)) return parts_overlap(e.part, other, m, fmt);
          continue;
        }
        const double delta = std::min(probe_base, 0.25 * piece);
        for (double sign : {1.0, -1.0}) {
          const Vec2 probe = m + normal * (sign * delta);
          if (contains(mine, probe) && contains(theirs, probe)) return parts_overlap(e.part, other, m, fmt);
        }
      }
    }
  }

  // Parts whose outer rings do not meet: one vertex tells whether one lies in the other.
  std::vector<Box> boxes(parts.size());
  std::vector<std::size_t> order(parts.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    boxes[k] = bounds(parts[k]);
    order[k] = k;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return boxes[a].min.x < boxes[b].min.x || (boxes[a].min.x == boxes[b].min.x && a < b);
  });
  for (std::size_t u = 0; u < order.size(); ++u)
    for (std::size_t v = u + 1; v < order.size() && boxes[order[v]].min.x <= boxes[order[u]].max.x; ++v) {
      const std::size_t i = order[u], j = order[v];
      if (!boxes[i].overlaps(boxes[j])) continue;
      for (auto [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        if (outer_touched.count({a, b})) continue;
        const Vec2 p = parts[a].outer.front();
        if (contains(parts[b], p)) return parts_overlap(a, b, p, fmt);
      }
    }
  return {};
}

}  // namespace gf::geo
