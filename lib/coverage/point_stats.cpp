// Point-pattern statistics: K, L, g, nearest-neighbour distances, Clark-Evans.
//
// References:
//   [R77]  Ripley, B. D. (1977) Modelling spatial patterns. JRSS B 39, 172-212
//          (isotropic edge correction, eq. 13 there).
//   [I08]  Illian, Penttinen, Stoyan, Stoyan (2008) Statistical Analysis and
//          Modelling of Spatial Point Patterns. Wiley. Sec. 4.3.
//   [SS94] Stoyan, D. and Stoyan, H. (1994) Fractals, Random Shapes and Point
//          Fields. Wiley (Epanechnikov kernel, bandwidth c / sqrt(lambda), c = 0.15).
//   [G07]  Guan, Y. (2007) A least-squares cross-validation bandwidth selection
//          approach in pair correlation function estimations. Stat. Prob.
//          Letters 77 (divisor d instead of r).
//   [CE54] Clark, P. J. and Evans, F. C. (1954) Distance to nearest neighbor as a
//          measure of spatial relationships in populations. Ecology 35, 445-453.
//   [D78]  Donnelly, K. (1978) Simulations to determine the variance and edge
//          effect of total nearest neighbour distance. In Hodder (ed.),
//          Simulation Methods in Archaeology, 91-95.
#include "coverage/point_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include <tbb/parallel_for.h>

#include "core/error.h"

namespace gf::coverage {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMaxWeight = 100.0;           // isotropic weight cap (spatstat's edge.Ripley maxweight)
constexpr int kWeightTable = 64;               // radii per boundary point at which f(x, d) is computed exactly
constexpr std::size_t kChunk = 1024;           // points per work chunk (at least)
constexpr double kDefaultRmaxSpacings = 10.0;  // default r_max cap, in units of 1 / sqrt(intensity)

struct Segment {
  geo::Vec2 a, b;
};

std::vector<Segment> window_edges(const geo::MultiPolygon& window) {
  std::vector<Segment> edges;
  geo::for_each_edge(window, [&](geo::Vec2 a, geo::Vec2 b) { edges.push_back({a, b}); });
  return edges;
}

// Fraction of the circle (c, r) inside the window: the angles where the
// circle meets an edge split it into arcs; each arc is in or out as a whole,
// decided by testing its midpoint. Duplicate angles (at vertices) only add
// empty arcs, tangencies an arc on the same side, so no special cases.
double circle_fraction(const geo::MultiPolygon& window, const std::vector<Segment>& edges, geo::Vec2 c, double r,
                       std::vector<double>& angles) {
  angles.clear();
  const double r2 = r * r;
  for (const Segment& e : edges) {
    const geo::Vec2 d = e.b - e.a, f = e.a - c;
    // Cheap rejections: the segment's box misses the circle's box, or the
    // segment lies inside the circle.
    if (std::max(e.a.x, e.b.x) < c.x - r || std::min(e.a.x, e.b.x) > c.x + r || std::max(e.a.y, e.b.y) < c.y - r ||
        std::min(e.a.y, e.b.y) > c.y + r)
      continue;
    const double qa = geo::dot(d, d);
    if (qa <= 0.0) continue;
    const double qb = 2.0 * geo::dot(f, d), qc = geo::dot(f, f) - r2;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) continue;
    const double s = std::sqrt(disc);
    for (double t : {(-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)}) {
      if (t < 0.0 || t > 1.0) continue;
      const geo::Vec2 p = e.a + d * t;
      angles.push_back(std::atan2(p.y - c.y, p.x - c.x));
    }
  }
  if (angles.empty()) return geo::contains(window, {c.x + r, c.y}) ? 1.0 : 0.0;
  std::sort(angles.begin(), angles.end());
  double inside = 0.0;
  const std::size_t k = angles.size();
  for (std::size_t i = 0; i < k; ++i) {
    const double a0 = angles[i], a1 = i + 1 < k ? angles[i + 1] : angles[0] + 2.0 * kPi;
    const double span = a1 - a0;
    if (span <= 1e-12) continue;
    const double mid = a0 + 0.5 * span;
    if (geo::contains(window, {c.x + r * std::cos(mid), c.y + r * std::sin(mid)})) inside += span;
  }
  return std::clamp(inside / (2.0 * kPi), 0.0, 1.0);
}

// Points sorted by grid cell (counting sort), for cache-friendly neighbour scans.
struct Grid {
  geo::Box box;
  double cell = 1.0;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> start;  // nx * ny + 1
  std::vector<double> x, y;

  int cx(double v) const { return std::clamp(static_cast<int>((v - box.min.x) / cell), 0, nx - 1); }
  int cy(double v) const { return std::clamp(static_cast<int>((v - box.min.y) / cell), 0, ny - 1); }

  Grid(const std::vector<geo::Vec2>& pts, const geo::Box& b, double c) : box(b), cell(c) {
    nx = std::max(1, static_cast<int>(std::ceil(box.width() / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(box.height() / cell)));
    const std::size_t nc = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    start.assign(nc + 1, 0);
    std::vector<std::uint32_t> id(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      id[i] = static_cast<std::uint32_t>(cy(pts[i].y) * nx + cx(pts[i].x));
      ++start[id[i] + 1];
    }
    for (std::size_t k = 0; k < nc; ++k) start[k + 1] += start[k];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    x.resize(pts.size());
    y.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::uint32_t at = fill[id[i]]++;
      x[at] = pts[i].x;
      y[at] = pts[i].y;
    }
  }

  // Distance from (px, py) to the nearest other point, by rings of cells.
  double nearest(std::size_t self, double px, double py) const {
    const int ix = cx(px), iy = cy(py);
    double best = std::numeric_limits<double>::infinity();
    const int rings = std::max(nx, ny);
    for (int k = 0; k <= rings; ++k) {
      for (int jy = iy - k; jy <= iy + k; ++jy) {
        if (jy < 0 || jy >= ny) continue;
        const bool edge_row = jy == iy - k || jy == iy + k;
        for (int jx = ix - k; jx <= ix + k; jx += (edge_row ? 1 : 2 * k)) {
          if (jx >= 0 && jx < nx) {
            const std::size_t cell_id = static_cast<std::size_t>(jy) * nx + jx;
            for (std::uint32_t j = start[cell_id]; j < start[cell_id + 1]; ++j) {
              if (j == self) continue;
              const double dx = x[j] - px, dy = y[j] - py;
              best = std::min(best, dx * dx + dy * dy);
            }
          }
          if (k == 0) break;
        }
      }
      // Unvisited points lie in rings > k, at least k cells away.
      if (best <= (k * cell) * (k * cell)) break;
    }
    return std::sqrt(best);
  }
};

// Moments of the pair distances d in fine distance bins, with the edge
// weight e of each pair: sum e / d, sum e, sum e d. The Epanechnikov kernel
// is a quadratic in d, so these give its sum over a fine bin exactly.
struct Moments {
  std::vector<double> inv, zero, one;
  explicit Moments(std::size_t size) : inv(size, 0.0), zero(size, 0.0), one(size, 0.0) {}
  void add(const Moments& m) {
    for (std::size_t k = 0; k < inv.size(); ++k) {
      inv[k] += m.inv[k];
      zero[k] += m.zero[k];
      one[k] += m.one[k];
    }
  }
};

void validate(const std::vector<geo::Vec2>& points, const geo::MultiPolygon& window, const PointStatsOptions& o) {
  if (window.empty()) throw InputError("point_stats", "the window is empty");
  if (!(std::isfinite(o.r_max) && o.r_max >= 0.0))
    throw InputError("point_stats", "r_max must be a finite number >= 0 (0 = default)");
  if (o.bins < 1 || o.bins > 10000) throw InputError("point_stats", "bins must be in [1, 10000]");
  if (!(std::isfinite(o.bandwidth) && o.bandwidth >= 0.0))
    throw InputError("point_stats", "bandwidth must be a finite number >= 0 (0 = default)");
  for (const geo::Vec2& p : points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError("point_stats", "a point has a non-finite coordinate");
}

}  // namespace

double circle_fraction_inside(const geo::MultiPolygon& window, geo::Vec2 centre, double radius) {
  if (!(radius > 0.0)) return geo::contains(window, centre) ? 1.0 : 0.0;
  std::vector<double> angles;
  return circle_fraction(window, window_edges(window), centre, radius, angles);
}

PointStats point_stats(const std::vector<geo::Vec2>& points, const geo::MultiPolygon& window,
                       const PointStatsOptions& options) {
  validate(points, window, options);
  PointStats s;
  s.area = geo::area(window);
  if (!(s.area > 0.0) || !std::isfinite(s.area)) throw InputError("point_stats", "the window has no area");
  const std::vector<Segment> edges = window_edges(window);
  for (const Segment& e : edges) s.perimeter += geo::distance(e.a, e.b);

  const geo::Box box = geo::bounds(window);
  std::vector<geo::Vec2> inside;
  inside.reserve(points.size());
  for (const geo::Vec2& p : points)
    if (box.contains(p) && geo::contains(window, p)) inside.push_back(p);
  s.outside = points.size() - inside.size();
  s.n = inside.size();
  if (s.n < 2) throw InputError("point_stats", "fewer than 2 points inside the window");
  if (s.n > std::numeric_limits<std::uint32_t>::max() - 1) throw InputError("point_stats", "too many points");
  const double n = static_cast<double>(s.n);
  s.intensity = n / s.area;
  const double spacing = 1.0 / std::sqrt(s.intensity);

  s.r_max = options.r_max > 0.0 ? options.r_max
                                : std::min(0.25 * std::min(box.width(), box.height()), kDefaultRmaxSpacings * spacing);
  s.bandwidth = options.bandwidth > 0.0 ? options.bandwidth : 0.15 * spacing;  // [SS94]
  const int bins = options.bins;
  const double dr = s.r_max / bins;
  const double h = s.bandwidth;
  // Pairs up to r_max + h still reach the kernel at the last bin centres.
  const double r_search = s.r_max + h, r_search2 = r_search * r_search;
  // The work, estimated before any of it is done: the pairs within the
  // search radius (a Poisson pattern's count) and the boundary distances.
  const double pairs = 0.5 * n * (n - 1.0) * std::min(1.0, kPi * r_search2 / s.area);
  if (!(pairs <= kMaxPointStatsWork) || !(n * static_cast<double>(edges.size()) <= kMaxPointStatsWork)) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "about %.3g point pairs within %g m and %.3g point-edge distances: more than the limit of %.3g "
                  "(give a smaller r_max, or fewer points or lots)",
                  pairs, r_search, n * static_cast<double>(edges.size()), kMaxPointStatsWork);
    throw InputError("point_stats", buf);
  }

  // Pair grid: cells of a fraction of the search radius holding about ten
  // points each, but never many more cells than points (a large, sparse window).
  const double min_cell = std::sqrt(box.width() * box.height() / (4.0 * n + 16.0));
  const Grid grid(inside, box, std::max(r_search / std::max(1.0, std::floor(r_search / (3.0 * spacing))), min_cell));
  const double cell = grid.cell;
  const int reach = static_cast<int>(std::ceil(r_search / cell));
  // Fine distance bins: an even number per r bin, so that bin centres are
  // fine-bin edges (K is exact), and at least about 8 per kernel half-width.
  const int sub = std::clamp(2 * static_cast<int>(std::ceil(4.0 * dr / h)), 2, 64);
  const double fine = dr / sub, inv_fine = 1.0 / fine;
  const std::size_t fine_bins = static_cast<std::size_t>(std::ceil(r_search * inv_fine)) + 2;
  const double divisor_floor = 0.01 * h;  // coincident points: finite, large g near 0

  // Work in chunks of a size fixed by the input (not the thread count), each
  // with its own sums, reduced in order; chunks grow so that their sums stay
  // within about 64 MiB together.
  const std::size_t max_chunks = std::max<std::size_t>(1, (std::size_t{64} << 20) / (3 * sizeof(double) * fine_bins));
  const std::size_t chunk_size = std::max(kChunk, (s.n + max_chunks - 1) / max_chunks);
  const std::size_t chunks = (s.n + chunk_size - 1) / chunk_size;
  auto for_chunks = [&](auto&& body) {
    tbb::parallel_for(std::size_t{0}, chunks,
                      [&](std::size_t c) { body(c, c * chunk_size, std::min(s.n, (c + 1) * chunk_size)); });
  };

  // Isotropic weights [R77] eq. 13: e(x, d) = 1 / f(x, d), f = 1 up to the
  // boundary distance b(x). Points with b < r_search get a table of e at
  // radii b + (r_search - b) (k / T)^2, interpolated linearly in
  // sqrt(d - b): f falls like 1 - sqrt(2 (d - b) / b) / pi just beyond b,
  // which this spacing follows. e is capped at kMaxWeight.
  constexpr std::size_t kStride = kWeightTable + 1;
  std::vector<double> boundary(s.n), inv_span(s.n, 0.0);
  for_chunks([&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      double b = std::numeric_limits<double>::infinity();
      for (const Segment& e : edges) b = std::min(b, geo::distance_to_segment({grid.x[i], grid.y[i]}, e.a, e.b));
      boundary[i] = b;
      if (b < r_search) inv_span[i] = 1.0 / (r_search - b);
    }
  });
  std::vector<std::size_t> table_of(s.n, 0);
  std::size_t tables = 0;
  for (std::size_t i = 0; i < s.n; ++i)
    if (boundary[i] < r_search) table_of[i] = kStride * tables++;
  std::vector<double> edge_weight(kStride * tables, 1.0);
  for_chunks([&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<double> angles;
    for (std::size_t i = begin; i < end; ++i) {
      if (!(boundary[i] < r_search)) continue;
      const double b = boundary[i];
      for (std::size_t k = 1; k < kStride; ++k) {
        const double t = static_cast<double>(k) / kWeightTable;
        const double f = circle_fraction(window, edges, {grid.x[i], grid.y[i]}, b + (r_search - b) * t * t, angles);
        edge_weight[table_of[i] + k] = 1.0 / std::max(f, 1.0 / kMaxWeight);
      }
    }
  });
  auto weight = [&](std::size_t i, double d) {
    if (d <= boundary[i]) return 1.0;
    const double* e = edge_weight.data() + table_of[i];
    const double u = std::sqrt((d - boundary[i]) * inv_span[i]) * kWeightTable;
    const int k = std::min(static_cast<int>(u), kWeightTable - 1);
    return e[k] + (e[k + 1] - e[k]) * std::min(u - k, 1.0);
  };

  // Each unordered pair once, with both ordered weights e(x, d) + e(y, d).
  std::vector<Moments> sums(chunks, Moments(0));
  for_chunks([&](std::size_t chunk, std::size_t begin, std::size_t end) {
    Moments m(fine_bins);
    double* const inv = m.inv.data();
    double* const zero = m.zero.data();
    double* const one = m.one.data();
    for (std::size_t i = begin; i < end; ++i) {
      const double px = grid.x[i], py = grid.y[i];
      const int ix = grid.cx(px), iy = grid.cy(py);
      // The forward half of the neighbourhood: later cells, and later points of this cell.
      for (int jy = iy; jy <= std::min(grid.ny - 1, iy + reach); ++jy) {
        const double y0 = grid.box.min.y + jy * cell;
        const double gy = py < y0 ? y0 - py : (py > y0 + cell ? py - y0 - cell : 0.0);
        for (int jx = jy == iy ? ix : std::max(0, ix - reach); jx <= std::min(grid.nx - 1, ix + reach); ++jx) {
          const double x0 = grid.box.min.x + jx * cell;
          const double gx = px < x0 ? x0 - px : (px > x0 + cell ? px - x0 - cell : 0.0);
          if (gx * gx + gy * gy > r_search2) continue;
          const std::size_t cell_id = static_cast<std::size_t>(jy) * grid.nx + jx;
          const std::size_t first = jy == iy && jx == ix ? i + 1 : grid.start[cell_id];
          for (std::size_t j = first; j < grid.start[cell_id + 1]; ++j) {
            const double dx = grid.x[j] - px, dy = grid.y[j] - py;
            const double d2 = dx * dx + dy * dy;
            if (d2 >= r_search2) continue;
            const double d = std::sqrt(d2);
            const double e = weight(i, d) + weight(j, d);
            const std::size_t k = static_cast<std::size_t>(d * inv_fine);
            inv[k] += e / std::max(d, divisor_floor);
            zero[k] += e;
            one[k] += e * d;
          }
        }
      }
    }
    sums[chunk] = std::move(m);
  });
  Moments total(fine_bins);
  for (const Moments& m : sums) total.add(m);

  // g: Epanechnikov kernel k_h(r - d) = 3 / (4 h) (1 - (r - d)^2 / h^2)
  // [SS94], divisor d instead of r [G07], plus the reflection k_h(r + d)
  // that returns the kernel mass cut off at r = 0 [I08, 4.3.5]. A fine bin
  // wholly inside the kernel's support is summed exactly from its moments;
  // one cut by the support's ends counts at its mean distance.
  s.r.resize(bins);
  std::vector<double> kernel_sum(bins, 0.0);
  const double h2 = h * h;
  for (int q = 0; q < bins; ++q) {
    const double r = (q + 0.5) * dr;
    s.r[q] = r;
    auto add = [&](double lo, double hi, double sign) {  // fine bins meeting (lo, hi); sign -1 reflects
      const std::size_t k0 = static_cast<std::size_t>(std::max(0.0, std::floor(lo * inv_fine)));
      const std::size_t k1 = std::min(fine_bins - 1, static_cast<std::size_t>(std::max(0.0, std::ceil(hi * inv_fine))));
      for (std::size_t k = k0; k < k1; ++k) {
        if (total.inv[k] == 0.0) continue;
        if (k * fine >= lo && (k + 1) * fine <= hi) {
          kernel_sum[q] += (1.0 - r * r / h2) * total.inv[k] + sign * 2.0 * r / h2 * total.zero[k] - total.one[k] / h2;
        } else {
          const double u = (r - sign * total.zero[k] / total.inv[k]) / h;
          kernel_sum[q] += total.inv[k] * std::max(0.0, 1.0 - u * u);
        }
      }
    };
    add(r - h, r + h, 1.0);
    if (r < h) add(0.0, h - r, -1.0);
  }

  // Nearest neighbours on a finer grid (about four points a cell).
  const Grid nn_grid(inside, box, std::max(2.0 * spacing, min_cell));
  std::vector<double> nn(s.n);
  for_chunks([&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) nn[i] = nn_grid.nearest(i, nn_grid.x[i], nn_grid.y[i]);
  });

  // [I08] eq. 4.3.29 (K) and 4.3.31 (g), lambda^2 estimated by n (n - 1) / A^2.
  const double pair_norm = s.area / (n * (n - 1.0));
  s.K.resize(bins);
  s.L.resize(bins);
  s.pcf.resize(bins);
  double cumulative = 0.0;
  std::size_t k = 0;
  for (int q = 0; q < bins; ++q) {
    // Pairs closer than r_q: the fine bins below it (r_q is a fine-bin edge).
    for (const std::size_t below = static_cast<std::size_t>(q) * sub + sub / 2; k < below; ++k)
      cumulative += total.zero[k];
    s.K[q] = pair_norm * cumulative;
    s.L[q] = std::sqrt(s.K[q] / kPi);
    s.pcf[q] = pair_norm * kernel_sum[q] * 0.75 / h / (2.0 * kPi);
  }

  std::sort(nn.begin(), nn.end());
  double nn_sum = 0.0;
  for (double d : nn) nn_sum += d;
  s.nn_mean = nn_sum / n;
  s.nn_cdf.resize(bins);
  for (int q = 0; q < bins; ++q)
    s.nn_cdf[q] = static_cast<double>(std::upper_bound(nn.begin(), nn.end(), s.r[q]) - nn.begin()) / n;
  s.nn_distance = std::move(nn);

  // [CE54] eq. 1 (E = 0.5 / sqrt(lambda)); [D78] boundary term with the perimeter.
  const double expected_naive = 0.5 * std::sqrt(s.area / n);
  s.nn_expected = expected_naive + (0.0514 + 0.041 / std::sqrt(n)) * s.perimeter / n;
  s.clark_evans = s.nn_mean / s.nn_expected;
  s.clark_evans_naive = s.nn_mean / expected_naive;
  return s;
}

nlohmann::json to_json(const PointStats& s) {
  nlohmann::json j;
  j["n"] = s.n;
  j["outside"] = s.outside;
  j["area"] = s.area;
  j["perimeter"] = s.perimeter;
  j["intensity"] = s.intensity;
  j["r_max"] = s.r_max;
  j["bandwidth"] = s.bandwidth;
  j["r"] = s.r;
  j["pcf"] = s.pcf;
  j["K"] = s.K;
  j["L"] = s.L;
  j["nn_cdf"] = s.nn_cdf;
  j["nn_distance"] = s.nn_distance;
  j["nn_mean"] = s.nn_mean;
  j["nn_expected"] = s.nn_expected;
  j["clark_evans"] = s.clark_evans;
  j["clark_evans_naive"] = s.clark_evans_naive;
  return j;
}

namespace {

// Piecewise-linear value of (xs, ys) at x, clamped to the ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + t * (ys[k] - ys[k - 1]);
}

}  // namespace

PatternDistance pattern_distance(const PointStats& a, const PointStats& b) {
  if (a.r.empty() || b.r.empty() || a.pcf.size() != a.r.size() || b.pcf.size() != b.r.size())
    throw InputError("pattern_distance", "a pattern has no pcf curve");
  if (a.nn_distance.empty() || b.nn_distance.empty())
    throw InputError("pattern_distance", "a pattern has no nearest-neighbour distances");
  const double lo = std::max(a.r.front(), b.r.front()), hi = std::min(a.r.back(), b.r.back());
  if (!(hi >= lo)) throw InputError("pattern_distance", "the r ranges of the two patterns do not overlap");

  PatternDistance out;
  constexpr int kSamples = 256;
  double sum = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double r = lo + (hi - lo) * k / (kSamples - 1);
    const double d = interpolate(a.r, a.pcf, r) - interpolate(b.r, b.pcf, r);
    sum += d * d;
  }
  out.pcf_l2 = std::sqrt(sum / kSamples);

  // Two-sample KS on sorted samples: step both CDFs past each distinct value.
  const std::vector<double>& x = a.nn_distance;
  const std::vector<double>& y = b.nn_distance;
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  std::size_t i = 0, j = 0;
  while (i < x.size() && j < y.size()) {
    const double v = std::min(x[i], y[j]);
    while (i < x.size() && x[i] <= v) ++i;
    while (j < y.size() && y[j] <= v) ++j;
    out.nn_ks = std::max(out.nn_ks, std::abs(i / nx - j / ny));
  }
  return out;
}

}  // namespace gf::coverage
