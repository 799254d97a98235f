// SPDX-License-Identifier: GPL-3.0-or-later
// 3D printing checks and the watertight wrap; see printing.h.
#include "abstraction/printing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/rng.h"
#include "gestalt/visibility.h"
#include "mesh/descriptors.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::cross;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

constexpr std::size_t kSamples = 256;

// Inward ray lengths from `samples` points of `e`, `sign` -1 along -normal.
std::vector<double> ray_lengths(const mesh::Element& e, const gestalt::detail::ElementScene& scene, double sign,
                                std::uint64_t seed, double eps) {
  Rng rng(seed);
  std::vector<double> out;
  std::vector<std::uint32_t> hits;
  std::vector<double> dist;
  // Points and their triangles: sample triangles by area, as surface_samples does.
  std::vector<double> cumulative;
  double total = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    const Vec3& a = e.positions[e.triangles[t]];
    total += 0.5 * norm(cross(sub(e.positions[e.triangles[t + 1]], a), sub(e.positions[e.triangles[t + 2]], a)));
    cumulative.push_back(total);
  }
  if (!(total > 0)) return out;
  for (std::size_t i = 0; i < kSamples; ++i) {
    const double r = rng.uniform() * total;
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(), cumulative.size() - 1);
    const Vec3 &a = e.positions[e.triangles[3 * k]], &b = e.positions[e.triangles[3 * k + 1]],
               &c = e.positions[e.triangles[3 * k + 2]];
    const double s = std::sqrt(rng.uniform()), u = rng.uniform();
    const Vec3 p = add(add(scale(a, 1 - s), scale(b, s * (1 - u))), scale(c, s * u));
    const Vec3 n = normalised(cross(sub(b, a), sub(c, a)), Vec3{0, 0, 1});
    const Vec3 dir = scale(n, sign);
    hits.clear(), dist.clear();
    scene.all_hits(add(p, scale(dir, eps)), dir, hits, dist);
    out.push_back(hits.empty() ? 0.0 : dist[0] + eps);
  }
  return out;
}

double p5(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(0.05 * static_cast<double>(v.size() - 1)))];
}

}  // namespace

double part_thickness(const mesh::Element& part, std::uint64_t seed) {
  if (part.triangles.empty()) return 0;
  mesh::Model one;
  one.elements.push_back(part);
  one.elements[0].id = 0;
  const gestalt::detail::ElementScene scene(one);
  Vec3 lo = part.positions[0], hi = lo;
  for (const Vec3& p : part.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double eps = 1e-6 * std::max(1.0, norm(sub(hi, lo)));
  return std::max(p5(ray_lengths(part, scene, -1.0, seed, eps)), p5(ray_lengths(part, scene, 1.0, seed, eps)));
}

Watertight watertight(const mesh::Model& model, double min_feature) {
  TriangleMesh soup;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : model.elements) {
    const auto base = static_cast<std::uint32_t>(soup.positions.size());
    for (const Vec3& p : e.positions) {
      soup.positions.push_back(p);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
    for (const std::uint32_t t : e.triangles) soup.triangles.push_back(base + t);
  }
  if (soup.triangles.empty()) throw InputError("", "nothing to wrap: the model has no triangles");
  Watertight w;
  const double diagonal = norm(sub(hi, lo));
  w.alpha = min_feature > 0 ? min_feature : diagonal / 200.0;
  // CGAL's wrap grows with (diagonal / alpha)^2: past 2,000 it runs out of memory and time.
  if (diagonal / w.alpha > 2000.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the minimum feature (%.4g m in the model) is under 1/2000 of the model's %.4g m diagonal: "
                  "too fine to wrap; print at a smaller scale or a coarser feature",
                  w.alpha, diagonal);
    throw InputError("", buf);
  }
  w.offset = w.alpha / 2;
  w.mesh = alpha_wrap(soup, w.alpha, w.offset);
  return w;
}

PrintCheck check_print(const TriangleMesh& m, double min_feature) {
  PrintCheck c;
  c.mesh = check_mesh(m);
  c.min_feature = min_feature;
  mesh::Element e;
  e.positions = m.positions;
  e.triangles = m.triangles;
  c.thickness = part_thickness(e);
  char buf[160];
  if (!c.mesh.closed)
    c.failure = "not closed";
  else if (!c.mesh.manifold)
    c.failure = "not 2-manifold";
  else if (!c.mesh.outward)
    c.failure = "not oriented outward";
  else if (c.mesh.self_intersecting)
    c.failure = "self-intersecting";
  else if (!(c.mesh.volume > 0))
    c.failure = "no volume";
  else if (min_feature > 0 && c.thickness < 0.9 * min_feature) {
    std::snprintf(buf, sizeof buf, "%.4f m thick at its thinnest 5 %%, under 0.9 x the minimum feature %.4f m",
                  c.thickness, min_feature);
    c.failure = buf;
  }
  c.passed = c.failure.empty();
  return c;
}

std::string thicken(mesh::Element& e, double min_feature, const FrontOf& front) {
  if (e.triangles.empty() || !(min_feature > 0)) return "";
  const double t = part_thickness(e);
  if (t >= (1 - 1e-6) * min_feature) return "";
  mesh::Model one;
  one.elements.push_back(e);
  one.elements[0].id = 0;
  const Members m = gather_members(one, {0});
  if (is_flat(m)) {
    // A slab behind the sheet: the sheet, its copy moved back, walls on the boundary.
    const Vec3 back = scale(outward_normal(m, front), -min_feature);
    const auto n = static_cast<std::uint32_t>(e.positions.size());
    std::vector<Vec3> pos = e.positions;
    for (std::uint32_t i = 0; i < n; ++i) pos.push_back(add(e.positions[i], back));
    // Keep the sheet's winding facing the outside; the copy faces the other way.
    const Vec3 out = outward_normal(m, front);
    bool flip = false;
    for (std::size_t k = 0; k + 2 < e.triangles.size(); k += 3) {
      const Vec3 &a = e.positions[e.triangles[k]], &b = e.positions[e.triangles[k + 1]],
                 &c = e.positions[e.triangles[k + 2]];
      const Vec3 nn = cross(sub(b, a), sub(c, a));
      if (norm(nn) > 0) {
        flip = mesh::dot(nn, out) < 0;
        break;
      }
    }
    std::vector<std::uint32_t> tris;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t k = 0; k + 2 < e.triangles.size(); k += 3) {
      std::uint32_t a = e.triangles[k], b = e.triangles[k + 1], c = e.triangles[k + 2];
      if (flip) std::swap(b, c);
      tris.insert(tris.end(), {a, b, c, a + n, c + n, b + n});
      ++directed[{a, b}], ++directed[{b, c}], ++directed[{c, a}];
    }
    for (const auto& [edge, count] : directed)
      if (!directed.count({edge.second, edge.first})) {  // a boundary edge a -> b of the front
        const std::uint32_t a = edge.first, b = edge.second;
        tris.insert(tris.end(), {b, a, a + n, b, a + n, b + n});
      }
    e.positions = std::move(pos);
    e.triangles = std::move(tris);
    return "extruded";
  }
  if (t > 0 && min_feature / t <= 3.0) {
    const Vec3 c = m.pca.mean, axis = m.pca.axes[2];
    const double f = min_feature / t;
    for (Vec3& p : e.positions) {
      const double d = mesh::dot(sub(p, c), axis);
      p = add(p, scale(axis, (f - 1.0) * d));
    }
    return "scaled";
  }
  const double alpha = std::max(min_feature, m.diagonal / 20.0);
  const TriangleMesh w = alpha_wrap(m.soup, alpha, min_feature);
  e.positions = w.positions;
  e.triangles = w.triangles;
  return "wrapped";
}

}  // namespace gf::abstraction
