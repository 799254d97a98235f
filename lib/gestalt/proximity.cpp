// Proximity graph by the symmetric Hausdorff distance (thesis 3.3, eq. 3.1).
#include "gestalt/proximity.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.h"

namespace gf::gestalt {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double distance(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void bounds(const std::vector<Vec3>& pts, Vec3& lo, Vec3& hi) {
  lo = hi = pts.empty() ? Vec3{0, 0, 0} : pts[0];
  for (const Vec3& p : pts)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

// dH(from, to) (eq. 3.1), abandoned as soon as it exceeds `cutoff` (then
// some value > cutoff is returned). Per point the search stops at the first
// point no farther than the running maximum: it cannot raise the maximum
// (Taha and Hanbury, "An efficient algorithm for calculating the exact
// Hausdorff distance", IEEE TPAMI 37(11), 2015).
double directed_capped(const std::vector<Vec3>& from, const PointGrid& to, double cutoff) {
  if (from.empty() || to.empty()) return inf;
  double cmax = 0;
  for (const Vec3& a : from) {
    const double m = to.nearest(a, cmax);
    if (m > cmax) {
      cmax = m;
      if (cmax > cutoff) return cmax;
    }
  }
  return cmax;
}

}  // namespace

// ---- PointGrid -------------------------------------------------------------

PointGrid::PointGrid(const std::vector<Vec3>& points) : points_(points) {
  if (points_.empty()) return;
  Vec3 hi;
  bounds(points_, origin_, hi);
  const double n = static_cast<double>(points_.size());
  Vec3 e{hi[0] - origin_[0], hi[1] - origin_[1], hi[2] - origin_[2]};
  Vec3 s = e;
  std::sort(s.begin(), s.end(), std::greater<>());
  // About two points per cell whether the set is a volume, a sheet or a line.
  cell_ = 1.26 * std::max({std::cbrt(s[0] * s[1] * s[2] / n), std::sqrt(s[0] * s[1] / n), s[0] / n});
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = 1;
  if (!std::isfinite(e[0] + e[1] + e[2])) throw std::invalid_argument("point grid: the points' extent is not finite");
  const double max_cells = 4 * n + 64;
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; ++k) total *= std::floor(e[k] / cell_) + 1;
    if (total <= max_cells) break;
    cell_ *= 1.5;
  }
  for (int k = 0; k < 3; ++k) dims_[k] = static_cast<long long>(std::floor(e[k] / cell_)) + 1;
  const std::size_t cells = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  std::vector<std::uint32_t> cell_index(points_.size());
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    long long c[3];
    cell_of(points_[i], c);
    for (int k = 0; k < 3; ++k) c[k] = std::clamp<long long>(c[k], 0, dims_[k] - 1);
    cell_index[i] = static_cast<std::uint32_t>((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
    ++start_[cell_index[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  sorted_.resize(points_.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i) sorted_[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
}

void PointGrid::cell_of(const Vec3& q, long long c[3]) const {
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<long long>(std::clamp(std::floor((q[k] - origin_[k]) / cell_), -1e9, 1e9));
}

int PointGrid::first_ring(const Vec3& q) const {
  long long c[3];
  cell_of(q, c);
  long long r = 0;
  for (int k = 0; k < 3; ++k) r = std::max({r, -c[k], c[k] - (dims_[k] - 1)});
  return static_cast<int>(std::min<long long>(r, std::numeric_limits<int>::max()));
}

int PointGrid::last_ring(const Vec3& q) const {
  long long c[3];
  cell_of(q, c);
  long long r = 0;
  for (int k = 0; k < 3; ++k) r = std::max({r, c[k], dims_[k] - 1 - c[k]});
  return static_cast<int>(std::min<long long>(r, std::numeric_limits<int>::max()));
}

double PointGrid::nearest(const Vec3& q, double good_enough, std::size_t* index) const {
  // Squared distances, one square root at the end; with good_enough > 0 the
  // rest of a ring is skipped once a point that near is met (the Hausdorff
  // search's early break: Taha & Hanbury 2015).
  double best2 = inf;
  std::size_t best_i = 0;
  const double good2 = good_enough > 0 ? good_enough * good_enough : -1.0;
  bool done = false;
  const int last = last_ring(q);
  for (int r = first_ring(q); r <= last && !done; ++r) {
    visit_ring(q, r, [&](std::size_t i) {
      if (done) return;
      const Vec3& p = points_[i];
      const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < best2 || (d2 == best2 && i < best_i)) {
        best2 = d2, best_i = i;
        done = best2 <= good2;
      }
    });
    const double bound = ring_bound(r);
    if (best2 <= bound * bound) break;
  }
  if (index) *index = best_i;
  return std::sqrt(best2);
}

std::vector<std::size_t> PointGrid::k_nearest(const Vec3& q, std::size_t k, std::size_t skip) const {
  std::priority_queue<std::pair<double, std::size_t>> heap;  // largest (d, index) on top
  const int last = last_ring(q);
  for (int r = first_ring(q); r <= last && k > 0; ++r) {
    visit_ring(q, r, [&](std::size_t i) {
      if (i == skip) return;
      const std::pair<double, std::size_t> item{distance(q, points_[i]), i};
      if (heap.size() < k) {
        heap.push(item);
      } else if (item < heap.top()) {
        heap.pop();
        heap.push(item);
      }
    });
    if (heap.size() == k && heap.top().first <= ring_bound(r)) break;
  }
  std::vector<std::size_t> out(heap.size());
  for (std::size_t i = out.size(); i-- > 0; heap.pop()) out[i] = heap.top().second;
  return out;
}

// ---- distances ---------------------------------------------------------------

double aabb_gap(const Vec3& a_min, const Vec3& a_max, const Vec3& b_min, const Vec3& b_max) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, a_min[k] - b_max[k], b_min[k] - a_max[k]});
    s += g * g;
  }
  return std::sqrt(s);
}

double hausdorff_lower_bound(const Vec3& a_min, const Vec3& a_max, const Vec3& b_min, const Vec3& b_max) {
  double bound = aabb_gap(a_min, a_max, b_min, b_max);
  for (int k = 0; k < 3; ++k) bound = std::max({bound, std::abs(a_min[k] - b_min[k]), std::abs(a_max[k] - b_max[k])});
  return bound;
}

std::vector<Vec3> element_points(const mesh::Element& e, int samples, Rng& rng) {
  std::vector<Vec3> pts = e.positions;  // vertices first: the extremes, so early exits come early
  if (samples > 0) {
    const std::vector<Vec3> s = mesh::surface_samples(e, static_cast<std::size_t>(samples), rng);
    pts.insert(pts.end(), s.begin(), s.end());
  }
  return pts;
}

double directed_hausdorff(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  return directed_capped(from, PointGrid(to), inf);
}

double hausdorff_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

// ---- the graph ----------------------------------------------------------------

std::vector<ProximityEdge> proximity_graph(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                                           const ProximityOptions& options, Rng& rng) {
  const std::size_t n = model.elements.size();
  if (descriptors.size() != n)
    throw InputError("proximity_graph",
                     std::to_string(descriptors.size()) + " descriptors for " + std::to_string(n) + " elements");
  if (options.k < 1) throw InputError("proximity_graph", "k must be at least 1");
  if (options.samples < 0) throw InputError("proximity_graph", "samples must not be negative");

  const std::uint64_t seed = rng.bits();
  std::vector<std::vector<Vec3>> pts(n);
  std::vector<PointGrid> grids(n);
  std::vector<Vec3> lo(n), hi(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      Rng local(derive_seed(seed, static_cast<std::uint64_t>(i)));
      pts[i] = element_points(model.elements[i], options.samples, local);
      grids[i] = PointGrid(pts[i]);
      bounds(pts[i], lo[i], hi[i]);
    }
  });

  // Index of the box centres of the elements that have points.
  std::vector<std::uint32_t> present;
  std::vector<Vec3> centres;
  for (std::size_t i = 0; i < n; ++i)
    if (!pts[i].empty()) {
      present.push_back(static_cast<std::uint32_t>(i));
      centres.push_back({(lo[i][0] + hi[i][0]) / 2, (lo[i][1] + hi[i][1]) / 2, (lo[i][2] + hi[i][2]) / 2});
    }
  const PointGrid centre_grid(centres);
  const std::size_t k =
      std::min<std::size_t>(static_cast<std::size_t>(options.k), present.empty() ? 0 : present.size() - 1);

  using Item = std::pair<double, std::uint32_t>;  // (distance or bound, element id); ties by id
  std::vector<std::vector<Item>> knn(present.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, present.size(), 4), [&](const auto& range) {
    for (std::size_t pi = range.begin(); pi != range.end(); ++pi) {
      const std::uint32_t i = present[pi];
      std::priority_queue<Item> best;                                     // k best so far, worst on top
      std::priority_queue<Item, std::vector<Item>, std::greater<>> todo;  // candidates by lower bound
      auto kth = [&] { return best.size() < k ? Item{inf, 0} : best.top(); };
      const int last = centre_grid.last_ring(centres[pi]);
      bool done = k == 0;
      for (int r = 0; r <= last && !done; ++r) {
        centre_grid.visit_ring(centres[pi], r, [&](std::size_t c) {
          const std::uint32_t j = present[c];
          if (j != i) todo.push({hausdorff_lower_bound(lo[i], hi[i], lo[j], hi[j]), j});
        });
        // Every element beyond ring r has a bound above ring_bound(r).
        const double reach = r == last ? inf : centre_grid.ring_bound(r);
        while (!todo.empty() && todo.top().first <= reach) {
          const Item cand = todo.top();
          todo.pop();
          const Item worst = kth();
          if (cand.first > worst.first) {  // bounds only grow from here
            done = true;
            break;
          }
          const std::uint32_t j = cand.second;
          const double d1 = directed_capped(pts[i], grids[j], worst.first);
          const double d = d1 > worst.first ? d1 : std::max(d1, directed_capped(pts[j], grids[i], worst.first));
          const Item item{d, j};
          if (best.size() < k) {
            best.push(item);
          } else if (item < best.top()) {
            best.pop();
            best.push(item);
          }
        }
        if (!done && best.size() == k && kth().first <= reach) done = true;
      }
      for (; !best.empty(); best.pop()) knn[pi].push_back(best.top());
    }
  });

  std::vector<ProximityEdge> edges;
  for (std::size_t pi = 0; pi < present.size(); ++pi)
    for (const Item& it : knn[pi]) {
      const std::uint32_t i = present[pi], j = it.second;
      edges.push_back({std::min(i, j), std::max(i, j), it.first});
    }
  std::sort(edges.begin(), edges.end(), [](const ProximityEdge& x, const ProximityEdge& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.weight < y.weight;
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const ProximityEdge& x, const ProximityEdge& y) { return x.a == y.a && x.b == y.b; }),
              edges.end());
  return edges;
}

}  // namespace gf::gestalt
