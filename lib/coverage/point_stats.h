// Second-order and nearest-neighbour statistics of a planar point pattern
// (plant positions, generated or surveyed) observed in a window (a lot): the
// numbers and curves that show whether a generated pattern looks like a real
// one.
//
// Units: metres for distances and r, square metres for area, points per
// square metre for intensity; g, R and the CDF are dimensionless; K is m^2.
//
// Estimators (citations and equations in point_stats.cpp):
//   - intensity n / area; the squared intensity in K and g is the unbiased
//     n (n - 1) / area^2 (exact for a Poisson pattern, Illian et al. 2008).
//   - K(r) and L(r) = sqrt(K / pi) with Ripley's isotropic edge correction:
//     an ordered pair (x, y) at distance d is weighted by e = 1 / f(x, d), f
//     the fraction of the circle of radius d about x that lies inside the
//     window, found by intersecting the circle with every window edge. f = 1
//     without any work while d is below x's distance b to the boundary; for
//     points nearer the boundary than the search radius, f is computed
//     exactly at 64 radii from b outwards (spaced in sqrt(d - b)) and
//     interpolated, within 0.1 % of the exact estimate in the tests. Weights
//     are capped at 100 (spatstat's cap) so that a pair at a sliver of the
//     window cannot dominate. K(r) counts pairs with d < r.
//   - g(r): Epanechnikov kernel estimate with the same isotropic weights,
//     divisor d (the pair distance, not r) and the kernel reflected at r = 0,
//     so it is unbiased for a Poisson pattern down to r = 0. Pair distances
//     are gathered as moments (sum e/d, e, e d) in fine distance bins (at
//     least 8 per bandwidth), which gives the kernel sum exactly for fine bins
//     inside the kernel's support and at the bin's mean distance for the two
//     it cuts.
//   - nearest-neighbour distances to the nearest other point in the window
//     (no edge correction: the raw sample), their mean, the empirical CDF G
//     on the r grid, and the Clark-Evans index R = mean NN / E with
//     E = 0.5 sqrt(A / n) + (0.0514 + 0.041 / sqrt(n)) P / n (Donnelly 1978,
//     P the perimeter of every ring, holes included) and without the edge
//     term (clark_evans_naive). R ~ 1 for complete spatial randomness,
//     R > 1 for regular (Poisson-disk) and R < 1 for clustered patterns.
//
// Pair searches use a uniform grid (cells of about a third of the search
// radius r_max + bandwidth), each unordered pair once: the work is about
// n / 2 * (expected neighbours within that radius), never all pairs, plus
// n * (window edges) for boundary distances and 64 circle-window
// intersections per point near the boundary. The default r_max is capped at
// 10 / sqrt(intensity), i.e. about 314 expected neighbours per point; an
// explicit r_max is honoured as given (its cost grows with r_max^2).
// Nearest neighbours use a finer grid (about 4 points a cell).
// Results do not depend on the number of threads (fixed chunks reduced in
// order).
//
// Work limit: about kMaxPointStatsWork pairs within r_max + bandwidth (n^2 / 2
// times the share of the window a search disc covers) or point-to-edge
// distances (n times the window's edges); beyond it (e.g. a huge explicit
// r_max over many points) the call is refused before any work.
//
// Bad input (InputError): more work than the limit above, an empty window
// or one of zero area, a non-finite point, fewer than 2 points inside the
// window, r_max < 0, bins outside [1, 10000], bandwidth < 0, or non-finite
// options. Points outside the
// window (even-odd rule; points exactly on an edge may go either way) are
// ignored and counted in PointStats::outside: surveyed trees a little over
// a lot line are common and must not fail a run.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"

namespace gf::coverage {

inline constexpr double kMaxPointStatsWork = 1.0e10;

struct PointStatsOptions {
  double r_max =
      0.0;        // metres; 0 = a quarter of the window's shorter bounding-box side, capped at 10 / sqrt(intensity)
  int bins = 50;  // radial bins of g, K, L and the NN CDF on (0, r_max]
  double bandwidth = 0.0;  // pcf kernel half-width (Epanechnikov), metres; 0 = Stoyan's rule 0.15 / sqrt(intensity)
};

struct PointStats {
  std::size_t n = 0;        // points inside the window (the ones used)
  std::size_t outside = 0;  // points given but outside the window, ignored
  double area = 0.0;        // m^2
  double perimeter = 0.0;   // m, all rings
  double intensity = 0.0;   // n / area, points per m^2
  double r_max = 0.0;       // m, the r range actually used
  double bandwidth = 0.0;   // m, the kernel half-width actually used

  std::vector<double> r;       // bin centres (k + 0.5) * r_max / bins, m
  std::vector<double> pcf;     // g(r), edge-corrected
  std::vector<double> K;       // Ripley's K(r), edge-corrected, m^2
  std::vector<double> L;       // L(r) = sqrt(K(r) / pi), m
  std::vector<double> nn_cdf;  // G(r): fraction of points whose NN distance is <= r (no edge correction)

  std::vector<double> nn_distance;  // sorted nearest-neighbour distances, m (size n)
  double nn_mean = 0.0;             // m
  double nn_expected = 0.0;         // Donnelly's expected mean NN distance for CSR in this window, m
  double clark_evans = 0.0;         // nn_mean / nn_expected
  double clark_evans_naive = 0.0;   // nn_mean / (0.5 sqrt(area / n)), no edge correction
};

// Statistics of `points` observed in `window` (a polygon with holes, e.g. a
// lot, or several); see the top of this file for estimators and errors.
PointStats point_stats(const std::vector<geo::Vec2>& points, const geo::MultiPolygon& window,
                       const PointStatsOptions& options = {});

// All fields; keys sorted (nlohmann's object), arrays in r order.
nlohmann::json to_json(const PointStats& stats);

// Comparison of two patterns (e.g. real vs generated):
//   pcf_l2: root-mean-square difference of the two g curves over the common
//           r range [max of first bin centres, min of last bin centres],
//           both linearly interpolated on 256 points (dimensionless; the L2
//           distance divided by sqrt of the range length, so that it does not
//           grow with r_max).
//   nn_ks:  two-sample Kolmogorov-Smirnov distance sup |F_a - F_b| between the
//           NN distance samples, in [0, 1].
// InputError if either pattern has no curve or the r ranges do not overlap.
struct PatternDistance {
  double pcf_l2 = 0.0;
  double nn_ks = 0.0;
};
PatternDistance pattern_distance(const PointStats& a, const PointStats& b);

// A PNG (bytes): g(r), L(r) - r and the NN-distance CDF side by side, each
// with its CSR reference (g = 1, L - r = 0, G = 1 - exp(-intensity pi r^2) of
// the first pattern), the patterns overlaid in distinct colours with a
// legend, axes with tick labels. One label per pattern (InputError
// otherwise, or when `patterns` is empty or holds a null).
std::string plot_point_stats(const std::vector<const PointStats*>& patterns, const std::vector<std::string>& labels);

// Building block, exposed for tests: the fraction (0..1) of the circle of
// radius `radius` about `centre` that lies inside `window` (even-odd rule).
double circle_fraction_inside(const geo::MultiPolygon& window, geo::Vec2 centre, double radius);

}  // namespace gf::coverage
