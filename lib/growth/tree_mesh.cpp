#include "growth/tree_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/rng.h"

namespace gf::growth {

namespace {

constexpr double kTwoPi = 6.283185307179586;

void push3(std::vector<float>& v, Vec3 p) {
  v.push_back(static_cast<float>(p.x));
  v.push_back(static_cast<float>(p.y));
  v.push_back(static_cast<float>(p.z));
}

// A unit vector perpendicular to t.
Vec3 any_perpendicular(Vec3 t) {
  const Vec3 a = std::abs(t.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  return normalized(cross(a, t));
}

// `u` made perpendicular to `t` (parallel transport of a ring frame).
Vec3 transport(Vec3 u, Vec3 t) {
  const Vec3 w = u - t * dot(u, t);
  return length(w) > 1e-6 ? normalized(w) : any_perpendicular(t);
}

struct Ring {
  std::uint32_t first = 0;  // first vertex
  int sides = 0;
  Vec3 u;  // frame vector of angle 0
};

class BarkBuilder {
 public:
  BarkBuilder(const Skeleton& s, Mesh& mesh, double edge, int min_sides, int max_sides)
      : s_(s), mesh_(mesh), edge_(edge), min_sides_(min_sides), max_sides_(std::max(min_sides, max_sides)) {}

  int sides_for(double radius) const {
    const int n = static_cast<int>(std::ceil(kTwoPi * radius / edge_));
    return std::clamp(n, min_sides_, max_sides_);
  }

  // sides + 1 vertices (the seam is doubled so that uv wraps).
  Ring add_ring(Vec3 centre, Vec3 tangent, Vec3 u_hint, double radius, int sides, double v) {
    Ring r;
    r.first = static_cast<std::uint32_t>(mesh_.vertex_count());
    r.sides = sides;
    r.u = transport(u_hint, tangent);
    const Vec3 w = cross(tangent, r.u);
    for (int k = 0; k <= sides; ++k) {
      const double a = kTwoPi * k / sides;
      const Vec3 n = normalized(r.u * std::cos(a) + w * std::sin(a));
      push3(mesh_.positions, centre + n * radius);
      push3(mesh_.normals, n);
      mesh_.uv.push_back(static_cast<float>(static_cast<double>(k) / sides));
      mesh_.uv.push_back(static_cast<float>(v));
    }
    return r;
  }

  void connect(const Ring& a, const Ring& b) {
    for (int k = 0; k < a.sides; ++k) {
      const std::uint32_t a0 = a.first + k, a1 = a0 + 1, b0 = b.first + k, b1 = b0 + 1;
      mesh_.indices.insert(mesh_.indices.end(), {a0, a1, b1, a0, b1, b0});
    }
  }

  // Segments parent -> node for every node with radius >= min_radius.
  void build(double min_radius) {
    const std::size_t n = s_.size();
    std::vector<int> children(n, 0), only_child(n, -1);
    for (std::size_t i = 1; i < n; ++i) {
      const auto p = static_cast<std::size_t>(s_.parent[i]);
      if (s_.radius[i] < min_radius) continue;
      ++children[p];
      only_child[p] = static_cast<int>(i);
    }
    std::vector<Ring> ring(n);          // the end ring at a node, if any
    std::vector<double> along(n, 0.0);  // length from the chain's start (uv v)
    std::vector<Vec3> frame_u(n, Vec3{1, 0, 0});
    auto rel = [&](std::size_t i) { return s_.position[i] - s_.base; };
    for (std::size_t i = 1; i < n; ++i) {
      if (s_.radius[i] < min_radius) continue;
      const auto p = static_cast<std::size_t>(s_.parent[i]);
      const Vec3 d = rel(i) - rel(p);
      const double len = length(d);
      if (len < 1e-6) continue;
      const Vec3 t = d * (1.0 / len);
      const int sides = sides_for(s_.radius[i]);
      Ring start;
      double v0 = 0.0;
      if (children[p] == 1 && ring[p].sides == sides) {
        start = ring[p];  // continue the chain
        v0 = along[p];
      } else {
        // A branch (or a change of side count) starts a ring of its own:
        // the parent's radius where the chain continues, its own otherwise.
        const double r0 = children[p] == 1 ? s_.radius[p] : s_.radius[i];
        const Vec3 hint = ring[p].sides ? frame_u[p] : any_perpendicular(t);
        start = add_ring(rel(p), t, hint, r0, sides, 0.0);
      }
      // The end ring bends half-way towards an only child, so chains stay round.
      Vec3 t_end = t;
      if (children[i] == 1) {
        const Vec3 dc = rel(static_cast<std::size_t>(only_child[i])) - rel(i);
        if (length(dc) > 1e-6) t_end = normalized(t + normalized(dc));
      }
      along[i] = v0 + len;
      const Ring end = add_ring(rel(i), t_end, start.u, s_.radius[i], sides, along[i]);
      connect(start, end);
      ring[i] = end;
      frame_u[i] = end.u;
    }
  }

 private:
  const Skeleton& s_;
  Mesh& mesh_;
  double edge_;
  int min_sides_, max_sides_;
};

// A quad of side `size` centred at `c`, spanned by unit vectors a and b.
void add_quad(Mesh& m, Vec3 c, Vec3 a, Vec3 b, double size) {
  const auto first = static_cast<std::uint32_t>(m.vertex_count());
  const Vec3 n = normalized(cross(a, b));
  const double h = 0.5 * size;
  const std::array<std::array<double, 2>, 4> corners{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  for (const auto& k : corners) {
    push3(m.positions, c + a * (k[0] * h) + b * (k[1] * h));
    push3(m.normals, n);
    m.uv.push_back(static_cast<float>(0.5 * (k[0] + 1)));
    m.uv.push_back(static_cast<float>(0.5 * (k[1] + 1)));
  }
  m.indices.insert(m.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
}

// A random unit vector from the engine's bits (uniform on the sphere).
Vec3 random_direction(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double a = rng.uniform(0.0, kTwoPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(a), r * std::sin(a), z};
}

void grow_bounds(Vec3& lo, Vec3& hi, const Mesh& m) {
  for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
    lo = {std::min(lo.x, double(m.positions[i])), std::min(lo.y, double(m.positions[i + 1])),
          std::min(lo.z, double(m.positions[i + 2]))};
    hi = {std::max(hi.x, double(m.positions[i])), std::max(hi.y, double(m.positions[i + 1])),
          std::max(hi.z, double(m.positions[i + 2]))};
  }
}

}  // namespace

void check_skeleton(const Skeleton& s) {
  const std::size_t n = s.size();
  const std::string where = "skeleton '" + s.plant_id + "'";
  if (s.parent.size() != n || s.radius.size() != n || s.leaf.size() != n)
    throw InputError(where, "per-node arrays differ in length");
  if (n > 0 && s.parent[0] != -1) throw InputError(where, "node 0 must have parent -1");
  for (std::size_t i = 1; i < n; ++i)
    if (s.parent[i] < 0 || static_cast<std::size_t>(s.parent[i]) >= i)
      throw InputError(where, "node " + std::to_string(i) + " has a parent that is not a lower index");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(s.radius[i]) || s.radius[i] < 0 || !std::isfinite(s.position[i].x) ||
        !std::isfinite(s.position[i].y) || !std::isfinite(s.position[i].z))
      throw InputError(where, "node " + std::to_string(i) + " has a non-finite position or a negative radius");
}

TreeMeshes mesh_tree(const Skeleton& s, const MeshOptions& o) {
  check_skeleton(s);
  TreeMeshes out;
  BarkBuilder(s, out.bark, o.bark_edge, o.min_sides, o.max_sides).build(0.0);
  BarkBuilder(s, out.reduced_bark, o.bark_edge, std::min(o.min_sides, o.reduced_max_sides), o.reduced_max_sides)
      .build(o.reduced_min_radius);

  // Full leaves: quads per leaf node, each from the node's own stream.
  std::map<std::tuple<long, long, long>, std::pair<Vec3, int>> clusters;  // sorted: deterministic order
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.leaf[i]) continue;
    const Vec3 c = s.position[i] - s.base;
    Rng rng(derive_seed(o.seed, static_cast<std::uint64_t>(i)));
    for (int q = 0; q < o.leaves_per_node; ++q) {
      const Vec3 offset = random_direction(rng) * (0.3 * o.leaf_size);
      const Vec3 normal = random_direction(rng);
      const Vec3 a = any_perpendicular(normal);
      add_quad(out.leaves, c + offset, a, cross(normal, a), o.leaf_size);
    }
    const auto key =
        std::make_tuple(std::lround(std::floor(c.x / o.cluster_size)), std::lround(std::floor(c.y / o.cluster_size)),
                        std::lround(std::floor(c.z / o.cluster_size)));
    auto& cl = clusters[key];
    cl.first = cl.first + c;
    ++cl.second;
  }
  // Clusters: crossed vertical quads at the mean of their leaf nodes.
  for (const auto& [key, cl] : clusters) {
    const Vec3 c = cl.first * (1.0 / cl.second);
    const double size = o.cluster_size * std::min(1.5, 0.6 + 0.15 * cl.second);
    add_quad(out.reduced_leaves, c, {1, 0, 0}, {0, 0, 1}, size);
    add_quad(out.reduced_leaves, c, {0, 1, 0}, {0, 0, 1}, size);
    push3(out.points.positions, c);
    push3(out.points.normals, {0, 0, 1});
  }

  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 p = s.position[i] - s.base;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  grow_bounds(lo, hi, out.leaves);
  out.crown_min = lo;
  out.crown_max = hi;
  return out;
}

namespace {

// Ear clipping of a simple counter-clockwise ring (O(n^2)); falls back to a
// fan when no ear is found (a self-touching ring).
std::vector<std::uint32_t> triangulate(const geo::Ring& ring) {
  std::vector<std::uint32_t> idx(ring.size()), out;
  for (std::size_t i = 0; i < ring.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
  auto inside = [](geo::Vec2 p, geo::Vec2 a, geo::Vec2 b, geo::Vec2 c) {
    return geo::cross(b - a, p - a) >= 0 && geo::cross(c - b, p - b) >= 0 && geo::cross(a - c, p - c) >= 0;
  };
  while (idx.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < idx.size() && !clipped; ++k) {
      const std::uint32_t i0 = idx[(k + idx.size() - 1) % idx.size()], i1 = idx[k], i2 = idx[(k + 1) % idx.size()];
      const geo::Vec2 a = ring[i0], b = ring[i1], c = ring[i2];
      if (geo::cross(b - a, c - b) <= 0) continue;  // reflex or flat
      bool empty = true;
      for (std::uint32_t j : idx)
        if (j != i0 && j != i1 && j != i2 && inside(ring[j], a, b, c)) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.insert(out.end(), {i0, i1, i2});
      idx.erase(idx.begin() + static_cast<long>(k));
      clipped = true;
    }
    if (!clipped) {
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) out.insert(out.end(), {idx[0], idx[k], idx[k + 1]});
      return out;
    }
  }
  out.insert(out.end(), idx.begin(), idx.end());
  return out;
}

}  // namespace

void extrude_footprint(Mesh& m, const geo::Polygon& footprint, double height, geo::Vec2 origin) {
  if (!(height > 0.0) || footprint.outer.size() < 3) return;
  auto walls = [&](const geo::Ring& ring, bool hole) {
    const double sign = (geo::signed_area(ring) > 0) != hole ? 1.0 : -1.0;  // outward = right of a CCW outer ring
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const geo::Vec2 a = ring[i] - origin, b = ring[(i + 1) % ring.size()] - origin;
      const geo::Vec2 d = b - a;
      const double len = geo::length(d);
      if (len < 1e-9) continue;
      const Vec3 n{sign * d.y / len, -sign * d.x / len, 0.0};
      const auto first = static_cast<std::uint32_t>(m.vertex_count());
      for (const Vec3 p : {Vec3{a.x, a.y, 0}, Vec3{b.x, b.y, 0}, Vec3{b.x, b.y, height}, Vec3{a.x, a.y, height}}) {
        push3(m.positions, p);
        push3(m.normals, n);
        m.uv.push_back(static_cast<float>(p.z > 0 ? 1 : 0));
        m.uv.push_back(0.0f);
      }
      if (sign > 0)
        m.indices.insert(m.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
      else
        m.indices.insert(m.indices.end(), {first, first + 2, first + 1, first, first + 3, first + 2});
    }
  };
  walls(footprint.outer, false);
  for (const geo::Ring& h : footprint.holes)
    if (h.size() >= 3) walls(h, true);
  geo::Ring roof = footprint.outer;
  if (geo::signed_area(roof) < 0) std::reverse(roof.begin(), roof.end());
  const auto first = static_cast<std::uint32_t>(m.vertex_count());
  for (const geo::Vec2 p : roof) {
    push3(m.positions, {p.x - origin.x, p.y - origin.y, height});
    push3(m.normals, {0, 0, 1});
    m.uv.push_back(0.0f);
    m.uv.push_back(1.0f);
  }
  for (std::uint32_t i : triangulate(roof)) m.indices.push_back(first + i);
}

Mesh unit_billboard() {
  Mesh m;
  add_quad(m, {0, 0, 0.5}, {1, 0, 0}, {0, 0, 1}, 1.0);
  add_quad(m, {0, 0, 0.5}, {0, 1, 0}, {0, 0, 1}, 1.0);
  return m;
}

}  // namespace gf::growth
