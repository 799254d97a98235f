// SPDX-License-Identifier: GPL-3.0-or-later
// Transfer of an abstraction to like configurations (thesis 3.5.2); see transfer.h.
#include "abstraction/transfer.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/vf2_sub_graph_iso.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::dot;
using mesh::norm;
using mesh::sub;
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;

struct Rigid {
  double c = 1, s = 0;  // cos, sin of the turn about z
  Vec3 shift{0, 0, 0};
  Vec3 apply(const Vec3& p) const {
    return {c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1], p[2] + shift[2]};
  }
  Vec3 turn(const Vec3& v) const { return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]}; }
};

// Least-squares turn about z and shift taking `from` onto `to` (2D Procrustes in
// x, y; z by the mean difference).
Rigid fit_rigid(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  const double n = static_cast<double>(from.size());
  Vec3 a{0, 0, 0}, b{0, 0, 0};
  for (std::size_t i = 0; i < from.size(); ++i)
    for (int k = 0; k < 3; ++k) a[k] += from[i][k] / n, b[k] += to[i][k] / n;
  double sxx = 0, sxy = 0;  // sum of dot and cross of centred xy vectors
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double px = from[i][0] - a[0], py = from[i][1] - a[1], qx = to[i][0] - b[0], qy = to[i][1] - b[1];
    sxx += px * qx + py * qy;
    sxy += px * qy - py * qx;
  }
  Rigid r;
  const double l = std::hypot(sxx, sxy);
  if (l > 0) r.c = sxx / l, r.s = sxy / l;
  r.shift = {b[0] - (r.c * a[0] - r.s * a[1]), b[1] - (r.s * a[0] + r.c * a[1]), b[2] - a[2]};
  return r;
}

}  // namespace

std::vector<Match> like_configurations(const std::vector<mesh::Descriptor>& d,
                                       const std::vector<gestalt::ProximityEdge>& edges,
                                       const std::vector<std::uint32_t>& pattern,
                                       const std::vector<std::uint32_t>& exclude, const TransferOptions& o) {
  std::vector<Match> out;
  if (pattern.size() < 2) return out;
  const std::uint32_t n = static_cast<std::uint32_t>(d.size());
  std::vector<std::int32_t> in_pattern(n, -1);
  for (std::size_t i = 0; i < pattern.size(); ++i) in_pattern.at(pattern[i]) = static_cast<std::int32_t>(i);
  std::vector<bool> excluded(n, false);
  for (const std::uint32_t e : exclude) excluded.at(e) = true;
  for (const std::uint32_t e : pattern) excluded[e] = true;

  // The pattern graph, and the target graph of every other element.
  Graph small(pattern.size());
  std::vector<std::uint32_t> target_element;  // target vertex -> element
  std::vector<std::int32_t> target_of(n, -1);
  for (std::uint32_t e = 0; e < n; ++e)
    if (!excluded[e]) target_of[e] = static_cast<std::int32_t>(target_element.size()), target_element.push_back(e);
  Graph large(target_element.size());
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  std::vector<gestalt::ProximityEdge> inner;  // the pattern's own edges
  for (const auto& e : edges) {
    const auto key = std::minmax(e.a, e.b);
    if (e.a == e.b || e.a >= n || e.b >= n || !seen.insert(key).second) continue;
    if (in_pattern[e.a] >= 0 && in_pattern[e.b] >= 0) inner.push_back(e);
    if (target_of[e.a] >= 0 && target_of[e.b] >= 0) boost::add_edge(target_of[e.a], target_of[e.b], large);
  }
  // The pattern's minimum spanning tree (Kruskal by Hausdorff distance): a
  // part's nearest neighbours are in every copy's k-nearest graph, its k-th
  // ones not always (ties broken by sampling), so the tree is what every
  // copy is sure to have; the rigid fit checks the rest.
  std::sort(inner.begin(), inner.end(), [](const auto& x, const auto& y) {
    return x.weight < y.weight || (x.weight == y.weight && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  std::vector<std::uint32_t> root(pattern.size());
  for (std::uint32_t i = 0; i < root.size(); ++i) root[i] = i;
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  std::size_t tree_edges = 0;
  for (const auto& e : inner) {
    const auto a = find(static_cast<std::uint32_t>(in_pattern[e.a])),
               b = find(static_cast<std::uint32_t>(in_pattern[e.b]));
    if (a == b) continue;
    root[std::max(a, b)] = std::min(a, b);
    boost::add_edge(in_pattern[e.a], in_pattern[e.b], small);
    ++tree_edges;
  }
  if (tree_edges + 1 != pattern.size()) return out;  // not connected

  const auto element_small = [&](std::size_t v) { return pattern[v]; };
  const auto element_large = [&](std::size_t v) { return target_element[v]; };
  // Edges compare by what a turn about z keeps: horizontal length and |rise|.
  auto shape = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3 v = sub(d[b].centroid, d[a].centroid);
    return std::array<double, 3>{std::hypot(v[0], v[1]), std::abs(v[2]), norm(v)};
  };
  auto vertices_alike = [&](Graph::vertex_descriptor p, Graph::vertex_descriptor t) {
    return mesh::descriptor_similarity(d[element_small(p)], d[element_large(t)], o.weights) > o.t_s;
  };
  auto edges_alike = [&](Graph::edge_descriptor ep, Graph::edge_descriptor et) {
    const auto p = shape(element_small(boost::source(ep, small)), element_small(boost::target(ep, small)));
    const auto t = shape(element_large(boost::source(et, large)), element_large(boost::target(et, large)));
    const double tol = o.t_l * std::max(p[2], 1e-9);
    return std::abs(p[0] - t[0]) <= tol && std::abs(p[1] - t[1]) <= tol;
  };

  std::map<std::vector<std::uint32_t>, Match> found;  // by sorted element set
  std::size_t embeddings = 0;
  std::vector<Vec3> from(pattern.size()), to(pattern.size());
  for (std::size_t i = 0; i < pattern.size(); ++i) from[i] = d[pattern[i]].centroid;
  auto on_embedding = [&](auto map_small_to_large, auto /*map_large_to_small*/) {
    Match m;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
      m.elements.push_back(element_large(boost::get(map_small_to_large, i)));
      to[i] = d[m.elements.back()].centroid;
    }
    const Rigid r = fit_rigid(from, to);
    bool ok = true;
    for (std::size_t i = 0; ok && i < pattern.size(); ++i) {
      const double diagonal = norm(sub(d[pattern[i]].aabb_max, d[pattern[i]].aabb_min));
      ok = norm(sub(r.apply(from[i]), to[i])) <= o.fit * std::max(diagonal, 1e-9);
    }
    for (auto [it, end] = boost::edges(small); ok && it != end; ++it) {
      const std::size_t a = boost::source(*it, small), b = boost::target(*it, small);
      const Vec3 vp = r.turn(sub(from[b], from[a])), vt = sub(to[b], to[a]);
      const double c = dot(vp, vt) / std::max(norm(vp) * norm(vt), 1e-12);
      ok = std::acos(std::clamp(c, -1.0, 1.0)) <= o.t_angle;
    }
    if (ok) {
      m.turn = std::atan2(r.s, r.c);
      m.shift = r.shift;
      std::vector<std::uint32_t> key = m.elements;
      std::sort(key.begin(), key.end());
      found.try_emplace(key, std::move(m));
    }
    return ++embeddings < o.max_embeddings;
  };
  boost::vf2_subgraph_mono(small, large, on_embedding, boost::vertex_order_by_mult(small),
                           boost::edges_equivalent(edges_alike).vertices_equivalent(vertices_alike));

  // Disjoint, greedily by the smallest element id (then the sorted set).
  std::vector<bool> taken(n, false);
  for (auto& [key, m] : found) {
    if (std::any_of(key.begin(), key.end(), [&](std::uint32_t e) { return taken[e]; })) continue;
    for (const std::uint32_t e : key) taken[e] = true;
    out.push_back(std::move(m));
  }
  return out;
}

Group transferred_group(const Group& g, const std::vector<std::uint32_t>& pattern, const Match& m, std::size_t index) {
  std::map<std::uint32_t, std::uint32_t> image;
  for (std::size_t i = 0; i < pattern.size(); ++i) image[pattern[i]] = m.elements.at(i);
  Group t = g;
  t.name = g.display_name() + ".t" + std::to_string(index);
  t.transferred_from = static_cast<std::int64_t>(g.id);
  t.elements.clear();
  for (const std::uint32_t e : g.elements) t.elements.push_back(image.at(e));
  std::sort(t.elements.begin(), t.elements.end());
  for (std::uint32_t& e : t.lattice.order) e = image.at(e);
  const double c = std::cos(m.turn), s = std::sin(m.turn);
  auto turn = [&](const Vec3& v) { return Vec3{c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]}; };
  t.lattice.step_u = turn(g.lattice.step_u);
  t.lattice.step_v = turn(g.lattice.step_v);
  return t;
}

}  // namespace gf::abstraction
