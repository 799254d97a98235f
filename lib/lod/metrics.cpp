// SPDX-License-Identifier: GPL-3.0-or-later
// How a level of detail looks against level 0: sampled surface distances
// over a uniform triangle grid, and orthographic silhouettes cast with
// Embree (gestalt's ElementScene, so this file includes no Embree itself).
#include "lod/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "core/error.h"
#include "core/rng.h"
#include "gestalt/visibility.h"
#include "mesh/triangle.h"
#include "mesh/vec3.h"

namespace gf::lod {

namespace {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::norm;
using mesh::scale;
using mesh::sub;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kSampleBlock = 1024;  // samples per task; fixed, so results do not follow the thread count

struct Triangle {
  Vec3 a, b, c;
};

// Every triangle of the model with positive area; an index past the
// element's positions is bad input.
std::vector<Triangle> triangles_of(const mesh::Model& model, const char* where) {
  std::vector<Triangle> out;
  for (const mesh::Element& e : model.elements) {
    for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
      for (int k = 0; k < 3; ++k)
        if (e.triangles[t + k] >= e.positions.size())
          throw InputError(where, "element " + std::to_string(e.id) + " has a triangle index " +
                                      std::to_string(e.triangles[t + k]) + " past its " +
                                      std::to_string(e.positions.size()) + " vertices");
      const Triangle tri{e.positions[e.triangles[t]], e.positions[e.triangles[t + 1]], e.positions[e.triangles[t + 2]]};
      if (norm(cross(sub(tri.b, tri.a), sub(tri.c, tri.a))) > 0) out.push_back(tri);
    }
  }
  return out;
}

double area(const Triangle& t) { return 0.5 * norm(cross(sub(t.b, t.a), sub(t.c, t.a))); }

double distance_squared(const Vec3& p, const Triangle& t) {
  return mesh::point_triangle_distance_squared(p, t.a, t.b, t.c);
}

// Squared distance from p to the box [lo, hi].
double box_distance_squared(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    s += d * d;
  }
  return s;
}

// The scene attaches geometry by element id: a model whose ids are not 0,
// 1, ... in order (a decimator's output, say) is renumbered into `copy`.
const mesh::Model& scene_ready(const mesh::Model& model, mesh::Model& copy) {
  bool ordered = true;
  for (std::size_t i = 0; i < model.elements.size(); ++i) ordered = ordered && model.elements[i].id == i;
  if (ordered) return model;
  copy.elements = model.elements;
  for (std::size_t i = 0; i < copy.elements.size(); ++i) copy.elements[i].id = static_cast<std::uint32_t>(i);
  return copy;
}

// Per view: right and up span the image plane (up = world z projected,
// world x when looking near vertically), row 0 at the top; rays start
// 2 x radius back from the centre.
struct Frame {
  Vec3 direction, right, up, start;
};

std::vector<Frame> view_frames(const ViewSet& views) {
  std::vector<Frame> frames;
  for (const Vec3& d0 : views.directions) {
    const Vec3 d = mesh::normalised(d0, {0, 0, 0});
    const ImageBasis b = image_basis(d);
    frames.push_back({d, b.right, b.up, add(views.centre, scale(d, -2.0 * views.radius))});
  }
  return frames;
}

// Area-weighted random points on a triangle set.
class SurfaceSampler {
 public:
  explicit SurfaceSampler(const std::vector<Triangle>& tris) : tris_(tris) {
    cumulative_.reserve(tris.size());
    double total = 0;
    for (const Triangle& t : tris) cumulative_.push_back(total += area(t));
  }
  Vec3 sample(Rng& rng) const {
    const double r = rng.uniform() * cumulative_.back();
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cumulative_.begin(), cumulative_.end(), r) - cumulative_.begin(), cumulative_.size() - 1);
    const Triangle& t = tris_[k];
    const double s = std::sqrt(rng.uniform()), u = rng.uniform();  // Osada et al. 2002, eq. (1)
    return add(scale(t.a, 1 - s), add(scale(t.b, s * (1 - u)), scale(t.c, s * u)));
  }

 private:
  const std::vector<Triangle>& tris_;
  std::vector<double> cumulative_;
};

// A uniform grid over a triangle set; each triangle is listed in every cell
// its bounding box overlaps. Queries search rings of cells (Chebyshev
// distance r around the query's cell) outward until no cell left unvisited
// can hold anything closer than the best found.
class TriangleGrid {
 public:
  struct Scratch {
    std::vector<std::uint32_t> stamp;  // last query that measured each triangle
    std::uint32_t query = 0;
  };

  explicit TriangleGrid(std::vector<Triangle> tris) : tris_(std::move(tris)) {
    lo_ = hi_ = tris_.front().a;
    for (const Triangle& t : tris_)
      for (const Vec3* v : {&t.a, &t.b, &t.c})
        for (int k = 0; k < 3; ++k) lo_[k] = std::min(lo_[k], (*v)[k]), hi_[k] = std::max(hi_[k], (*v)[k]);
    // About one cell per triangle over the box; a flat axis counts as a
    // thousandth of the diagonal so that flat models still get fine cells.
    const Vec3 extent = sub(hi_, lo_);
    const double floor_extent = 1e-3 * norm(extent);
    const double n = static_cast<double>(tris_.size());
    double volume = 1;
    for (int k = 0; k < 3; ++k) volume *= std::max(extent[k], floor_extent);
    h_ = std::cbrt(volume / n);
    const double max_cells = 4 * n + 64;
    for (;;) {
      double cells = 1;
      for (int k = 0; k < 3; ++k) {
        dims_[k] = static_cast<int>(std::min(std::floor(extent[k] / h_) + 1, 1e6));
        cells *= dims_[k];
      }
      if (cells <= max_cells) break;
      h_ *= 1.1;
    }
    inv_h_ = 1.0 / h_;

    const std::size_t ncells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    start_.assign(ncells + 1, 0);
    const auto each_cell = [&](const Triangle& t, auto&& f) {
      std::array<int, 3> a{}, b{};
      for (int k = 0; k < 3; ++k) {
        a[k] = axis_cell(std::min({t.a[k], t.b[k], t.c[k]}), k);
        b[k] = axis_cell(std::max({t.a[k], t.b[k], t.c[k]}), k);
      }
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x) f(cell(x, y, z));
    };
    for (const Triangle& t : tris_) each_cell(t, [&](std::size_t c) { ++start_[c + 1]; });
    for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
    items_.resize(start_[ncells]);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < tris_.size(); ++i)
      each_cell(tris_[i], [&](std::size_t c) { items_[fill[c]++] = static_cast<std::uint32_t>(i); });
  }

  std::size_t size() const { return tris_.size(); }

  double distance(const Vec3& p, Scratch& s) const {
    if (s.stamp.size() != tris_.size()) s.stamp.assign(tris_.size(), 0), s.query = 0;
    if (++s.query == 0) std::fill(s.stamp.begin(), s.stamp.end(), 0), s.query = 1;
    const std::array<int, 3> c{axis_cell(p[0], 0), axis_cell(p[1], 1), axis_cell(p[2], 2)};
    double best = kInf;  // squared
    const auto visit = [&](int x, int y, int z) {
      const std::size_t id = cell(x, y, z);
      if (start_[id] == start_[id + 1]) return;
      const Vec3 lo{lo_[0] + x * h_, lo_[1] + y * h_, lo_[2] + z * h_};
      if (box_distance_squared(p, lo, add(lo, {h_, h_, h_})) >= best) return;
      for (std::size_t i = start_[id]; i < start_[id + 1]; ++i) {
        const std::uint32_t t = items_[i];
        if (s.stamp[t] == s.query) continue;
        s.stamp[t] = s.query;
        best = std::min(best, distance_squared(p, tris_[t]));
      }
    };
    for (int r = 0;; ++r) {
      const int x0 = std::max(c[0] - r, 0), x1 = std::min(c[0] + r, dims_[0] - 1);
      const int y0 = std::max(c[1] - r, 0), y1 = std::min(c[1] + r, dims_[1] - 1);
      const int z0 = std::max(c[2] - r, 0), z1 = std::min(c[2] + r, dims_[2] - 1);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) {
          if (std::abs(x - c[0]) == r || std::abs(y - c[1]) == r) {
            for (int z = z0; z <= z1; ++z) visit(x, y, z);
          } else {
            if (c[2] - r >= 0) visit(x, y, c[2] - r);
            if (c[2] + r < dims_[2]) visit(x, y, c[2] + r);
          }
        }
      // The triangles not yet measured lie in the triangles' box beyond the
      // cube of rings 0..r on one side of one axis: the nearest such slab
      // bounds everything still to find. (The box, not the grid: the last
      // cells overhang it, and a query far outside would otherwise search
      // the whole grid for the overhang.)
      double bound = kInf;
      for (int k = 0; k < 3; ++k) {
        if (c[k] - r > 0) {
          Vec3 hi = hi_;
          hi[k] = lo_[k] + (c[k] - r) * h_;
          bound = std::min(bound, box_distance_squared(p, lo_, hi));
        }
        if (c[k] + r < dims_[k] - 1) {
          Vec3 lo = lo_;
          lo[k] = lo_[k] + (c[k] + r + 1) * h_;
          bound = std::min(bound, box_distance_squared(p, lo, hi_));
        }
      }
      if (bound == kInf || best <= bound) break;
    }
    return std::sqrt(best);
  }

 private:
  int axis_cell(double v, int k) const {
    const double f = std::floor((v - lo_[k]) * inv_h_);
    if (!(f > 0)) return 0;  // also NaN
    return f >= dims_[k] - 1 ? dims_[k] - 1 : static_cast<int>(f);
  }
  std::size_t cell(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + static_cast<std::size_t>(y)) * dims_[0] +
           static_cast<std::size_t>(x);
  }

  std::vector<Triangle> tris_;
  Vec3 lo_{}, hi_{};
  double h_ = 1, inv_h_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::size_t> start_;  // cell c lists items_[start_[c], start_[c + 1])
  std::vector<std::uint32_t> items_;
};

struct OneWay {
  double max = 0, sum = 0;
};

// `samples` points on `from`, each to its closest point on `to`: per-block
// partial max and sum, combined in block order.
OneWay one_way(const std::vector<Triangle>& from, const TriangleGrid& to, std::size_t samples, std::uint64_t seed) {
  const SurfaceSampler sampler(from);
  const std::size_t blocks = (samples + kSampleBlock - 1) / kSampleBlock;
  std::vector<OneWay> partial(blocks);
  tbb::enumerable_thread_specific<TriangleGrid::Scratch> scratch;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(b)));
    TriangleGrid::Scratch& s = scratch.local();
    OneWay w;
    const std::size_t end = std::min(samples, (b + 1) * kSampleBlock);
    for (std::size_t i = b * kSampleBlock; i < end; ++i) {
      const double d = to.distance(sampler.sample(rng), s);
      w.max = std::max(w.max, d);
      w.sum += d;
    }
    partial[b] = w;
  });
  OneWay total;
  for (const OneWay& w : partial) total.max = std::max(total.max, w.max), total.sum += w.sum;
  return total;
}

Vec3 unit(const Vec3& v) { return mesh::normalised(v, {0, 0, 0}); }

}  // namespace

Distances surface_distances(const mesh::Model& a, const mesh::Model& b, std::size_t samples, std::uint64_t seed) {
  if (samples == 0) throw InputError("surface distances", "samples must be at least 1");
  std::vector<Triangle> ta = triangles_of(a, "surface distances"), tb = triangles_of(b, "surface distances");
  if (ta.empty() && tb.empty()) return {0.0, 0.0};
  if (ta.empty() || tb.empty()) return {kInf, kInf};
  OneWay ab, ba;
  const std::uint64_t seed_a = derive_seed(seed, "lod-distance-a"), seed_b = derive_seed(seed, "lod-distance-b");
  tbb::parallel_invoke([&] { ab = one_way(ta, TriangleGrid(tb), samples, seed_a); },
                       [&] { ba = one_way(tb, TriangleGrid(ta), samples, seed_b); });
  const double n = static_cast<double>(samples);
  return {std::max(ab.max, ba.max), 0.5 * (ab.sum / n + ba.sum / n)};
}

ViewSet make_views(const mesh::Model& frame, int views, int resolution, std::uint64_t seed) {
  if (views < 0)
    throw InputError("views", "the number of views must not be negative (got " + std::to_string(views) + ")");
  if (resolution < 1)
    throw InputError("views", "resolution must be at least 1 (got " + std::to_string(resolution) + ")");
  const std::vector<Triangle> tris = triangles_of(frame, "views");
  ViewSet v;
  v.resolution = resolution;
  if (!tris.empty()) {
    Vec3 lo = tris.front().a, hi = lo;
    for (const Triangle& t : tris)
      for (const Vec3* p : {&t.a, &t.b, &t.c})
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], (*p)[k]), hi[k] = std::max(hi[k], (*p)[k]);
    v.centre = scale(add(lo, hi), 0.5);
    v.radius = 0.5 * norm(sub(hi, lo));  // > 0: a triangle of positive area spans two axes
  }

  // Dart throwing as gestalt's view_directions, on the part of the sphere a
  // camera at elevation above -10 degrees looks along (z <= sin 10 deg, area
  // 2 pi (1 + sin 10 deg)): darts uniform there (Archimedes: z uniform),
  // minimum geodesic distance sqrt(area / views) / 1.5, shrunk by 10 % after
  // 200 failures in a row.
  const double max_z = std::sin(10.0 * kPi / 180.0);
  if (views > 0) {
    const auto n = static_cast<std::size_t>(views);
    double min_distance = std::sqrt(2.0 * kPi * (1.0 + max_z) / static_cast<double>(n)) / 1.5;
    Rng rng(seed);
    int failures = 0;
    while (v.directions.size() < n) {
      const double z = -1.0 + (1.0 + max_z) * rng.uniform(), phi = 2.0 * kPi * rng.uniform();
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const Vec3 d{r * std::cos(phi), r * std::sin(phi), std::min(z, max_z)};
      const double min_dot = std::cos(min_distance);
      if (std::none_of(v.directions.begin(), v.directions.end(), [&](const Vec3& e) { return dot(d, e) > min_dot; })) {
        v.directions.push_back(d);
        failures = 0;
      } else if (++failures == 200) {
        min_distance *= 0.9;
        failures = 0;
      }
    }
  }

  // Wall views: triangles whose normal is within 10 degrees of horizontal,
  // in 36 azimuth bins centred on multiples of 10 degrees (axis-aligned
  // walls then sit mid-bin, not split by rounding across a bin edge).
  std::array<Vec3, 36> normal_sum{};
  std::array<double, 36> bin_area{};
  double total_area = 0;
  for (const Triangle& t : tris) {
    const Vec3 n2 = cross(sub(t.b, t.a), sub(t.c, t.a));  // 2 x area x unit normal
    const double a2 = norm(n2);
    total_area += 0.5 * a2;
    if (std::abs(n2[2]) > max_z * a2) continue;
    const double azimuth = std::atan2(n2[1], n2[0]) * 180.0 / kPi;  // (-180, 180]
    const int bin = ((static_cast<int>(std::floor((azimuth + 5.0) / 10.0)) % 36) + 36) % 36;
    normal_sum[bin] = add(normal_sum[bin], n2);
    bin_area[bin] += 0.5 * a2;
  }
  for (int bin = 0; bin < 36; ++bin) {
    if (bin_area[bin] == 0 || bin_area[bin] < 0.05 * total_area) continue;
    const Vec3 d = unit({-normal_sum[bin][0], -normal_sum[bin][1], 0.0});
    if (norm(d) > 0) v.directions.push_back(d);
  }
  return v;
}

std::vector<std::vector<std::uint8_t>> silhouettes(const mesh::Model& model, const ViewSet& views) {
  if (views.resolution < 1)
    throw InputError("silhouettes", "resolution must be at least 1 (got " + std::to_string(views.resolution) + ")");
  if (!(views.radius > 0) || !std::isfinite(views.radius))
    throw InputError("silhouettes", "the view radius must be positive and finite");
  for (const Vec3& d : views.directions)
    if (!(norm(d) > 0) || !std::isfinite(norm(d)))
      throw InputError("silhouettes", "a view direction is zero or not finite");
  const auto res = static_cast<std::size_t>(views.resolution);
  std::vector<std::vector<std::uint8_t>> masks(views.directions.size(), std::vector<std::uint8_t>(res * res, 0));
  if (masks.empty() || triangles_of(model, "silhouettes").empty()) return masks;

  mesh::Model renumbered;
  const gestalt::detail::ElementScene scene(scene_ready(model, renumbered));

  const std::vector<Frame> frames = view_frames(views);
  const double pixel = 2.0 * views.radius / static_cast<double>(res);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, frames.size() * res),
                    [&](const tbb::blocked_range<std::size_t>& rows) {
                      std::vector<std::uint32_t> hits;
                      for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
                        const std::size_t view = i / res, row = i % res;
                        const Frame& f = frames[view];
                        const double y = views.radius - (static_cast<double>(row) + 0.5) * pixel;
                        const Vec3 row_start = add(f.start, scale(f.up, y));
                        for (std::size_t col = 0; col < res; ++col) {
                          const double x = -views.radius + (static_cast<double>(col) + 0.5) * pixel;
                          if (scene.all_hits(add(row_start, scale(f.right, x)), f.direction, hits) >= 0)
                            masks[view][row * res + col] = 1;
                        }
                      }
                    });
  return masks;
}

SilhouetteStats silhouette_iou(const std::vector<std::vector<std::uint8_t>>& a,
                               const std::vector<std::vector<std::uint8_t>>& b) {
  if (a.size() != b.size())
    throw InputError("silhouette iou", std::to_string(a.size()) + " views against " + std::to_string(b.size()));
  SilhouetteStats s;
  s.per_view.reserve(a.size());
  for (std::size_t v = 0; v < a.size(); ++v) {
    if (a[v].size() != b[v].size())
      throw InputError("silhouette iou", "view " + std::to_string(v) + ": masks of " + std::to_string(a[v].size()) +
                                             " and " + std::to_string(b[v].size()) + " pixels");
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < a[v].size(); ++i) {
      const bool x = a[v][i] != 0, y = b[v][i] != 0;
      both += x && y;
      either += x || y;
    }
    s.per_view.push_back(either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either));
  }
  if (s.per_view.empty()) return s;
  std::vector<double> sorted = s.per_view;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (const double x : s.per_view) sum += x;
  s.mean = sum / static_cast<double>(sorted.size());
  s.p5 = sorted[static_cast<std::size_t>(std::floor(0.05 * static_cast<double>(sorted.size() - 1)))];
  s.min = sorted.front();
  return s;
}

namespace {

// The first triangle of `tris` that the ray origin + t direction (t > 0)
// crosses, Moeller & Trumbore (1997) with exact bounds; when rounding lets
// the ray slip through every triangle, the one closest to `point` (the hit
// Embree reported). Lowest index on ties.
const Triangle* triangle_hit(const std::vector<Triangle>& tris, const Vec3& origin, const Vec3& direction,
                             const Vec3& point) {
  const Triangle* best = nullptr;
  double best_t = kInf;
  for (const Triangle& tri : tris) {
    const double t = mesh::ray_triangle(origin, direction, tri.a, tri.b, tri.c);
    if (t < best_t) best_t = t, best = &tri;
  }
  if (best != nullptr) return best;
  double best_d = kInf;
  for (const Triangle& tri : tris) {
    const double d = distance_squared(point, tri);
    if (d < best_d) best_d = d, best = &tri;
  }
  return best;
}

// Angle between two normals, degrees (atan2: exact near 0 as acos is not).
double angle_deg(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  const Vec3 x{a[0], a[1], a[2]}, y{b[0], b[1], b[2]};
  return std::atan2(norm(cross(x, y)), dot(x, y)) * 180.0 / kPi;
}

// Edge pixels of one view (see compare_buffers).
std::vector<std::uint8_t> edge_pixels(const ViewBuffers& v, std::size_t res, double diagonal) {
  std::vector<std::uint8_t> edge(res * res, 0);
  const auto differs = [&](std::size_t p, std::size_t q) {
    if (v.hit[p] != v.hit[q]) return true;
    if (v.hit[p] == 0) return false;
    return v.element[p] != v.element[q] ||
           std::abs(static_cast<double>(v.depth[p]) - static_cast<double>(v.depth[q])) > 0.01 * diagonal ||
           angle_deg(v.normal[p], v.normal[q]) > 30.0;
  };
  for (std::size_t r = 0; r < res; ++r)
    for (std::size_t c = 0; c < res; ++c) {
      const std::size_t p = r * res + c;
      if ((c + 1 < res && differs(p, p + 1)) || (r + 1 < res && differs(p, p + res))) edge[p] = 1;
    }
  return edge;
}

std::size_t covered_count(const std::vector<std::uint8_t>& mask) {
  std::size_t n = 0;
  for (const std::uint8_t p : mask) n += p != 0;
  return n;
}

// How many pixels of `from` have a pixel of `to` within 1 px (8-neighbourhood).
std::size_t matched(const std::vector<std::uint8_t>& from, const std::vector<std::uint8_t>& to, std::size_t res) {
  std::size_t n = 0;
  for (std::size_t r = 0; r < res; ++r)
    for (std::size_t c = 0; c < res; ++c) {
      if (from[r * res + c] == 0) continue;
      bool found = false;
      for (std::size_t y = r == 0 ? 0 : r - 1; y <= std::min(r + 1, res - 1) && !found; ++y)
        for (std::size_t x = c == 0 ? 0 : c - 1; x <= std::min(c + 1, res - 1) && !found; ++x)
          found = to[y * res + x] != 0;
      n += found;
    }
  return n;
}

}  // namespace

ImageBasis image_basis(const Vec3& direction) {
  const Vec3 d = mesh::normalised(direction, {0, 0, 0});
  const Vec3 helper = std::abs(d[2]) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  const Vec3 up = mesh::normalised(sub(helper, scale(d, dot(helper, d))), {0, 0, 0});
  return {cross(d, up), up};
}

std::vector<ViewBuffers> view_buffers(const mesh::Model& model, const ViewSet& views) {
  if (views.resolution < 1)
    throw InputError("view buffers", "resolution must be at least 1 (got " + std::to_string(views.resolution) + ")");
  if (!(views.radius > 0) || !std::isfinite(views.radius))
    throw InputError("view buffers", "the view radius must be positive and finite");
  for (const Vec3& d : views.directions)
    if (!(norm(d) > 0) || !std::isfinite(norm(d)))
      throw InputError("view buffers", "a view direction is zero or not finite");
  const auto res = static_cast<std::size_t>(views.resolution);
  const std::size_t pixels = res * res;
  std::vector<ViewBuffers> out(views.directions.size());
  for (ViewBuffers& v : out) {
    v.hit.assign(pixels, 0);
    v.depth.assign(pixels, std::numeric_limits<float>::infinity());
    v.normal.assign(pixels, {0.0f, 0.0f, 0.0f});
    v.element.assign(pixels, -1);
  }
  if (out.empty() || triangles_of(model, "view buffers").empty()) return out;

  // Each element's triangles of positive area, by element index.
  std::vector<std::vector<Triangle>> element_triangles(model.elements.size());
  for (std::size_t i = 0; i < model.elements.size(); ++i) {  // indices checked by triangles_of above
    const mesh::Element& e = model.elements[i];
    for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
      const Triangle tri{e.positions[e.triangles[t]], e.positions[e.triangles[t + 1]], e.positions[e.triangles[t + 2]]};
      if (norm(cross(sub(tri.b, tri.a), sub(tri.c, tri.a))) > 0) element_triangles[i].push_back(tri);
    }
  }

  mesh::Model renumbered;
  const gestalt::detail::ElementScene scene(scene_ready(model, renumbered));

  const std::vector<Frame> frames = view_frames(views);
  const double pixel = 2.0 * views.radius / static_cast<double>(res);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, frames.size() * res), [&](const tbb::blocked_range<std::size_t>& rows) {
        std::vector<std::uint32_t> hits;
        std::vector<double> distances;
        for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
          const std::size_t view = i / res, row = i % res;
          const Frame& f = frames[view];
          ViewBuffers& out_view = out[view];
          const double y = views.radius - (static_cast<double>(row) + 0.5) * pixel;
          const Vec3 row_start = add(f.start, scale(f.up, y));
          for (std::size_t col = 0; col < res; ++col) {
            const double x = -views.radius + (static_cast<double>(col) + 0.5) * pixel;
            const Vec3 origin = add(row_start, scale(f.right, x));
            const std::int64_t nearest = scene.all_hits(origin, f.direction, hits, distances);
            if (nearest < 0 || static_cast<std::size_t>(nearest) >= element_triangles.size()) continue;
            double depth = kInf;
            for (std::size_t k = 0; k < hits.size(); ++k)
              if (hits[k] == static_cast<std::uint32_t>(nearest)) depth = std::min(depth, distances[k]);
            if (!std::isfinite(depth)) continue;
            const Triangle* tri = triangle_hit(element_triangles[static_cast<std::size_t>(nearest)], origin,
                                               f.direction, add(origin, scale(f.direction, depth)));
            if (tri == nullptr) continue;
            Vec3 n = unit(cross(sub(tri->b, tri->a), sub(tri->c, tri->a)));
            if (dot(n, f.direction) > 0) n = scale(n, -1.0);
            const std::size_t p = row * res + col;
            out_view.hit[p] = 1;
            out_view.depth[p] = static_cast<float>(depth);
            out_view.normal[p] = {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])};
            out_view.element[p] = static_cast<std::int32_t>(nearest);
          }
        }
      });
  return out;
}

BufferStats compare_buffers(const std::vector<ViewBuffers>& a, const std::vector<ViewBuffers>& b, double diagonal) {
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    throw InputError("compare buffers", "the diagonal must be positive and finite");
  if (a.size() != b.size())
    throw InputError("compare buffers", std::to_string(a.size()) + " views against " + std::to_string(b.size()));
  BufferStats s;
  if (a.empty()) return s;
  double depth_sum = 0, n10_sum = 0, mean_sum = 0, f1_sum = 0;
  std::size_t covered_views = 0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    const std::size_t n = a[v].hit.size();
    for (const ViewBuffers* x : {&a[v], &b[v]})
      if (x->hit.size() != n || x->depth.size() != n || x->normal.size() != n || x->element.size() != n)
        throw InputError("compare buffers", "view " + std::to_string(v) + ": buffers of different sizes");
    auto res = static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(n))));
    while (res * res > n) --res;
    while ((res + 1) * (res + 1) <= n) ++res;
    if (res * res != n)
      throw InputError("compare buffers",
                       "view " + std::to_string(v) + ": " + std::to_string(n) + " pixels is not a square image");

    std::size_t both = 0, far = 0, bent = 0;
    double angle_sum = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (a[v].hit[p] == 0 || b[v].hit[p] == 0) continue;
      ++both;
      far += std::abs(static_cast<double>(a[v].depth[p]) - static_cast<double>(b[v].depth[p])) > 0.005 * diagonal;
      const double angle = angle_deg(a[v].normal[p], b[v].normal[p]);
      bent += angle > 10.0;
      angle_sum += angle;
    }
    if (both > 0) {
      const auto nb = static_cast<double>(both);
      ++covered_views;
      depth_sum += static_cast<double>(far) / nb;
      n10_sum += static_cast<double>(bent) / nb;
      mean_sum += angle_sum / nb;
    }

    const std::vector<std::uint8_t> ea = edge_pixels(a[v], res, diagonal), eb = edge_pixels(b[v], res, diagonal);
    const std::size_t na = covered_count(ea), nbe = covered_count(eb);
    if (na == 0 && nbe == 0) {
      f1_sum += 1.0;
    } else {
      const double precision = nbe == 0 ? 0.0 : static_cast<double>(matched(eb, ea, res)) / static_cast<double>(nbe);
      const double recall = na == 0 ? 0.0 : static_cast<double>(matched(ea, eb, res)) / static_cast<double>(na);
      f1_sum += precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
    }
  }
  if (covered_views > 0) {
    const auto c = static_cast<double>(covered_views);
    s.depth_share = depth_sum / c;
    s.n10 = n10_sum / c;
    s.normal_mean_deg = mean_sum / c;
  }
  s.edge_f1 = f1_sum / static_cast<double>(a.size());
  return s;
}

}  // namespace gf::lod
