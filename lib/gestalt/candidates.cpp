// Candidate proximity, similarity and regularity groups (thesis 3.3).
#include "gestalt/candidates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "core/error.h"
#include "mesh/vec3.h"

namespace gf::gestalt {

namespace {

using mesh::add;
using mesh::dot;
using mesh::norm;
using mesh::scale;
using mesh::sub;

// Angle between two directions, in [0, pi]; `unsigned_` folds a and -a together.
double angle(const Vec3& a, const Vec3& b, bool unsigned_ = false) {
  const double na = norm(a), nb = norm(b);
  if (!(na > 0) || !(nb > 0)) return M_PI;
  double c = dot(a, b) / (na * nb);
  if (unsigned_) c = std::abs(c);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// angle(a, b, unsigned_) <= acos(cos_limit), without the arc cosine (a hot
// test): the cosine of the angle against the cosine of the limit.
bool within_cosine(const Vec3& a, const Vec3& b, double cos_limit, bool unsigned_ = false) {
  const double na = norm(a), nb = norm(b);
  if (!(na > 0) || !(nb > 0)) return false;
  double c = dot(a, b) / (na * nb);
  if (unsigned_) c = std::abs(c);
  return std::clamp(c, -1.0, 1.0) >= cos_limit;
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  // The smaller root survives: component ids do not depend on edge order.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::vector<std::vector<std::uint32_t>> components(UnionFind& uf, std::size_t min_size) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_root;
  for (std::uint32_t i = 0; i < uf.parent.size(); ++i) by_root[uf.find(i)].push_back(i);
  std::vector<std::vector<std::uint32_t>> out;
  for (auto& [root, members] : by_root)
    if (members.size() >= min_size) out.push_back(std::move(members));
  return out;
}

// ---- similarity (complete linkage) ---------------------------------------------

// Up to `cap` members spread evenly over a sorted list.
std::vector<std::uint32_t> spread(const std::vector<std::uint32_t>& v, std::size_t cap) {
  if (v.size() <= cap) return v;
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < cap; ++i) out.push_back(v[i * v.size() / cap]);
  return out;
}

// Seen together (candidates.h): two flat parts, both seen from one side,
// facing more than t_facing apart is the only way to fail.
constexpr double kFlat = 0.3;  // least PCA spread / middle spread of a flat part

struct CoFacing {
  const std::vector<mesh::Descriptor>& d;
  const std::vector<Vec3>& facing;
  double min_length, cos_limit;
  double plane_cos = -1;  // cos(t_plane): flat parts' planes at most that far apart (-1: any)
  // Seen from one side (false without facing vectors).
  bool one_side(std::uint32_t e) const { return !facing.empty() && norm(facing[e]) >= min_length; }
  // A flat part seen from one side.
  bool flat(std::uint32_t e) const { return d[e].sigma[2] <= kFlat * d[e].sigma[1] && one_side(e); }
  bool plate(std::uint32_t e) const { return d[e].sigma[2] <= kFlat * d[e].sigma[1]; }
  bool operator()(std::uint32_t a, std::uint32_t b) const {
    if (plate(a) && plate(b) && !within_cosine(d[a].axes[2], d[b].axes[2], plane_cos, true)) return false;
    if (!flat(a) || !flat(b)) return true;
    return within_cosine(facing[a], facing[b], cos_limit);
  }
};

std::vector<std::vector<std::uint32_t>> similarity_components(const std::vector<mesh::Descriptor>& d,
                                                              const std::vector<ProximityEdge>& edges,
                                                              const std::vector<bool>& usable,
                                                              const CandidateOptions& o, const CoFacing& co_facing) {
  const std::size_t n = d.size();
  // Two rounds: links to the nearest parts first, then to the nearest parts
  // of about the same size (which only join what the first round left apart).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links, like_links;
  for (const ProximityEdge& e : edges) links.push_back({e.a, e.b});
  if (o.similarity_k > 0) {
    std::vector<Vec3> centroids;
    std::vector<std::uint32_t> ids;
    for (std::uint32_t i = 0; i < n; ++i)
      if (usable[i]) centroids.push_back(d[i].centroid), ids.push_back(i);
    const PointGrid grid(centroids);
    for (std::size_t p = 0; p < ids.size(); ++p)
      for (std::size_t q : grid.k_nearest(centroids[p], static_cast<std::size_t>(o.similarity_k), p))
        links.push_back({std::min(ids[p], ids[q]), std::max(ids[p], ids[q])});
    // The second round (candidates.h), for flat parts only: solid parts
    // (frames, columns) have their like neighbours near already.
    std::map<int, std::vector<std::size_t>> by_band;
    for (std::size_t p = 0; p < ids.size() && o.like_k > 0; ++p) {
      if (!co_facing.flat(ids[p])) continue;
      const double size = norm(sub(d[ids[p]].aabb_max, d[ids[p]].aabb_min));
      if (size > 0) by_band[static_cast<int>(std::floor(4.0 * std::log2(size)))].push_back(p);
    }
    for (const auto& [b, members] : by_band) {
      std::vector<std::size_t> near;  // bands b - 1 .. b + 1
      for (int k = b - 1; k <= b + 1; ++k)
        if (const auto it = by_band.find(k); it != by_band.end())
          near.insert(near.end(), it->second.begin(), it->second.end());
      if (near.size() == ids.size()) continue;  // the grid of all above did it
      std::vector<Vec3> pts;
      std::map<std::size_t, std::size_t> where;  // position in `ids` -> in `near`
      for (std::size_t i = 0; i < near.size(); ++i) pts.push_back(centroids[near[i]]), where[near[i]] = i;
      const PointGrid like(pts);
      for (std::size_t p : members)
        for (std::size_t q : like.k_nearest(centroids[p], static_cast<std::size_t>(o.like_k), where.at(p)))
          like_links.push_back({std::min(ids[p], ids[near[q]]), std::max(ids[p], ids[near[q]])});
    }
  }

  struct Link {
    double s;
    std::uint32_t a, b;
  };
  // The links above t_s, most similar first.
  auto similar_links = [&](std::vector<std::pair<std::uint32_t, std::uint32_t>>& list) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    std::vector<Link> similar;
    for (const auto& [a, b] : list) {
      if (!usable[a] || !usable[b]) continue;
      const double s = mesh::descriptor_similarity(d[a], d[b], o.weights);
      if (s > o.t_s && co_facing(a, b)) similar.push_back({s, a, b});
    }
    std::sort(similar.begin(), similar.end(), [](const Link& x, const Link& y) {
      return x.s != y.s ? x.s > y.s : x.a != y.a ? x.a < y.a : x.b < y.b;
    });
    return similar;
  };
  std::vector<Link> similar = similar_links(links);
  const std::size_t first_round = similar.size();
  const std::vector<Link> like = similar_links(like_links);
  similar.insert(similar.end(), like.begin(), like.end());

  UnionFind uf(n);
  std::vector<std::vector<std::uint32_t>> members(n);
  for (std::uint32_t i = 0; i < n; ++i) members[i] = {i};
  for (std::size_t k = 0; k < similar.size(); ++k) {
    const Link& l = similar[k];
    const std::uint32_t ra = uf.find(l.a), rb = uf.find(l.b);
    if (ra == rb) continue;
    // The second round joins rows, not single parts or pairs: the halves of
    // a row that a door parts have at least three parts each.
    if (k >= first_round && (members[ra].size() < 3 || members[rb].size() < 3)) continue;
    bool all = true;
    const std::vector<std::uint32_t> sa = spread(members[ra], 64), sb = spread(members[rb], 64);
    for (std::size_t x = 0; x < sa.size() && all; ++x)
      for (std::size_t y = 0; y < sb.size() && all; ++y)
        all = mesh::descriptor_similarity(d[sa[x]], d[sb[y]], o.weights) > o.t_s && co_facing(sa[x], sb[y]);
    if (!all) continue;
    uf.unite(ra, rb);
    const std::uint32_t keep = std::min(ra, rb), gone = std::max(ra, rb);
    // Both lists are sorted: merge them in linear time.
    const auto middle = static_cast<std::ptrdiff_t>(members[keep].size());
    members[keep].insert(members[keep].end(), members[gone].begin(), members[gone].end());
    std::inplace_merge(members[keep].begin(), members[keep].begin() + middle, members[keep].end());
    members[gone].clear();
    members[gone].shrink_to_fit();
  }
  return components(uf, static_cast<std::size_t>(std::max(2, o.min_size)));
}

// ---- common region (candidates.h) -----------------------------------------------

constexpr double kFootTolerance = 0.05;  // x a part's diagonal: how near the host's foot a door stands

// Per host surface, the like-sized flat parts in its region; one list per
// size class of at least three. Parts belong to the largest host holding them.
std::vector<std::vector<std::uint32_t>> common_region_components(const mesh::Model& model,
                                                                 const std::vector<mesh::Descriptor>& d,
                                                                 const std::vector<bool>& usable,
                                                                 const CandidateOptions& o, const CoFacing& co_facing) {
  std::vector<std::vector<std::uint32_t>> out;
  if (!(o.region_host > 0) || !(o.region_size_octaves > 0)) return out;
  const std::size_t n = d.size();
  auto diagonal = [&](std::uint32_t e) { return norm(d[e].extents); };
  // Thin by their extents (a transom 10 cm deep and 46 cm high is a plate,
  // though its surface spreads too far across for co-facing's test).
  std::vector<std::uint32_t> flat;   // thin parts seen from one side, by centroid x
  std::vector<std::uint32_t> hosts;  // thin parts (a free-standing wall is seen from both sides)
  for (std::uint32_t e = 0; e < n; ++e) {
    if (!usable[e] || !(diagonal(e) > 0) || !(d[e].extents[2] <= kFlat * d[e].extents[1])) continue;
    hosts.push_back(e);
    if (co_facing.one_side(e)) flat.push_back(e);
  }
  if (flat.size() < 3) return out;
  std::sort(flat.begin(), flat.end(), [&](std::uint32_t a, std::uint32_t b) {
    return d[a].centroid[0] != d[b].centroid[0] ? d[a].centroid[0] < d[b].centroid[0] : a < b;
  });
  // Hosts, largest first: a part goes to the first host whose region holds it.
  std::sort(hosts.begin(), hosts.end(), [&](std::uint32_t a, std::uint32_t b) {
    return diagonal(a) != diagonal(b) ? diagonal(a) > diagonal(b) : a < b;
  });
  const double parallel = std::cos(o.region_angle);
  std::vector<std::int64_t> host_of(n, -1);
  std::vector<std::vector<std::uint32_t>> region(n);
  for (std::uint32_t h : hosts) {
    if (host_of[h] >= 0) continue;  // a part of a larger host's region hosts nothing
    const mesh::Descriptor& dh = d[h];
    const double largest = o.region_host * diagonal(h);
    // The host's outline in its own frame: vertex extremes along its two
    // in-plane axes (the centroid of a wall with openings is off centre).
    double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    double foot = std::numeric_limits<double>::infinity();  // the host's lowest point (z up)
    for (const Vec3& v : model.elements[h].positions) {
      foot = std::min(foot, v[2]);
      for (int k = 0; k < 2; ++k) {
        const double t = dot(sub(v, dh.centroid), dh.axes[static_cast<std::size_t>(k)]);
        lo[k] = std::min(lo[k], t), hi[k] = std::max(hi[k], t);
      }
    }
    const double reach = o.region_depth * largest;
    auto first = std::lower_bound(flat.begin(), flat.end(), dh.aabb_min[0] - reach,
                                  [&](std::uint32_t e, double x) { return d[e].centroid[0] < x; });
    for (auto it = first; it != flat.end() && d[*it].centroid[0] <= dh.aabb_max[0] + reach; ++it) {
      const std::uint32_t p = *it;
      if (p == h || host_of[p] >= 0 || diagonal(p) > largest) continue;
      if (co_facing.one_side(h) && !within_cosine(co_facing.facing[h], co_facing.facing[p], co_facing.cos_limit))
        continue;
      if (!within_cosine(d[p].axes[2], dh.axes[2], parallel, true)) continue;  // lies on it, not across
      const Vec3 r = sub(d[p].centroid, dh.centroid);
      if (std::abs(dot(r, dh.axes[2])) > o.region_depth * diagonal(p)) continue;
      const double u = dot(r, dh.axes[0]), v = dot(r, dh.axes[1]);
      if (u < lo[0] || u > hi[0] || v < lo[1] || v > hi[1]) continue;
      if (d[p].aabb_min[2] <= foot + kFootTolerance * diagonal(p)) continue;  // stands on the host's foot: a door
      host_of[p] = h;
      region[h].push_back(p);
    }
  }
  // One facade of several surfaces: hosts in one plane whose boxes touch
  // share their regions.
  std::vector<std::uint32_t> holding;
  for (std::uint32_t h : hosts)
    if (!region[h].empty()) holding.push_back(h);
  std::sort(holding.begin(), holding.end());
  std::vector<double> part_size(n, 0.0);  // per host, its largest part's diagonal
  for (std::uint32_t h : holding)
    for (std::uint32_t p : region[h]) part_size[h] = std::max(part_size[h], diagonal(p));
  UnionFind facade(n);
  for (std::size_t i = 0; i < holding.size(); ++i)
    for (std::size_t j = i + 1; j < holding.size(); ++j) {
      const mesh::Descriptor &a = d[holding[i]], &b = d[holding[j]];
      if (!within_cosine(a.axes[2], b.axes[2], parallel, true)) continue;
      const double gap = o.region_depth * std::max(part_size[holding[i]], part_size[holding[j]]);
      if (std::abs(dot(sub(b.centroid, a.centroid), a.axes[2])) > gap) continue;
      bool touch = true;
      for (std::size_t k = 0; k < 3 && touch; ++k)
        touch = a.aabb_min[k] <= b.aabb_max[k] + gap && b.aabb_min[k] <= a.aabb_max[k] + gap;
      if (touch) facade.unite(holding[i], holding[j]);
    }
  for (std::uint32_t h : holding) {
    const std::uint32_t root = facade.find(h);
    if (root == h) continue;
    region[root].insert(region[root].end(), region[h].begin(), region[h].end());
    region[h].clear();
  }
  // Size classes: sorted by diagonal, a class runs while the next part is
  // within region_size_step of the last and region_size_octaves of the first.
  const double ratio = std::exp2(o.region_size_octaves), step = std::exp2(o.region_size_step);
  for (std::uint32_t h : holding) {
    if (region[h].size() < 3) continue;
    // A region is one side of its surface: a wall seen from both sides
    // holds its front openings and its back ones apart.
    std::vector<std::uint32_t> sides[2];
    for (std::uint32_t p : region[h]) sides[dot(co_facing.facing[p], d[h].axes[2]) < 0 ? 1 : 0].push_back(p);
    for (std::vector<std::uint32_t>& parts : sides) {
      std::sort(parts.begin(), parts.end(), [&](std::uint32_t a, std::uint32_t b) {
        return diagonal(a) != diagonal(b) ? diagonal(a) < diagonal(b) : a < b;
      });
      for (std::size_t i = 0; i < parts.size();) {
        std::size_t j = i + 1;
        while (j < parts.size() && diagonal(parts[j]) <= ratio * diagonal(parts[i]) &&
               diagonal(parts[j]) <= step * diagonal(parts[j - 1]))
          ++j;
        if (j - i >= 3) {
          std::vector<std::uint32_t> c(parts.begin() + static_cast<std::ptrdiff_t>(i),
                                       parts.begin() + static_cast<std::ptrdiff_t>(j));
          std::sort(c.begin(), c.end());
          out.push_back(std::move(c));
        }
        i = j;
      }
    }
  }
  return out;
}

// ---- regularity (eqs. 3.2, 3.3) -----------------------------------------------

struct Regularity {
  const std::vector<mesh::Descriptor>& d;
  const CandidateOptions& o;
  double cos_t = std::cos(o.t_angle);

  bool same_length(const Vec3& a, const Vec3& s) const { return std::abs(norm(a) - norm(s)) <= o.t_l * norm(s); }
  bool parallel(const Vec3& a, const Vec3& s) const { return same_length(a, s) && within_cosine(a, s, cos_t, true); }
  bool step(const Vec3& a, const Vec3& s) const { return same_length(a, s) && within_cosine(a, s, cos_t); }

  // Translational regularity: the rotation between neighbours is the
  // identity. An axis is compared only where PCA fixes it (distinct spreads).
  bool same_frame(std::uint32_t p, std::uint32_t q) const {
    const mesh::Descriptor &a = d[p], &b = d[q];
    const double slack = 1.15;
    if (a.sigma[0] > slack * a.sigma[1] && b.sigma[0] > slack * b.sigma[1] &&
        angle(a.axes[0], b.axes[0], true) > o.t_angle)
      return false;
    if (a.sigma[1] > slack * a.sigma[2] && b.sigma[1] > slack * b.sigma[2] &&
        angle(a.axes[2], b.axes[2], true) > o.t_angle)
      return false;
    return true;
  }

  // The most common offset (up to sign) among `offs`, skipping those within
  // 30 degrees of `not_along` (if non-zero); returns the mean of its
  // supporters, and their number in `support`.
  Vec3 mode(const std::vector<Vec3>& offs, const Vec3& not_along, std::size_t& support) const {
    const bool exclude = norm(not_along) > 0;
    std::vector<std::size_t> pool;
    for (std::size_t i = 0; i < offs.size(); ++i)
      if (!exclude || !within_cosine(offs[i], not_along, 0.8660254037844387, true)) pool.push_back(i);  // 30 degrees
    // Up to 500 candidates, each counted on up to 2,000 offsets spread over
    // the pool (exact for groups of up to about 330 elements; large groups
    // of many facades would otherwise cost candidates x offsets per lattice
    // found). The winner's mean is then taken over the whole pool.
    auto spread_of = [&](std::size_t cap) {
      std::vector<std::size_t> out;
      const std::size_t m = std::min(cap, pool.size());
      for (std::size_t k = 0; k < m; ++k) out.push_back(pool[k * pool.size() / m]);
      return out;
    };
    const std::vector<std::size_t> candidates = spread_of(500), probe = spread_of(2000);
    // parallel(offs[i], offs[c]) with the lengths computed once (the same
    // arithmetic, so the same answers): up to 10^6 tests per lattice.
    std::vector<double> len(offs.size());
    for (std::size_t i = 0; i < offs.size(); ++i) len[i] = norm(offs[i]);
    auto parallel_to = [&](std::size_t i, std::size_t c) {
      const double na = len[i], ns = len[c];
      if (!(std::abs(na - ns) <= o.t_l * ns) || !(na > 0) || !(ns > 0)) return false;
      return std::clamp(std::abs(dot(offs[i], offs[c]) / (na * ns)), -1.0, 1.0) >= cos_t;
    };
    support = 0;
    std::size_t winner = 0, most = 0;
    for (std::size_t c : candidates) {
      std::size_t count = 0;
      for (std::size_t i : probe) count += parallel_to(i, c);
      if (count > most) most = count, winner = c;
    }
    if (most == 0) return {0, 0, 0};
    const Vec3& s = offs[winner];
    Vec3 sum{0, 0, 0};
    for (std::size_t i : pool)
      if (parallel(offs[i], s)) ++support, sum = add(sum, dot(offs[i], s) >= 0 ? offs[i] : scale(offs[i], -1));
    return scale(sum, 1.0 / static_cast<double>(support));
  }

  struct Member {
    std::uint32_t id;
    int i, j;
    Vec3 c;
  };

  // Least-squares fit c = o + i u + j v over the members (v kept zero for a path).
  static bool fit(const std::vector<Member>& m, bool two_d, Vec3& origin, Vec3& u, Vec3& v) {
    const int dim = two_d ? 3 : 2;
    double a[3][3] = {}, rhs[3][3] = {};
    for (const Member& x : m) {
      const double row[3] = {1.0, static_cast<double>(x.i), static_cast<double>(x.j)};
      for (int r = 0; r < dim; ++r) {
        for (int s = 0; s < dim; ++s) a[r][s] += row[r] * row[s];
        for (int k = 0; k < 3; ++k) rhs[r][k] += row[r] * x.c[k];
      }
    }
    // Gaussian elimination with partial pivoting on the small normal system.
    for (int col = 0; col < dim; ++col) {
      int piv = col;
      for (int r = col + 1; r < dim; ++r)
        if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
      if (std::abs(a[piv][col]) < 1e-9) return false;
      std::swap(a[piv], a[col]);
      std::swap(rhs[piv], rhs[col]);
      for (int r = 0; r < dim; ++r) {
        if (r == col) continue;
        const double f = a[r][col] / a[col][col];
        for (int s = 0; s < dim; ++s) a[r][s] -= f * a[col][s];
        for (int k = 0; k < 3; ++k) rhs[r][k] -= f * rhs[col][k];
      }
    }
    for (int k = 0; k < 3; ++k) {
      origin[k] = rhs[0][k] / a[0][0];
      u[k] = rhs[1][k] / a[1][1];
      v[k] = two_d ? rhs[2][k] / a[2][2] : 0;
    }
    return true;
  }

  void run(const std::vector<std::uint32_t>& group, std::vector<CandidateGroup>& out) const {
    const std::size_t min_regular = static_cast<std::size_t>(std::max(3, o.min_size));
    std::vector<std::uint32_t> remaining = group;
    while (remaining.size() >= min_regular) {
      std::vector<Vec3> c;
      for (std::uint32_t id : remaining) c.push_back(d[id].centroid);
      const PointGrid grid(c);
      std::vector<Vec3> offs;
      for (std::size_t p = 0; p < c.size(); ++p)
        for (std::size_t q : grid.k_nearest(c[p], 6, p)) offs.push_back(sub(c[q], c[p]));
      std::size_t support_u = 0, support_v = 0;
      const Vec3 u = mode(offs, {0, 0, 0}, support_u);
      if (support_u < 2 || !(norm(u) > 0)) break;
      Vec3 v = mode(offs, u, support_v);
      const bool has_v = support_v >= 2 && norm(v) > 0;
      if (!has_v) v = {0, 0, 0};

      // Components of the lattice relation, grown from the lowest free id.
      std::vector<int> comp(c.size(), -1);
      std::vector<std::vector<Member>> comps;
      for (std::size_t seed = 0; seed < c.size(); ++seed) {
        if (comp[seed] >= 0) continue;
        const int id = static_cast<int>(comps.size());
        std::map<std::pair<int, int>, std::size_t> cells{{{0, 0}, seed}};
        std::vector<std::size_t> queue{seed};
        std::vector<Member> members{{remaining[seed], 0, 0, c[seed]}};
        comp[seed] = id;
        for (std::size_t head = 0; head < queue.size(); ++head) {
          const std::size_t p = queue[head];
          const Member mp = members[head];
          const std::pair<Vec3, std::pair<int, int>> steps[4] = {
              {u, {1, 0}}, {scale(u, -1), {-1, 0}}, {v, {0, 1}}, {scale(v, -1), {0, -1}}};
          for (int s = 0; s < (has_v ? 4 : 2); ++s) {
            std::size_t q = 0;
            grid.nearest(add(c[p], steps[s].first), 0, &q);
            const std::pair<int, int> cell{mp.i + steps[s].second.first, mp.j + steps[s].second.second};
            if (q == p || comp[q] >= 0 || cells.count(cell) || !step(sub(c[q], c[p]), steps[s].first) ||
                !same_frame(remaining[p], remaining[q]))
              continue;
            comp[q] = id;
            cells[cell] = q;
            queue.push_back(q);
            members.push_back({remaining[q], cell.first, cell.second, c[q]});
          }
        }
        comps.push_back(std::move(members));
      }
      std::size_t best = 0;
      for (std::size_t k = 1; k < comps.size(); ++k)
        if (comps[k].size() > comps[best].size()) best = k;  // ties: the one with the lower first id
      std::vector<Member> m = std::move(comps[best]);
      if (m.size() < min_regular) break;
      emit(m, has_v, remaining, out);
      std::vector<std::uint32_t> taken;
      for (const Member& x : m) taken.push_back(x.id);
      std::sort(taken.begin(), taken.end());
      std::vector<std::uint32_t> rest;
      std::set_difference(remaining.begin(), remaining.end(), taken.begin(), taken.end(), std::back_inserter(rest));
      remaining = std::move(rest);
    }
  }

  // Refits the lattice, takes in free lattice points, normalises the
  // orientation and appends the group if eq. 3.2 holds. `m` receives the
  // final members (so the caller removes them all).
  void emit(std::vector<Member>& m, bool has_v, const std::vector<std::uint32_t>& remaining,
            std::vector<CandidateGroup>& out) const {
    bool two_d = false;
    if (has_v)
      for (const Member& x : m) two_d = two_d || x.j != m[0].j;
    Vec3 origin{}, u{}, v{};
    if (!fit(m, two_d, origin, u, v)) return;
    auto range = [&](int& imin, int& imax, int& jmin, int& jmax) {
      imin = jmin = 1 << 30, imax = jmax = -(1 << 30);
      for (const Member& x : m)
        imin = std::min(imin, x.i), imax = std::max(imax, x.i), jmin = std::min(jmin, x.j), jmax = std::max(jmax, x.j);
    };
    int imin, imax, jmin, jmax;
    range(imin, imax, jmin, jmax);

    // Free lattice points inside the grid: elements the path search could not
    // reach across a hole.
    std::map<std::pair<int, int>, bool> used;
    std::vector<std::uint32_t> in;
    for (const Member& x : m) used[{x.i, x.j}] = true, in.push_back(x.id);
    std::sort(in.begin(), in.end());
    const double uu = dot(u, u), uv = dot(u, v), vv = dot(v, v), det = uu * vv - uv * uv;
    const double tol = o.t_l * (two_d ? std::min(norm(u), norm(v)) : norm(u));
    // Then, round by round, members up to max_gap missing cells beyond the
    // grid (the range grows with each round, so a row broken twice joins).
    for (int reach = 0; !two_d || std::abs(det) > 0;) {
      int added = 0;
      for (std::uint32_t id : remaining) {
        if (std::binary_search(in.begin(), in.end(), id) || !same_frame(id, m[0].id)) continue;
        const Vec3 r = sub(d[id].centroid, origin);
        double a = dot(r, u) / uu, b = 0;
        if (two_d) {
          a = (vv * dot(r, u) - uv * dot(r, v)) / det;
          b = (uu * dot(r, v) - uv * dot(r, u)) / det;
        }
        const int i = static_cast<int>(std::lround(a)), j = two_d ? static_cast<int>(std::lround(b)) : m[0].j;
        if (i < imin - reach || i > imax + reach || j < jmin - reach || j > jmax + reach || used.count({i, j}))
          continue;
        if (norm(sub(r, add(scale(u, i), scale(v, j)))) > tol) continue;
        used[{i, j}] = true;
        m.push_back({id, i, j, d[id].centroid});
        in.insert(std::lower_bound(in.begin(), in.end(), id), id);
        ++added;
      }
      range(imin, imax, jmin, jmax);
      if (reach == 0 && o.max_gap > 0)
        reach = o.max_gap + 1;
      else if (added == 0 || reach == 0)
        break;
    }

    // Orientation: u the more horizontal basis vector, v pointing up.
    if (two_d && std::abs(u[2]) / norm(u) > std::abs(v[2]) / norm(v)) {
      std::swap(u, v);
      for (Member& x : m) std::swap(x.i, x.j);
    }
    auto dominant_positive = [](const Vec3& w) {
      int k = 0;
      for (int a = 1; a < 3; ++a)
        if (std::abs(w[a]) > std::abs(w[k]) + 1e-12) k = a;
      return w[k] >= 0;
    };
    if (!dominant_positive(u)) {
      u = scale(u, -1);
      for (Member& x : m) x.i = -x.i;
    }
    if (two_d && (std::abs(v[2]) > 1e-9 * norm(v) ? v[2] < 0 : !dominant_positive(v))) {
      v = scale(v, -1);
      for (Member& x : m) x.j = -x.j;
    }
    range(imin, imax, jmin, jmax);

    // eq. 3.2 on the neighbour edges of each family.
    std::map<std::pair<int, int>, Vec3> at;
    for (const Member& x : m) at[{x.i, x.j}] = x.c;
    auto regular = [&](int di, int dj, double& mean) {
      std::vector<double> len;
      for (const auto& [cell, p] : at) {
        auto q = at.find({cell.first + di, cell.second + dj});
        if (q != at.end()) len.push_back(norm(sub(q->second, p)));
      }
      if (len.empty()) return false;
      mean = std::accumulate(len.begin(), len.end(), 0.0) / static_cast<double>(len.size());
      double dev = 0;
      for (double l : len) dev += std::abs(l - mean);
      return dev / static_cast<double>(len.size()) < o.t_l * mean;
    };
    double spacing = 0, spacing_v = 0;
    if (!regular(1, 0, spacing) || (two_d && !regular(0, 1, spacing_v))) return;

    CandidateGroup g;
    g.type = GroupType::regularity;
    std::sort(m.begin(), m.end(), [](const Member& a, const Member& b) { return a.j != b.j ? a.j < b.j : a.i < b.i; });
    for (const Member& x : m) g.order.push_back(x.id), g.elements.push_back(x.id);
    std::sort(g.elements.begin(), g.elements.end());
    g.spacing = spacing;
    g.step_u = u;
    g.step_v = two_d ? v : Vec3{0, 0, 0};
    const bool upright_path = !two_d && std::abs(u[2]) > 0.7 * norm(u);
    if (two_d) {
      g.rows = jmax - jmin + 1, g.columns = imax - imin + 1;
    } else if (upright_path) {
      g.rows = imax - imin + 1, g.columns = 1;
    } else {
      g.rows = 1, g.columns = imax - imin + 1;
    }
    for (const Member& x : m)  // in `order` order, as sorted above
      g.cells.push_back(two_d          ? std::array<int, 2>{x.j - jmin, x.i - imin}
                        : upright_path ? std::array<int, 2>{x.i - imin, 0}
                                       : std::array<int, 2>{0, x.i - imin});
    out.push_back(std::move(g));
  }
};

}  // namespace

CandidateGroup restrict_group(const CandidateGroup& c, const std::vector<std::uint32_t>& elements) {
  CandidateGroup g = c;
  g.elements = elements;
  g.order.clear();
  g.cells.clear();
  for (std::size_t k = 0; k < c.order.size(); ++k)
    if (std::binary_search(elements.begin(), elements.end(), c.order[k])) {
      g.order.push_back(c.order[k]);
      if (k < c.cells.size()) g.cells.push_back(c.cells[k]);
    }
  return g;
}

const char* group_type_name(GroupType t) {
  switch (t) {
    case GroupType::proximity:
      return "proximity";
    case GroupType::similarity:
      return "similarity";
    case GroupType::regularity:
      return "regularity";
  }
  return "?";
}

double proximity_threshold(const std::vector<mesh::Descriptor>& descriptors, const CandidateOptions& options) {
  if (options.t_p > 0) return options.t_p;
  if (descriptors.empty()) return 0;
  Vec3 lo = descriptors[0].aabb_min, hi = descriptors[0].aabb_max;
  for (const mesh::Descriptor& d : descriptors)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], d.aabb_min[k]), hi[k] = std::max(hi[k], d.aabb_max[k]);
  std::vector<double> sizes;
  for (const mesh::Descriptor& d : descriptors) sizes.push_back(norm(sub(d.aabb_max, d.aabb_min)));
  std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
  const double median = sizes[sizes.size() / 2];
  const double t_p = options.t_p_relative * norm(sub(hi, lo));
  return median > 0 ? std::min(t_p, options.t_p_element * median) : t_p;
}

std::vector<CandidateGroup> candidate_groups(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                                             const std::vector<ProximityEdge>& edges, const CandidateOptions& options,
                                             const std::vector<Vec3>& facing) {
  const std::size_t n = model.elements.size();
  if (descriptors.size() != n)
    throw InputError("candidate_groups",
                     std::to_string(descriptors.size()) + " descriptors for " + std::to_string(n) + " elements");
  for (const ProximityEdge& e : edges)
    if (e.a >= n || e.b >= n)
      throw InputError("candidate_groups", "edge " + std::to_string(e.a) + "-" + std::to_string(e.b) +
                                               " names an element that does not exist");
  std::vector<CandidateGroup> out;
  const std::size_t min_size = static_cast<std::size_t>(std::max(2, options.min_size));

  // Proximity groups: components of G below t_p.
  const double t_p = proximity_threshold(descriptors, options);
  UnionFind near(n);
  for (const ProximityEdge& e : edges)
    if (e.weight < t_p) near.unite(e.a, e.b);
  auto group = [](GroupType t, std::vector<std::uint32_t> members) {
    CandidateGroup g;
    g.type = t;
    g.elements = std::move(members);
    return g;
  };
  for (auto& members : components(near, min_size)) out.push_back(group(GroupType::proximity, std::move(members)));

  // Similarity groups, and regularity inside each.
  std::vector<bool> usable(n);
  for (std::size_t i = 0; i < n; ++i) usable[i] = !model.elements[i].positions.empty();
  if (!facing.empty() && facing.size() != n)
    throw InputError("candidate_groups",
                     std::to_string(facing.size()) + " facings for " + std::to_string(n) + " elements");
  const CoFacing co_facing{descriptors, facing, options.facing_min, std::cos(options.t_facing),
                           options.t_plane >= M_PI ? -1.0 : std::cos(options.t_plane)};
  const auto similar = similarity_components(descriptors, edges, usable, options, co_facing);
  const Regularity regularity{descriptors, options};
  // Regular paths run along G (eq. 3.2-3.3), so the lattice search runs on
  // each part of a similarity group that G connects: identical windows of
  // separate facades are searched facade by facade, not all together.
  std::vector<std::vector<std::uint32_t>> adjacent(n);
  for (const ProximityEdge& e : edges) adjacent[e.a].push_back(e.b), adjacent[e.b].push_back(e.a);
  std::vector<std::int32_t> mark(n, -1);
  for (std::size_t s = 0; s < similar.size(); ++s) {
    const auto& members = similar[s];
    out.push_back(group(GroupType::similarity, members));
    for (std::uint32_t m : members) mark[m] = static_cast<std::int32_t>(s);
    std::vector<std::uint32_t> stack;
    for (std::size_t k = 0; k < members.size(); ++k) {
      if (mark[members[k]] != static_cast<std::int32_t>(s)) continue;  // already in a part
      std::vector<std::uint32_t> part;
      stack.assign(1, members[k]);
      mark[members[k]] = -2;
      while (!stack.empty()) {
        const std::uint32_t p = stack.back();
        stack.pop_back();
        part.push_back(p);
        for (std::uint32_t q : adjacent[p])
          if (mark[q] == static_cast<std::int32_t>(s)) mark[q] = -2, stack.push_back(q);
      }
      std::sort(part.begin(), part.end());
      regularity.run(part, out);
    }
  }

  // Common regions: like-sized parts of one facade that are not a
  // similarity group already.
  for (auto& members : common_region_components(model, descriptors, usable, options, co_facing))
    if (std::find(similar.begin(), similar.end(), members) == similar.end()) {
      out.push_back(group(GroupType::similarity, std::move(members)));
      out.back().common_region = true;
    }

  std::sort(out.begin(), out.end(), [](const CandidateGroup& a, const CandidateGroup& b) {
    if (a.type != b.type) return a.type < b.type;
    if (a.elements.front() != b.elements.front()) return a.elements.front() < b.elements.front();
    if (a.elements.size() != b.elements.size()) return a.elements.size() > b.elements.size();
    return a.elements < b.elements;
  });
  return out;
}

}  // namespace gf::gestalt
