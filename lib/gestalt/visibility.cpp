// Visibility terms of the grouping energy (thesis 3.4): group dominance
// (eq. 3.4-3.6) and element visibility (eq. 3.7). Ray casting is in
// adapters/embree_visibility.cpp; this file samples directions and points and
// turns hit lists into the measures.
#include "gestalt/visibility.h"
#include "mesh/vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"
#include "mesh/descriptors.h"

namespace gf::gestalt {

namespace {

using mesh::Vec3;

constexpr double kPi = 3.14159265358979323846;

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::scale;
Vec3 normalised(const Vec3& a) { return mesh::normalised(a, {0, 0, -1}); }

// Uniform on the sphere from two uniforms (Archimedes: z uniform in [-1, 1]).
Vec3 random_direction(Rng& rng) {
  const double z = 2.0 * rng.uniform() - 1.0, phi = 2.0 * kPi * rng.uniform();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Spherical Fibonacci set: n nearly uniform points, i-th by the golden angle.
Vec3 fibonacci_direction(std::size_t i, std::size_t n) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = golden * static_cast<double>(i);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A uniformly random rotation (Shoemake's unit quaternion) as a 3 x 3 matrix.
std::array<Vec3, 3> random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = 2.0 * kPi * rng.uniform(), u3 = 2.0 * kPi * rng.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(u2), x = a * std::cos(u2), y = b * std::sin(u3), z = b * std::cos(u3);
  return {Vec3{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
          Vec3{2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
          Vec3{2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
}

struct Bounds {
  Vec3 centre{0, 0, 0};
  double radius = 0.0;  // of the bounding sphere around the box centre
  double diagonal = 0.0;
  double ground = 0.0;  // the lowest z
};

Bounds model_bounds(const mesh::Model& model) {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = scale(lo, -1.0);
  for (const mesh::Element& e : model.elements)
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  Bounds b;
  if (lo[0] > hi[0]) return b;
  for (int k = 0; k < 3; ++k) b.centre[k] = 0.5 * (lo[k] + hi[k]);
  b.ground = lo[2];
  for (const mesh::Element& e : model.elements)
    for (const Vec3& p : e.positions) {
      const Vec3 d{p[0] - b.centre[0], p[1] - b.centre[1], p[2] - b.centre[2]};
      b.radius = std::max(b.radius, std::sqrt(dot(d, d)));
    }
  b.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]));
  return b;
}

// The Embree scene uses element ids as geometry ids and the callers index by
// them: they must be 0, 1, ... in order (mesh/model.h).
void check_ids(const mesh::Model& model) {
  for (std::size_t i = 0; i < model.elements.size(); ++i)
    if (model.elements[i].id != i)
      throw InputError("visibility", "element " + std::to_string(i) + " has id " +
                                         std::to_string(model.elements[i].id) + "; ids must be 0, 1, ... in order");
}

bool has_area(const mesh::Element& e) { return e.triangle_count() > 0 && !e.positions.empty(); }

double surface_area(const mesh::Element& e) {
  double a = 0.0;
  const std::size_t nv = e.positions.size();
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    if (e.triangles[t] >= nv || e.triangles[t + 1] >= nv || e.triangles[t + 2] >= nv) continue;
    const Vec3 &p = e.positions[e.triangles[t]], &q = e.positions[e.triangles[t + 1]],
               &r = e.positions[e.triangles[t + 2]];
    a += 0.5 * mesh::norm(cross(mesh::sub(q, p), mesh::sub(r, p)));
  }
  return a;
}

detail::ElementScene::Layers scene_layers(const mesh::Model& model, const VisibilityOptions& o) {
  std::vector<double> areas;
  areas.reserve(model.elements.size());
  for (const mesh::Element& e : model.elements) areas.push_back(surface_area(e));
  return {element_layers(areas), layer_depth(model, o)};
}

}  // namespace

std::vector<int> element_layers(const std::vector<double>& areas) {
  double max_area = 0.0;
  for (double a : areas) max_area = std::max(max_area, a);
  std::vector<int> layers;
  layers.reserve(areas.size());
  for (double a : areas)
    layers.push_back(a > 0.0 ? std::clamp(static_cast<int>(std::log2(max_area / a) / 2.0), 0, 31) : 31);
  return layers;
}

double layer_depth(const mesh::Model& model, const VisibilityOptions& o) {
  if (o.layer_depth > 0.0) return o.layer_depth;
  return std::min(0.01 * model_bounds(model).radius, 0.3);
}

std::vector<Vec3> view_directions(const VisibilityOptions& o) {
  if (o.has_camera) return {normalised({o.camera_direction[0], o.camera_direction[1], o.camera_direction[2]})};
  const std::size_t n = static_cast<std::size_t>(std::max(0, o.views));
  std::vector<Vec3> dirs;
  if (n == 0) return dirs;
  dirs.reserve(n);
  // Dart throwing (3.4.1: Poisson-disk on the sphere). The thesis fixes the
  // distance (0.1) and takes however many points fit; we fix the count, so
  // the distance follows from it: sqrt(4 pi / n) is the side of a point's
  // share of the sphere, / 1.5 leaves room for random packing to reach n.
  double min_distance = std::sqrt(4.0 * kPi / static_cast<double>(n)) / 1.5;
  Rng rng(derive_seed(o.seed, "view-directions"));
  int failures = 0;
  while (dirs.size() < n) {
    const Vec3 d = random_direction(rng);
    const double min_dot = std::cos(min_distance);  // geodesic distance < r <=> dot > cos r
    const bool ok = std::none_of(dirs.begin(), dirs.end(), [&](const Vec3& e) { return dot(d, e) > min_dot; });
    if (ok) {
      dirs.push_back(d);
      failures = 0;
    } else if (++failures == 200) {
      min_distance *= 0.9;
      failures = 0;
    }
  }
  return dirs;
}

// eq. 3.7: A(p) = share of the sphere of directions around p that other
// elements (outside p's group) leave open, estimated from rays_per_element
// rays: origins area-weighted on p's surface, directions a spherical
// Fibonacci set under a random rotation per element (stratified over the
// sphere, but not the same set for every element). The thesis writes 1/2pi
// over the sphere; we normalise by the sphere, so A is in [0, 1] as 3.4.2 says.
std::vector<double> element_visibility(const mesh::Model& model, const std::vector<std::int32_t>& group_of,
                                       const VisibilityOptions& o, Progress& progress, std::vector<Vec3>* facing) {
  const std::size_t n = model.elements.size();
  if (group_of.size() != n)
    throw InputError("visibility", "group_of has " + std::to_string(group_of.size()) + " entries for " +
                                       std::to_string(n) + " elements");
  check_ids(model);
  std::vector<double> visibility(n, 1.0);
  if (facing) facing->assign(n, Vec3{0, 0, 0});
  if (n == 0) return visibility;
  const Bounds bounds = model_bounds(model);
  const double offset = 1e-4 * bounds.diagonal;  // off the own surface: touching neighbours still block
  const double reach = std::max(0.0, o.eye_height);
  const std::size_t rays = static_cast<std::size_t>(std::max(1, o.rays_per_element));
  const detail::ElementScene scene(model);
  const detail::ElementScene::Layers layers = scene_layers(model, o);
  const std::uint64_t seed = derive_seed(o.seed, "element-visibility");

  progress.begin("element visibility", n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t p) {
    const mesh::Element& e = model.elements[p];
    if (has_area(e)) {
      Rng rng(derive_seed(seed, static_cast<std::uint64_t>(p)));
      const std::array<Vec3, 3> rot = random_rotation(rng);
      const std::vector<Vec3> points = mesh::surface_samples(e, rays, rng);
      if (!points.empty()) {
        std::size_t open = 0, seen = 0;
        Vec3 seen_from{0, 0, 0};
        for (std::size_t i = 0; i < points.size(); ++i) {
          const Vec3 f = fibonacci_direction(i, points.size());
          const Vec3 d{dot(rot[0], f), dot(rot[1], f), dot(rot[2], f)};
          if (!scene.blocked(add(points[i], scale(d, offset)), d, static_cast<std::uint32_t>(p), group_of, &layers)) {
            ++open;
            if (d[2] >= 0.0 || points[i][2] - bounds.ground >= -d[2] * reach) {  // not in the ground within reach
              ++seen;
              seen_from = add(seen_from, d);
            }
          }
        }
        visibility[p] = static_cast<double>(open) / static_cast<double>(points.size());
        if (facing && seen > 0) {
          const Vec3 mean = scale(seen_from, 1.0 / static_cast<double>(seen));
          // Rayleigh's test on the sphere: for k uniform directions 3 k R^2
          // follows chi-squared with 3 degrees of freedom; 11.34 is its 1 %
          // point. A few open rays point somewhere by chance.
          if (3.0 * static_cast<double>(seen) * dot(mean, mean) > 11.34) (*facing)[p] = mean;
        }
      }
    }
    progress.advance();
  });
  progress.finish();
  return visibility;
}

namespace {

// The hit a pixel shows: the highest layer within the layer depth of the
// nearest hit; among equal layers the nearer, then the lower id.
std::size_t seen_hit(const std::vector<std::uint32_t>& hits, const std::vector<double>& t,
                     const detail::ElementScene::Layers& layers) {
  const double nearest = *std::min_element(t.begin(), t.end());
  std::size_t best = hits.size();
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (t[i] > nearest + layers.depth) continue;
    if (best == hits.size()) {
      best = i;
      continue;
    }
    const int li = layers.layer[hits[i]], lb = layers.layer[hits[best]];
    if (li > lb || (li == lb && (t[i] < t[best] || (t[i] == t[best] && hits[i] < hits[best])))) best = i;
  }
  return best;
}

}  // namespace

// eq. 3.4-3.6. Per view direction one orthographic ID buffer of
// resolution^2 pixels over the square that holds the bounding sphere's
// projection. Each pixel's ray collects every element it meets (not only the
// nearest), so one pass gives, for every group K at once:
//   area(K)      pixels where the ray meets some element of K  (K alone)
//   sum area(ki) sum over K's elements of the pixels that meet them (each alone)
//   area_T(K)    pixels that show an element of K (seen_hit)    (whole scene)
// rho = area(K) / sum area(ki), sigma = area_T(K) / area(K), tau = rho sigma.
// tau-bar = mean of tau over the directions where area(K) > 0 (a group too
// small for any pixel is no evidence either way). Counts are integers, so
// summing them across threads is exact; tau is summed in direction order.
std::vector<double> group_dominance(const mesh::Model& model, const std::vector<std::vector<std::uint32_t>>& groups,
                                    const VisibilityOptions& o, Progress& progress) {
  const std::size_t n = model.elements.size(), ng = groups.size();
  check_ids(model);
  // Element -> the groups that hold it (candidate groups overlap), each group once.
  std::vector<std::vector<std::uint32_t>> groups_of(n);
  for (std::size_t g = 0; g < ng; ++g)
    for (std::uint32_t e : groups[g]) {
      if (e >= n)
        throw InputError("visibility", "group " + std::to_string(g) + " names element " + std::to_string(e) + " of " +
                                           std::to_string(n));
      if (groups_of[e].empty() || groups_of[e].back() != g) groups_of[e].push_back(static_cast<std::uint32_t>(g));
    }
  std::vector<double> tau_sum(ng, 0.0);
  std::vector<std::size_t> tau_views(ng, 0);
  const std::vector<Vec3> dirs = view_directions(o);
  const Bounds bounds = model_bounds(model);
  const int res = std::max(1, o.resolution);
  if (n == 0 || ng == 0 || dirs.empty() || bounds.radius <= 0.0) return std::vector<double>(ng, 0.0);
  const detail::ElementScene scene(model);
  const detail::ElementScene::Layers layers = scene_layers(model, o);

  struct Counts {
    std::vector<std::int64_t> alone, elements, visible;
    std::vector<std::int64_t> stamp;  // last pixel that counted a group: area(K) once per pixel
    std::vector<std::uint32_t> hits;
    std::vector<double> t;
  };
  progress.begin("group dominance", dirs.size());
  for (const Vec3& v : dirs) {
    // Image plane basis (u, w) perpendicular to the ray direction v; rays
    // start outside the bounding sphere.
    const Vec3 helper = std::abs(v[2]) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    const Vec3 u = normalised(cross(helper, v)), w = cross(v, u);
    const double pixel = 2.0 * bounds.radius / res;
    const Vec3 start = add(bounds.centre, scale(v, -1.01 * bounds.radius - 1.0));
    tbb::enumerable_thread_specific<Counts> local([&] {
      return Counts{std::vector<std::int64_t>(ng, 0),
                    std::vector<std::int64_t>(ng, 0),
                    std::vector<std::int64_t>(ng, 0),
                    std::vector<std::int64_t>(ng, -1),
                    {},
                    {}};
    });
    tbb::parallel_for(0, res, [&](int row) {
      Counts& c = local.local();
      for (int col = 0; col < res; ++col) {
        const double x = -bounds.radius + (col + 0.5) * pixel, y = -bounds.radius + (row + 0.5) * pixel;
        const std::int64_t id = static_cast<std::int64_t>(row) * res + col;
        if (scene.all_hits(add(start, add(scale(u, x), scale(w, y))), v, c.hits, c.t) < 0) continue;
        const std::size_t seen = seen_hit(c.hits, c.t, layers);
        for (std::uint32_t e : c.hits)
          for (std::uint32_t g : groups_of[e]) {
            ++c.elements[g];
            if (c.stamp[g] != id) {
              c.stamp[g] = id;
              ++c.alone[g];
            }
          }
        for (std::uint32_t g : groups_of[c.hits[seen]]) ++c.visible[g];
      }
    });
    std::vector<std::int64_t> alone(ng, 0), elements(ng, 0), visible(ng, 0);
    for (const Counts& c : local)
      for (std::size_t g = 0; g < ng; ++g) {
        alone[g] += c.alone[g];
        elements[g] += c.elements[g];
        visible[g] += c.visible[g];
      }
    for (std::size_t g = 0; g < ng; ++g) {
      if (alone[g] == 0) continue;
      const double rho = static_cast<double>(alone[g]) / static_cast<double>(elements[g]);   // eq. 3.4
      const double sigma = static_cast<double>(visible[g]) / static_cast<double>(alone[g]);  // eq. 3.5
      tau_sum[g] += rho * sigma;
      ++tau_views[g];
    }
    progress.advance();
  }
  progress.finish();
  std::vector<double> tau(ng, 0.0);
  for (std::size_t g = 0; g < ng; ++g)
    if (tau_views[g] > 0) tau[g] = tau_sum[g] / static_cast<double>(tau_views[g]);  // eq. 3.6
  return tau;
}

}  // namespace gf::gestalt
