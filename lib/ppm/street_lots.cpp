#include "ppm/street_lots.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "geo/offset.h"
#include "geo/validate.h"

namespace gf::ppm {

using Json = nlohmann::json;
using geo::Vec2;

namespace {

constexpr double kOnRoad = 0.05;  // m: a block edge this close to a road segment lies on it
// m: lots are written in lon/lat to 1 cm; a polygon whose edges come closer
// than this could cross once rounded, and is not made.
constexpr double kRobust = 0.05;

}  // namespace

std::optional<double> osm_number(const Json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (end != s.c_str() && std::isfinite(d)) return d;
  }
  return std::nullopt;
}

namespace {

std::string highway(const Json& props) {
  return props.contains("highway") && props["highway"].is_string() ? props["highway"].get<std::string>() : "";
}

Vec2 unit(Vec2 v) {
  const double l = geo::length(v);
  return l > 0 ? v * (1.0 / l) : Vec2{0, 0};
}
Vec2 left(Vec2 u) { return {-u.y, u.x}; }

long long cell_key(long long x, long long y) { return (x << 32) ^ (y & 0xffffffffLL); }

}  // namespace

double carriageway_half_width(const Json& props) {
  if (props.contains("width"))
    if (const auto w = osm_number(props["width"]); w && *w >= 2.0 && *w <= 60.0) return 0.5 * *w;
  if (props.contains("lanes"))
    if (const auto l = osm_number(props["lanes"]); l && *l >= 1.0 && *l <= 12.0) return 0.5 * 3.0 * std::round(*l);
  const std::string h = highway(props);
  if (h == "motorway" || h == "trunk") return h == "motorway" ? 12.0 : 9.0;
  if (h == "primary") return 7.5;
  if (h == "secondary") return 6.0;
  if (h == "tertiary") return 5.0;
  if (h == "living_street" || h == "pedestrian") return 3.0;
  if (h == "service") return 2.5;
  return 4.0;  // residential, unclassified, links
}

bool takes_street_trees(const Json& props) {
  const std::string h = highway(props);
  if (h == "motorway" || h == "motorway_link" || h == "service") return false;
  const std::string sidewalk = props.value("sidewalk", "");
  return sidewalk != "no" && sidewalk != "none";
}

StreetRoads::StreetRoads(std::vector<StreetRoad> roads) : roads_(std::move(roads)) {
  for (std::size_t r = 0; r < roads_.size(); ++r)
    for (std::size_t i = 0; i + 1 < roads_[r].line.size(); ++i)
      if (geo::distance(roads_[r].line[i], roads_[r].line[i + 1]) > 0)
        segments_.push_back({roads_[r].line[i], roads_[r].line[i + 1], static_cast<int>(r)});
  for (std::uint32_t s = 0; s < segments_.size(); ++s) {
    const Segment& g = segments_[s];
    const long long x0 = static_cast<long long>(std::floor((std::min(g.a.x, g.b.x) - kOnRoad) / cell_));
    const long long x1 = static_cast<long long>(std::floor((std::max(g.a.x, g.b.x) + kOnRoad) / cell_));
    const long long y0 = static_cast<long long>(std::floor((std::min(g.a.y, g.b.y) - kOnRoad) / cell_));
    const long long y1 = static_cast<long long>(std::floor((std::max(g.a.y, g.b.y) + kOnRoad) / cell_));
    // A segment longer than 100 cells is indexed along its length only.
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > 10000) {
      const double len = geo::distance(g.a, g.b);
      const int steps = static_cast<int>(std::ceil(len / (0.5 * cell_)));
      for (int k = 0; k <= steps; ++k) {
        const Vec2 p = g.a + (g.b - g.a) * (static_cast<double>(k) / steps);
        grid_.push_back(
            {cell_key(static_cast<long long>(std::floor(p.x / cell_)), static_cast<long long>(std::floor(p.y / cell_))),
             s});
      }
      continue;
    }
    for (long long y = y0; y <= y1; ++y)
      for (long long x = x0; x <= x1; ++x) grid_.push_back({cell_key(x, y), s});
  }
  std::sort(grid_.begin(), grid_.end());
  grid_.erase(std::unique(grid_.begin(), grid_.end()), grid_.end());
}

template <class F>
void StreetRoads::near(Vec2 p, F&& f) const {
  const long long cx = static_cast<long long>(std::floor(p.x / cell_)),
                  cy = static_cast<long long>(std::floor(p.y / cell_));
  const long long key = cell_key(cx, cy);
  auto it = std::lower_bound(grid_.begin(), grid_.end(), std::make_pair(key, std::uint32_t{0}));
  for (; it != grid_.end() && it->first == key; ++it) f(segments_[it->second]);
}

int StreetRoads::road_of(Vec2 a, Vec2 b) const {
  const Vec2 m = (a + b) * 0.5;
  const Vec2 u = unit(b - a);
  int best = -1;
  double best_d = kOnRoad;
  near(m, [&](const Segment& s) {
    const double d = geo::distance_to_segment(m, s.a, s.b);
    if (d <= best_d && std::abs(geo::cross(u, unit(s.b - s.a))) < 0.05 && (best < 0 || d < best_d || s.road < best)) {
      best = s.road;
      best_d = d;
    }
  });
  return best;
}

std::pair<int, int> StreetRoads::arms_at(Vec2 v) const {
  int streets = 0, driveways = 0;
  near(v, [&](const Segment& s) {
    int& arms = roads_[static_cast<std::size_t>(s.road)].driveway ? driveways : streets;
    if (geo::distance(s.a, v) < kOnRoad)
      ++arms;
    else if (geo::distance(s.b, v) < kOnRoad)
      ++arms;
    else if (geo::distance_to_segment(v, s.a, s.b) < kOnRoad)
      arms += 2;
  });
  return {streets, driveways};
}

namespace {

// One ring's street runs: maximal chains of edges on the same tree-taking
// road, joined at gentle bends.
struct RingVertex {
  Vec2 p;
  bool joint = false;  // the run goes on through this vertex (a gentle bend of one road)
};

// The point at distance d inside both edges meeting at v (mitre), for
// incoming direction u0 and outgoing u1 (interior on the left).
Vec2 mitre(Vec2 v, Vec2 u0, Vec2 u1, double d) {
  const Vec2 n0 = left(u0), n1 = left(u1);
  const Vec2 b = unit(n0 + n1);
  const double c = geo::dot(b, n0);  // cos of half the turn
  return v + b * (d / std::max(c, 0.2));
}

// Interior angle at v between the edges (prev -> v) and (v -> next), radians (pi = straight).
double interior_angle(Vec2 prev, Vec2 v, Vec2 next) {
  const Vec2 a = unit(prev - v), b = unit(next - v);
  double ang = std::atan2(geo::cross(b, a), geo::dot(b, a));  // from b to a, counter-clockwise
  if (ang < 0) ang += 2.0 * M_PI;
  return ang;
}

// Distance between segments ab and cd that do not cross.
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return std::min({geo::distance_to_segment(a, c, d), geo::distance_to_segment(b, c, d),
                   geo::distance_to_segment(c, a, b), geo::distance_to_segment(d, a, b)});
}

}  // namespace

bool robust_polygon(geo::Polygon& polygon, double margin) {
  geo::remove_duplicate_vertices(polygon, margin);
  if (polygon.outer.size() < 3 || !geo::polygon_problem(polygon).empty()) return false;
  struct Edge {
    Vec2 a, b;
    std::size_t ring, k, n;  // ring (0 outer), index in it, its size
  };
  std::vector<Edge> edges;
  auto add = [&](const geo::Ring& r, std::size_t id) {
    for (std::size_t k = 0; k < r.size(); ++k) edges.push_back({r[k], r[(k + 1) % r.size()], id, k, r.size()});
  };
  add(polygon.outer, 0);
  for (std::size_t h = 0; h < polygon.holes.size(); ++h) add(polygon.holes[h], h + 1);
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Edge &e = edges[i], &f = edges[j];
      if (e.ring == f.ring && (f.k == e.k + 1 || (e.k == 0 && f.k == e.n - 1))) continue;  // neighbours
      if (segment_distance(e.a, e.b, f.a, f.b) < margin) return false;
    }
  return true;
}

namespace {

// The property line of a block: past the widest verge of its roads (not
// the extract's frame).
double block_depth(const geo::Ring& ring, const StreetRoads& roads, const StreetLotOptions& o) {
  double depth = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (const int r = roads.road_of(ring[i], ring[(i + 1) % ring.size()]); r >= 0)
      depth = std::max(depth, roads.road(r).kerb + o.verge);
  return depth;
}

void ring_runs(const geo::Ring& ring, const StreetRoads& roads, const StreetLotOptions& o, double depth,
               BlockSplit& out) {
  const std::size_t m = ring.size();
  if (m < 3) return;
  std::vector<int> on(m), road(m);  // the road of edge i (ring[i] -> ring[i + 1]); road: -1 unless it takes trees
  for (std::size_t i = 0; i < m; ++i) {
    on[i] = roads.road_of(ring[i], ring[(i + 1) % m]);
    road[i] = on[i] >= 0 && roads.road(on[i]).trees ? on[i] : -1;
  }
  // At a smooth vertex (no junction of streets, a gentle turn) bands meet
  // along the bisector; through one on the same road the run goes on.
  std::vector<bool> smooth(m), joint(m);
  std::vector<double> angle(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t prev = (i + m - 1) % m;
    angle[i] = interior_angle(ring[prev], ring[i], ring[(i + 1) % m]);
    // Driveways do not stop a verge: where one meets it, its keep-off line
    // clears the verge around it.
    smooth[i] = std::abs(angle[i] - M_PI) < M_PI / 4.0 && roads.arms_at(ring[i]).first <= 2;
    joint[i] = smooth[i] && road[prev] >= 0 && road[prev] == road[i];
  }
  // Start at a vertex that is no joint (a ring that is all joints, one
  // road closing on itself, is cut at vertex 0).
  std::size_t start = 0;
  for (std::size_t i = 0; i < m; ++i)
    if (!joint[i]) {
      start = i;
      break;
    }
  auto dir = [&](std::size_t e) { return unit(ring[(e + 1) % m] - ring[e]); };  // of edge e
  std::size_t i = 0;
  while (i < m) {
    const std::size_t e0 = (start + i) % m;
    if (road[e0] < 0) {
      ++i;
      continue;
    }
    std::size_t len = 1;  // edges e0 .. e0 + len - 1, through joints
    while (i + len < m && joint[(start + i + len) % m]) ++len;
    i += len;
    const StreetRoad& r = roads.road(road[e0]);
    const double d1 = r.kerb, d2 = std::max(depth, r.kerb + o.verge);
    const std::size_t v0 = e0, v1 = (e0 + len) % m;  // the run's first and last vertex
    // An end at a smooth vertex is the bisector (and a cyclic run's seam at
    // vertex 0 too). Where the block turns into a driveway the band stops at
    // its kerb and the driveway clearance; at a junction or sharp corner the
    // junction clearance short, or more where the corner's two bands would
    // meet (a convex corner of interior angle a: d2 / tan(a / 2)).
    auto trim = [&](std::size_t v, std::size_t other_edge) {
      if (smooth[v]) return 0.0;
      if (on[other_edge] >= 0 && roads.road(on[other_edge]).driveway && roads.arms_at(ring[v]).first <= 2)
        return roads.road(on[other_edge]).kerb + o.driveway_clearance;
      double t = o.junction_clearance;
      if (angle[v] < M_PI && road[other_edge] >= 0) t = std::max(t, d2 / std::tan(0.5 * std::max(angle[v], 0.2)));
      return t;
    };
    const double t0 = trim(v0, (v0 + m - 1) % m), t1 = trim(v1, v1);
    // The run's centre line v0 .. v1, cut to [t0, along - t1] of its length.
    std::vector<double> at(len + 1, 0.0);  // arc length of each vertex
    for (std::size_t k = 0; k < len; ++k) at[k + 1] = at[k] + geo::distance(ring[(v0 + k) % m], ring[(v0 + k + 1) % m]);
    const double along = at[len];
    if (along - t0 - t1 < o.min_length) continue;
    // Offset points at d1 and d2: perpendicular at a cut, mitred at a vertex.
    std::vector<Vec2> inner, outer;  // from the run's start to its end
    auto cut = [&](double s_at) {    // the point at arc length s_at, on edge k
      std::size_t k = 0;
      while (k + 1 < len && at[k + 1] <= s_at) ++k;
      const std::size_t e = (v0 + k) % m;
      const Vec2 base = ring[e] + dir(e) * (s_at - at[k]);
      inner.push_back(base + left(dir(e)) * d1);
      outer.push_back(base + left(dir(e)) * d2);
    };
    auto vertex = [&](std::size_t v) {
      inner.push_back(mitre(ring[v], dir((v + m - 1) % m), dir(v), d1));
      outer.push_back(mitre(ring[v], dir((v + m - 1) % m), dir(v), d2));
    };
    if (t0 == 0.0)
      vertex(v0);
    else
      cut(t0);
    for (std::size_t k = 1; k < len; ++k)
      if (at[k] > t0 && at[k] < along - t1) vertex((v0 + k) % m);
    if (t1 == 0.0)
      vertex(v1);
    else
      cut(along - t1);
    geo::Polygon lot;
    lot.outer = inner;
    for (auto it = outer.rbegin(); it != outer.rend(); ++it) lot.outer.push_back(*it);
    // A run whose trimmed ends pass its bends, or whose band folds on a
    // tight curve, is dropped rather than mended.
    if (robust_polygon(lot, kRobust) && geo::signed_area(lot.outer) > 0) out.street.push_back(std::move(lot));
  }
}

}  // namespace

BlockSplit split_block(const geo::Polygon& block, const StreetRoads& roads, const StreetLotOptions& options) {
  BlockSplit out;
  out.depth = block_depth(block.outer, roads, options);
  for (const geo::Ring& h : block.holes) out.depth = std::max(out.depth, block_depth(h, roads, options));
  ring_runs(block.outer, roads, options, out.depth, out);
  for (const geo::Ring& h : block.holes) ring_runs(h, roads, options, out.depth, out);
  if (out.depth > 0.0)
    out.remnant = geo::inset(block, out.depth);
  else
    out.remnant = {block};
  out.remnant.erase(std::remove_if(out.remnant.begin(), out.remnant.end(),
                                   [](geo::Polygon& p) { return !robust_polygon(p, kRobust); }),
                    out.remnant.end());
  return out;
}

}  // namespace gf::ppm
