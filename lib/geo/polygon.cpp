#include "geo/polygon.h"

#include <algorithm>

namespace gf::geo {

void Box::extend(Vec2 p) {
  min.x = std::min(min.x, p.x);
  min.y = std::min(min.y, p.y);
  max.x = std::max(max.x, p.x);
  max.y = std::max(max.y, p.y);
}

void Box::extend(const Box& b) {
  if (b.empty()) return;
  extend(b.min);
  extend(b.max);
}

double signed_area(const Ring& ring) {
  double twice = 0.0;
  for_each_edge(ring, [&](Vec2 a, Vec2 b) { twice += cross(a, b); });
  return 0.5 * twice;
}

double area(const Polygon& polygon) {
  double a = std::abs(signed_area(polygon.outer));
  for (const Ring& h : polygon.holes) a -= std::abs(signed_area(h));
  return a;
}

double area(const MultiPolygon& polygons) {
  double a = 0.0;
  for (const Polygon& p : polygons) a += area(p);
  return a;
}

Box bounds(const Ring& ring) {
  Box b;
  for (Vec2 p : ring) b.extend(p);
  return b;
}

Box bounds(const Polygon& polygon) { return bounds(polygon.outer); }

Box bounds(const MultiPolygon& polygons) {
  Box b;
  for (const Polygon& p : polygons) b.extend(bounds(p));
  return b;
}

namespace {

// Accumulates twice the signed area and the first moments of a ring,
// relative to an origin to keep the sums well conditioned.
void ring_moments(const Ring& ring, Vec2 origin, double sign, double& a2, double& mx, double& my) {
  const double s = signed_area(ring) >= 0.0 ? sign : -sign;
  for_each_edge(ring, [&](Vec2 p, Vec2 q) {
    const Vec2 u = p - origin, v = q - origin;
    const double c = cross(u, v) * s;
    a2 += c;
    mx += (u.x + v.x) * c;
    my += (u.y + v.y) * c;
  });
}

}  // namespace

Vec2 centroid(const MultiPolygon& polygons) {
  if (polygons.empty() || polygons.front().outer.empty()) return {};
  const Vec2 origin = polygons.front().outer.front();
  double a2 = 0.0, mx = 0.0, my = 0.0;
  for (const Polygon& p : polygons) {
    ring_moments(p.outer, origin, 1.0, a2, mx, my);
    for (const Ring& h : p.holes) ring_moments(h, origin, -1.0, a2, mx, my);
  }
  if (std::abs(a2) < 1e-12) {
    Vec2 sum{};
    std::size_t n = 0;
    for (const Polygon& p : polygons)
      for (Vec2 v : p.outer) {
        sum = sum + v;
        ++n;
      }
    return sum * (1.0 / static_cast<double>(n));
  }
  return origin + Vec2{mx / (3.0 * a2), my / (3.0 * a2)};
}

Vec2 centroid(const Polygon& polygon) { return centroid(MultiPolygon{polygon}); }

bool contains(const Ring& ring, Vec2 p) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

bool contains(const Polygon& polygon, Vec2 p) {
  if (!contains(polygon.outer, p)) return false;
  for (const Ring& h : polygon.holes)
    if (contains(h, p)) return false;
  return true;
}

bool contains(const MultiPolygon& polygons, Vec2 p) {
  return std::any_of(polygons.begin(), polygons.end(), [&](const Polygon& q) { return contains(q, p); });
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + ab * t);
}

double distance_to_boundary(const Polygon& polygon, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for_each_edge(polygon, [&](Vec2 a, Vec2 b) { d = std::min(d, distance_to_segment(p, a, b)); });
  return d;
}

double distance_to_boundary(const MultiPolygon& polygons, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Polygon& q : polygons) d = std::min(d, distance_to_boundary(q, p));
  return d;
}

}  // namespace gf::geo
