// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/descriptors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "mesh/pca.h"
#include "mesh/read.h"
#include "mesh/vec3.h"

namespace gf::mesh {

namespace {

double triangle_area(const Element& e, std::size_t t) {
  const Vec3& a = e.positions[e.triangles[t]];
  return 0.5 * norm(cross(sub(e.positions[e.triangles[t + 1]], a), sub(e.positions[e.triangles[t + 2]], a)));
}

}  // namespace

std::vector<Vec3> surface_samples(const Element& e, std::size_t n, Rng& rng) {
  std::vector<double> cumulative;
  cumulative.reserve(e.triangle_count());
  double total = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) cumulative.push_back(total += triangle_area(e, t));
  std::vector<Vec3> out;
  if (!(total > 0)) return out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rng.uniform() * total;
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(), cumulative.size() - 1);
    const Vec3 &a = e.positions[e.triangles[3 * k]], &b = e.positions[e.triangles[3 * k + 1]],
               &c = e.positions[e.triangles[3 * k + 2]];
    const double s = std::sqrt(rng.uniform()), u = rng.uniform();  // Osada et al. 2002, eq. (1)
    const double wa = 1 - s, wb = s * (1 - u), wc = s * u;
    out.push_back(
        {wa * a[0] + wb * b[0] + wc * c[0], wa * a[1] + wb * b[1] + wc * c[1], wa * a[2] + wb * b[2] + wc * c[2]});
  }
  return out;
}

Descriptor describe(const Element& e, Rng& rng, const DescriptorOptions& options) {
  Descriptor d;
  d.axes = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  d.d2.assign(static_cast<std::size_t>(std::max(options.d2_bins, 1)), 0.0);
  if (!e.positions.empty()) d.aabb_min = d.aabb_max = e.positions[0];
  for (const Vec3& p : e.positions)
    for (int k = 0; k < 3; ++k)
      d.aabb_min[k] = std::min(d.aabb_min[k], p[k]), d.aabb_max[k] = std::max(d.aabb_max[k], p[k]);

  // Moments relative to the box centre (precision for georeferenced data).
  const Vec3 o{(d.aabb_min[0] + d.aabb_max[0]) / 2, (d.aabb_min[1] + d.aabb_max[1]) / 2,
               (d.aabb_min[2] + d.aabb_max[2]) / 2};
  Vec3 first{0, 0, 0};
  std::array<std::array<double, 3>, 3> second{};
  double signed_volume = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    const Vec3 a = sub(e.positions[e.triangles[t]], o), b = sub(e.positions[e.triangles[t + 1]], o),
               c = sub(e.positions[e.triangles[t + 2]], o);
    const double area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
    d.area += area;
    signed_volume += dot(a, cross(b, c)) / 6.0;  // divergence theorem: sum of signed tetrahedra
    const Vec3 s{a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]};
    for (int i = 0; i < 3; ++i) {
      first[i] += area * s[i] / 3.0;
      // Triangle second moment: A/12 (sum_k v_k v_k^T + s s^T).
      for (int j = 0; j < 3; ++j) second[i][j] += area / 12.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
    }
  }
  if (!(d.area > 0)) {
    Vec3 mean{0, 0, 0};
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) mean[k] += p[k] / static_cast<double>(e.positions.size());
    d.centroid = mean;
    return d;
  }
  const Vec3 m{first[0] / d.area, first[1] / d.area, first[2] / d.area};
  d.centroid = {m[0] + o[0], m[1] + o[1], m[2] + o[2]};
  std::array<std::array<double, 3>, 3> cov{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cov[i][j] = second[i][j] / d.area - m[i] * m[j];
  Vec3 w;
  std::array<std::array<double, 3>, 3> v;
  symmetric_eigen3(cov, w, v);
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int x, int y) { return w[x] > w[y] || (w[x] == w[y] && x < y); });
  for (int k = 0; k < 3; ++k) {
    d.axes[k] = {v[0][order[k]], v[1][order[k]], v[2][order[k]]};
    d.sigma[k] = std::sqrt(std::max(0.0, w[order[k]]));
  }
  d.axes[2] = cross(d.axes[0], d.axes[1]);  // right-handed
  for (int k = 0; k < 3; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : e.positions) {
      const double x = dot(sub(p, o), d.axes[k]);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    d.extents[k] = hi - lo;
  }
  // PCA order by spread and extent order can differ: sort extents on their own.
  std::array<double, 3> ext{d.extents[0], d.extents[1], d.extents[2]};
  std::sort(ext.begin(), ext.end(), std::greater<>());
  d.extent_ratios = {ext[0] > 0 ? ext[1] / ext[0] : 0, ext[0] > 0 ? ext[2] / ext[0] : 0};

  // Closed: every undirected welded edge used by exactly two triangles;
  // consistently oriented: each directed edge once.
  const Element welded = weld(e, options.weld_tolerance);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<int, 2>> edges;  // (min, max) -> uses a<b, a>b
  for (std::size_t t = 0; t + 2 < welded.triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = welded.triangles[t + k], b = welded.triangles[t + (k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}][a < b ? 0 : 1];
    }
  bool closed = !edges.empty(), oriented = true;
  for (const auto& [edge, uses] : edges) {
    const int forward = uses[0], backward = uses[1];
    if (forward + backward != 2) closed = false;
    if (forward != 1 || backward != 1) oriented = false;
  }
  d.closed = closed;
  d.volume = closed && oriented ? std::abs(signed_volume) : 0.0;

  // D2 (Osada et al. 2002, section 3): distances of random surface point pairs.
  const std::vector<Vec3> pts = surface_samples(e, 2 * options.d2_pairs, rng);
  std::vector<double> dist(options.d2_pairs);
  double mean = 0;
  for (std::size_t i = 0; i < options.d2_pairs; ++i) mean += dist[i] = norm(sub(pts[2 * i], pts[2 * i + 1]));
  mean /= static_cast<double>(std::max<std::size_t>(options.d2_pairs, 1));
  if (mean > 0) {
    const double bins = static_cast<double>(d.d2.size());
    for (const double x : dist) {
      const auto b = static_cast<std::size_t>(std::min(bins - 1, std::floor(x / mean / options.d2_range * bins)));
      d.d2[b] += 1.0 / static_cast<double>(options.d2_pairs);
    }
  }
  return d;
}

std::vector<Descriptor> describe_all(const Model& model, Rng& rng, const DescriptorOptions& options,
                                     const std::function<void()>& done) {
  const std::uint64_t seed = rng.bits();
  std::vector<Descriptor> out(model.elements.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      Rng local(derive_seed(seed, static_cast<std::uint64_t>(i)));
      out[i] = describe(model.elements[i], local, options);
      if (done) done();
    }
  });
  return out;
}

double descriptor_similarity(const Descriptor& a, const Descriptor& b, const SimilarityWeights& w) {
  double l1 = 0;
  const std::size_t n = std::max(a.d2.size(), b.d2.size());
  for (std::size_t i = 0; i < n; ++i) l1 += std::abs((i < a.d2.size() ? a.d2[i] : 0) - (i < b.d2.size() ? b.d2[i] : 0));
  const double d2 = std::clamp(1 - l1 / 2, 0.0, 1.0);
  // Extent ratios compared relatively: a bar ten times longer than wide and
  // one 26 times are different sections, although both ratios are small.
  // The offset keeps flat parts (ratio 0) and thin slabs alike.
  auto relative = [](double x, double y) {
    constexpr double offset = 0.02;
    return (std::min(x, y) + offset) / (std::max(x, y) + offset);
  };
  const double ratios = std::clamp(
      0.5 * (relative(a.extent_ratios[0], b.extent_ratios[0]) + relative(a.extent_ratios[1], b.extent_ratios[1])), 0.0,
      1.0);
  const double ea = std::max({a.extents[0], a.extents[1], a.extents[2]}),
               eb = std::max({b.extents[0], b.extents[1], b.extents[2]});
  const double size = ea > 0 && eb > 0 ? std::min(ea, eb) / std::max(ea, eb) : (ea == eb ? 1.0 : 0.0);
  const double total = w.d2 + w.ratios + w.size;
  if (!(total > 0)) return 1.0;
  return std::clamp((w.d2 * d2 + w.ratios * ratios + w.size * size) / total, 0.0, 1.0);
}

}  // namespace gf::mesh
