// The proximity graph G of gestalt-group (thesis 3.3, eq. 3.1): every element
// is linked to its k nearest neighbours by the symmetric Hausdorff distance
//   d(pi, pj) = max(dH(pi, pj), dH(pj, pi)),  dH(pi, pj) = max_{v in pi} min_{w in pj} |v - w|,
// in metres. The thesis takes the vertices; here each element is its vertices
// plus `samples` points uniformly on its surface, so that a large planar wall
// with four corner vertices is not judged by its corners alone (a window in
// the middle of a wall is close to the wall's surface, far from its corners).
//
// Cost: neighbours are found through a uniform grid over the elements' box
// centres, visited in order of a lower bound of d (hausdorff_lower_bound);
// each exact distance uses a grid over the other element's points and stops
// early once it exceeds the current k-th best. Never all pairs unless the
// model forces it (every element equally far from every other).
//
// Output: undirected edges a < b, deduplicated (the union of the kNN lists),
// sorted by (a, b). Deterministic for the same model, options and rng state
// (one draw s = rng.bits(); element i's samples come from
// Rng(derive_seed(s, i)) through element_points), whatever the thread count.
// Elements without positions get no edges.
// Bad input: descriptors.size() != elements.size() or k < 1 or samples < 0
// throws InputError.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/rng.h"
#include "mesh/descriptors.h"
#include "mesh/model.h"

namespace gf::gestalt {

using mesh::Vec3;

struct ProximityOptions {
  int k = 6;          // neighbours per element (fewer if the model has fewer elements)
  int samples = 256;  // surface samples per element, added to its vertices
};

struct ProximityEdge {
  std::uint32_t a = 0, b = 0;  // element ids, a < b
  double weight = 0;           // symmetric Hausdorff distance, metres
};

std::vector<ProximityEdge> proximity_graph(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                                           const ProximityOptions& options, Rng& rng);

// Euclidean distance between two axis-aligned boxes (0 if they overlap).
double aabb_gap(const Vec3& a_min, const Vec3& a_max, const Vec3& b_min, const Vec3& b_max);

// A lower bound of the symmetric Hausdorff distance of two point sets with
// these (tight) boxes: the box gap, and per axis the difference of the two
// minima and of the two maxima (the extreme point of one set is that far
// from every point of the other).
double hausdorff_lower_bound(const Vec3& a_min, const Vec3& a_max, const Vec3& b_min, const Vec3& b_max);

// The point set an element is measured by: its vertices, then `samples`
// surface samples (mesh::surface_samples).
std::vector<Vec3> element_points(const mesh::Element& e, int samples, Rng& rng);

// Exact Hausdorff distances of point sets (eq. 3.1), metres; infinity if
// either set is empty.
double directed_hausdorff(const std::vector<Vec3>& from, const std::vector<Vec3>& to);
double hausdorff_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

// Uniform grid over a point set for nearest-point queries, visited in rings
// of cells (Chebyshev distance in cells) around the query.
class PointGrid {
 public:
  PointGrid() = default;
  explicit PointGrid(const std::vector<Vec3>& points);

  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }
  const Vec3& point(std::size_t i) const { return points_[i]; }  // in the order given

  // Distance to the nearest point; stops as soon as a point at most
  // `good_enough` away is found (then returns that distance, not the
  // minimum). `index` receives the point's position in the input order.
  double nearest(const Vec3& q, double good_enough = 0, std::size_t* index = nullptr) const;

  // The k nearest points (input indices), nearest first, ties by index;
  // `skip` (an input index) is left out.
  std::vector<std::size_t> k_nearest(const Vec3& q, std::size_t k,
                                     std::size_t skip = static_cast<std::size_t>(-1)) const;

  // Ring traversal for callers with their own bounds: visit(r, f) calls
  // f(input index) for every point in cells exactly r rings from q's cell;
  // every point beyond ring r is more than ring_bound(r) away from q (in
  // every norm); rings before first_ring(q) (the query's distance in cells
  // from the grid's box) and past last_ring(q) are empty.
  template <class F>
  void visit_ring(const Vec3& q, int r, F&& f) const;
  double ring_bound(int r) const { return r * cell_; }
  int first_ring(const Vec3& q) const;
  int last_ring(const Vec3& q) const;

 private:
  void cell_of(const Vec3& q, long long c[3]) const;
  std::vector<Vec3> points_;           // input order
  std::vector<std::uint32_t> sorted_;  // input indices grouped by cell
  std::vector<std::uint32_t> start_;   // cell -> first position in sorted_ (size cells + 1)
  Vec3 origin_{0, 0, 0};
  double cell_ = 1;
  long long dims_[3] = {1, 1, 1};
};

template <class F>
void PointGrid::visit_ring(const Vec3& q, int r, F&& f) const {
  if (points_.empty()) return;
  long long c[3];
  cell_of(q, c);
  auto lo = [&](int k) { return std::max<long long>(0, c[k] - r); };
  auto hi = [&](int k) { return std::min<long long>(dims_[k] - 1, c[k] + r); };
  auto visit_cell = [&](long long x, long long y, long long z) {
    const std::size_t cell = static_cast<std::size_t>((z * dims_[1] + y) * dims_[0] + x);
    for (std::uint32_t i = start_[cell]; i < start_[cell + 1]; ++i) f(static_cast<std::size_t>(sorted_[i]));
  };
  for (long long x = lo(0); x <= hi(0); ++x)
    for (long long y = lo(1); y <= hi(1); ++y) {
      const bool shell = std::abs(x - c[0]) == r || std::abs(y - c[1]) == r;
      if (shell) {
        for (long long z = lo(2); z <= hi(2); ++z) visit_cell(x, y, z);
      } else {
        if (c[2] - r >= 0 && c[2] - r < dims_[2]) visit_cell(x, y, c[2] - r);
        if (r > 0 && c[2] + r >= 0 && c[2] + r < dims_[2]) visit_cell(x, y, c[2] + r);
      }
    }
}

}  // namespace gf::gestalt
