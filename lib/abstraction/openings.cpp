// SPDX-License-Identifier: GPL-3.0-or-later
// Openings of LoD3 walls; see openings.h.
#include "abstraction/openings.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "mesh/pca.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::dot;
using mesh::norm;
using mesh::scale;
using mesh::sub;

using Key = std::tuple<long long, long long, long long>;
Key key_of(const Vec3& p) { return {std::llround(p[0] * 1e6), std::llround(p[1] * 1e6), std::llround(p[2] * 1e6)}; }

struct Frame {
  Vec3 o, e1, e2, n;
};

Frame loop_frame(const std::vector<Vec3>& pts) {
  const mesh::PointPca p = mesh::point_pca(pts);
  return {p.mean, p.axes[0], p.axes[1], p.axes[2]};
}

std::array<double, 4> box2d(const std::vector<Vec3>& pts, const Frame& f) {
  std::array<double, 4> b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : pts) {
    const Vec3 d = sub(p, f.o);
    const double x = dot(d, f.e1), y = dot(d, f.e2);
    b[0] = std::min(b[0], x), b[1] = std::min(b[1], y), b[2] = std::max(b[2], x), b[3] = std::max(b[3], y);
  }
  return b;
}

double iou(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double w = std::min(a[2], b[2]) - std::max(a[0], b[0]), h = std::min(a[3], b[3]) - std::max(a[1], b[1]);
  if (!(w > 0) || !(h > 0)) return 0;
  const double inter = w * h, area_a = (a[2] - a[0]) * (a[3] - a[1]), area_b = (b[2] - b[0]) * (b[3] - b[1]);
  return inter / (area_a + area_b - inter);
}

// Boundary loops of an element, vertices joined by position; each loop as
// indices of the element's own vertices (one representative per position),
// following the direction of the triangles' edges.
std::vector<std::vector<std::uint32_t>> boundary_loops(const mesh::Element& e) {
  std::map<Key, std::uint32_t> rep;
  std::vector<std::uint32_t> canon(e.positions.size());
  for (std::uint32_t i = 0; i < e.positions.size(); ++i)
    canon[i] = rep.try_emplace(key_of(e.positions[i]), i).first->second;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = canon[e.triangles[t + k]], b = canon[e.triangles[t + (k + 1) % 3]];
      if (a != b) ++directed[{a, b}];
    }
  // A boundary edge: used once in total over both directions.
  std::map<std::uint32_t, std::vector<std::uint32_t>> next;
  for (const auto& [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    if (count == 1 && back == directed.end()) next[edge.first].push_back(edge.second);
  }
  std::vector<std::vector<std::uint32_t>> loops;
  std::map<std::uint32_t, std::size_t> used;  // vertex -> outgoing edges taken
  for (auto& [start, outs] : next) {
    while (used[start] < outs.size()) {
      std::vector<std::uint32_t> loop{start};
      std::uint32_t v = outs[used[start]++];
      bool closed = false;
      for (std::size_t guard = 0; guard <= e.positions.size(); ++guard) {
        if (v == start) {
          closed = true;
          break;
        }
        loop.push_back(v);
        const auto it = next.find(v);
        if (it == next.end() || used[v] >= it->second.size()) break;
        v = it->second[used[v]++];
      }
      if (closed && loop.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  return loops;
}

}  // namespace

OpeningIndex::OpeningIndex(const mesh::Model& model, const FrontOf& front) {
  for (const mesh::Element& e : model.elements) {
    const auto loops = boundary_loops(e);
    if (loops.size() < 2) continue;  // an outline alone has no holes
    std::vector<Hole> found;
    std::size_t largest = 0;
    double largest_diag = -1;
    for (const auto& loop : loops) {
      std::vector<Vec3> pts;
      for (const std::uint32_t v : loop) pts.push_back(e.positions[v]);
      const Frame f = loop_frame(pts);
      const auto b = box2d(pts, f);
      Hole h;
      h.host = e.id;
      h.loop = loop;
      h.centroid = f.o;
      h.normal = front(f.o, f.n);
      h.e1 = f.e1, h.e2 = f.e2;
      h.box = b;
      h.diagonal = std::hypot(b[2] - b[0], b[3] - b[1]);
      if (h.diagonal > largest_diag) largest_diag = h.diagonal, largest = found.size();
      found.push_back(std::move(h));
    }
    // The host is a plane polygon with holes when its vertices lie on the
    // outline's plane and its area is the outline's less the holes'.
    Outline outline;
    outline.loop = found[largest].loop;
    std::vector<Vec3> outer_pts;
    for (const std::uint32_t v : outline.loop) outer_pts.push_back(e.positions[v]);
    const Frame f = loop_frame(outer_pts);
    bool on_plane = true;
    for (const Vec3& p : e.positions) on_plane = on_plane && std::abs(dot(sub(p, f.o), f.n)) <= 1e-3;
    if (on_plane) {
      auto loop_area = [&](const std::vector<std::uint32_t>& loop) {
        double a = 0;
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const Vec3 p = sub(e.positions[loop[i]], f.o), q = sub(e.positions[loop[(i + 1) % loop.size()]], f.o);
          a += dot(p, f.e1) * dot(q, f.e2) - dot(q, f.e1) * dot(p, f.e2);
        }
        return 0.5 * std::abs(a);
      };
      double expected = loop_area(outline.loop);
      for (std::size_t i = 0; i < found.size(); ++i)
        if (i != largest) expected -= loop_area(found[i].loop);
      const double actual = surface_area({e.positions, e.triangles});
      outline.polygon = expected > 0 && std::abs(actual - expected) <= 0.01 * expected;
    }
    // A hole lies inside the outline (in its plane) and runs against it; a
    // loop that does not is another panel of the same element.
    auto signed_area = [&](const std::vector<std::uint32_t>& loop) {
      double a = 0;
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Vec3 p = sub(e.positions[loop[i]], f.o), q = sub(e.positions[loop[(i + 1) % loop.size()]], f.o);
        a += dot(p, f.e1) * dot(q, f.e2) - dot(q, f.e1) * dot(p, f.e2);
      }
      return 0.5 * a;
    };
    auto inside_outline = [&](const Vec3& point) {
      const Vec3 d = sub(point, f.o);
      const double x = dot(d, f.e1), y = dot(d, f.e2);
      bool in = false;
      for (std::size_t i = 0, j = outer_pts.size() - 1; i < outer_pts.size(); j = i++) {
        const Vec3 a = sub(outer_pts[i], f.o), b = sub(outer_pts[j], f.o);
        const double ax = dot(a, f.e1), ay = dot(a, f.e2), bx = dot(b, f.e1), by = dot(b, f.e2);
        if ((ay > y) != (by > y) && x < (bx - ax) * (y - ay) / (by - ay) + ax) in = !in;
      }
      return in;
    };
    const double outer_sign = signed_area(outline.loop);
    outlines_[e.id] = std::move(outline);
    for (std::size_t i = 0; i < found.size(); ++i)
      if (i != largest && inside_outline(found[i].centroid) && signed_area(found[i].loop) * outer_sign < 0)
        holes_.push_back(std::move(found[i]));
  }
  filled_.assign(holes_.size(), false);
}

std::vector<std::size_t> OpeningIndex::holes_of(const mesh::Element& part,
                                                const std::vector<std::uint32_t>& exclude) const {
  std::vector<std::size_t> out;
  if (part.positions.empty()) return out;
  const Vec3 c = surface_centroid(part);
  for (std::size_t h = 0; h < holes_.size(); ++h) {
    const Hole& hole = holes_[h];
    if (filled_[h] || std::find(exclude.begin(), exclude.end(), hole.host) != exclude.end()) continue;
    if (norm(sub(c, hole.centroid)) > 2 * hole.diagonal + 0.3) continue;  // cheap reject
    if (std::abs(dot(sub(c, hole.centroid), hole.normal)) > std::max(0.3, 0.5 * hole.diagonal)) continue;
    if (iou(box2d(part.positions, Frame{hole.centroid, hole.e1, hole.e2, hole.normal}), hole.box) >= 0.5)
      out.push_back(h);
  }
  return out;
}

void OpeningIndex::fill(std::size_t h, mesh::Element& host) {
  Hole& hole = holes_[h];
  filled_[h] = true;
  const Outline& outline = outlines_.at(hole.host);
  std::vector<Vec3> pts;
  for (const std::uint32_t v : (outline.polygon ? outline.loop : hole.loop)) pts.push_back(host.positions.at(v));
  const Frame f = loop_frame(pts);
  auto to2 = [&](std::uint32_t v) {
    const Vec3 d = sub(host.positions.at(v), f.o);
    return Vec2{dot(d, f.e1), dot(d, f.e2)};
  };
  auto signed_area = [](const std::vector<Vec2>& loop) {
    double a = 0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      a += loop[i][0] * loop[(i + 1) % loop.size()][1] - loop[(i + 1) % loop.size()][0] * loop[i][1];
    return 0.5 * a;
  };

  if (outline.polygon) {
    // The host again: its outline and the holes still open.
    std::vector<std::uint32_t> index;  // triangulation point -> host vertex
    std::vector<Vec2> outer;
    for (const std::uint32_t v : outline.loop) outer.push_back(to2(v)), index.push_back(v);
    std::vector<std::vector<Vec2>> open;
    for (std::size_t o = 0; o < holes_.size(); ++o) {
      if (holes_[o].host != hole.host || filled_[o]) continue;
      std::vector<Vec2> loop;
      for (const std::uint32_t v : holes_[o].loop) loop.push_back(to2(v)), index.push_back(v);
      open.push_back(std::move(loop));
    }
    const std::vector<std::uint32_t> tris = triangulate_polygon(outer, open);
    // The host's side: its outline runs counter-clockwise seen from its front,
    // so the new triangles (counter-clockwise in e1, e2) face +n when the
    // outline does, and are turned otherwise.
    const bool flip = signed_area(outer) < 0;
    host.triangles.clear();
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
      const std::uint32_t a = index[tris[t]], b = index[tris[t + 1]], c = index[tris[t + 2]];
      host.triangles.insert(host.triangles.end(), flip ? std::initializer_list<std::uint32_t>{a, c, b}
                                                       : std::initializer_list<std::uint32_t>{a, b, c});
    }
    return;
  }
  std::vector<Vec2> loop;
  for (const std::uint32_t v : hole.loop) loop.push_back(to2(v));
  const std::vector<std::uint32_t> tris = triangulate_polygon(loop);
  // The loop runs along the host's edges a -> b; the fill must use b -> a:
  // the host lies left of the loop, the fill right of it. Counter-clockwise
  // fill triangles lie left of a counter-clockwise loop, so turn them then.
  const bool flip = signed_area(loop) > 0;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
    const std::uint32_t a = hole.loop[tris[t]], b = hole.loop[tris[t + 1]], c = hole.loop[tris[t + 2]];
    host.triangles.insert(host.triangles.end(), flip ? std::initializer_list<std::uint32_t>{a, c, b}
                                                     : std::initializer_list<std::uint32_t>{a, b, c});
  }
}

}  // namespace gf::abstraction
