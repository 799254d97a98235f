// Planar polygons in local metres: the geometry every placement and
// preview routine works on.
//
// A Ring is a closed loop of vertices without a repeated last vertex.
// A Polygon is one outer ring and any number of holes; orientation is not
// assumed anywhere (point tests use the even-odd rule, areas are absolute).
// A MultiPolygon is a list of polygons that do not overlap.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace gf::geo {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double length(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double distance_squared(Vec2 a, Vec2 b) { return dot(a - b, a - b); }
inline double distance(Vec2 a, Vec2 b) { return std::sqrt(distance_squared(a, b)); }

using Ring = std::vector<Vec2>;

struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

using MultiPolygon = std::vector<Polygon>;

struct Box {
  Vec2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  bool empty() const { return !(min.x <= max.x && min.y <= max.y); }
  double width() const { return max.x - min.x; }
  double height() const { return max.y - min.y; }
  void extend(Vec2 p);
  void extend(const Box& b);
  Box inflated(double d) const { return {{min.x - d, min.y - d}, {max.x + d, max.y + d}}; }
  bool overlaps(const Box& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y;
  }
  bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
};

// Signed shoelace area (positive when counter-clockwise), square metres.
double signed_area(const Ring& ring);
// Outer area minus hole areas.
double area(const Polygon& polygon);
double area(const MultiPolygon& polygons);

Box bounds(const Ring& ring);
Box bounds(const Polygon& polygon);
Box bounds(const MultiPolygon& polygons);

// Area-weighted centroid; for a degenerate shape, the mean of the outer vertices.
Vec2 centroid(const Polygon& polygon);
Vec2 centroid(const MultiPolygon& polygons);

// Even-odd point test; points exactly on an edge may go either way.
bool contains(const Ring& ring, Vec2 p);
bool contains(const Polygon& polygon, Vec2 p);
bool contains(const MultiPolygon& polygons, Vec2 p);

// Distance from p to the closed segment ab.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);
// Distance from p to the nearest edge of any ring (outer and holes).
double distance_to_boundary(const Polygon& polygon, Vec2 p);
double distance_to_boundary(const MultiPolygon& polygons, Vec2 p);

// Calls f(a, b) for every edge of every ring.
template <class F>
void for_each_edge(const Ring& ring, F&& f) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) f(ring[i], ring[(i + 1) % n]);
}
template <class F>
void for_each_edge(const Polygon& polygon, F&& f) {
  for_each_edge(polygon.outer, f);
  for (const Ring& h : polygon.holes) for_each_edge(h, f);
}
template <class F>
void for_each_edge(const MultiPolygon& polygons, F&& f) {
  for (const Polygon& p : polygons) for_each_edge(p, f);
}

}  // namespace gf::geo
