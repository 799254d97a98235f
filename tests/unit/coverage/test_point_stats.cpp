#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "core/error.h"
#include "core/rng.h"
#include "coverage/point_stats.h"

namespace {

using gf::geo::MultiPolygon;
using gf::geo::Polygon;
using gf::geo::Ring;
using gf::geo::Vec2;
using namespace gf::coverage;

constexpr double kPi = 3.14159265358979323846;

Ring rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

MultiPolygon rectangle_window() { return {Polygon{rect(0, 0, 200, 100), {}}}; }

// An L (200 x 60 foot, 80 x 80 upright) with a 30 x 20 hole: 17800 m^2.
MultiPolygon l_window() {
  const Ring outer = {{0, 0}, {200, 0}, {200, 60}, {80, 60}, {80, 140}, {0, 140}};
  return {Polygon{outer, {rect(20, 20, 50, 40)}}};
}

std::vector<Vec2> uniform(const MultiPolygon& window, std::size_t n, std::uint64_t seed) {
  gf::Rng rng(seed);
  const gf::geo::Box box = gf::geo::bounds(window);
  std::vector<Vec2> pts;
  while (pts.size() < n) {
    const Vec2 p{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
    if (gf::geo::contains(window, p)) pts.push_back(p);
  }
  return pts;
}

// Dart throwing (random sequential adsorption) with minimum distance d,
// checked on a grid of cell d.
std::vector<Vec2> hard_core(const MultiPolygon& window, double d, int darts, std::uint64_t seed) {
  gf::Rng rng(seed);
  const gf::geo::Box box = gf::geo::bounds(window);
  const int nx = static_cast<int>(std::ceil(box.width() / d)), ny = static_cast<int>(std::ceil(box.height() / d));
  std::vector<std::vector<Vec2>> cells(static_cast<std::size_t>(nx * ny));
  std::vector<Vec2> pts;
  for (int k = 0; k < darts; ++k) {
    const Vec2 p{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
    if (!gf::geo::contains(window, p)) continue;
    const int cx = std::min(nx - 1, static_cast<int>((p.x - box.min.x) / d));
    const int cy = std::min(ny - 1, static_cast<int>((p.y - box.min.y) / d));
    bool ok = true;
    for (int jy = std::max(0, cy - 1); ok && jy <= std::min(ny - 1, cy + 1); ++jy)
      for (int jx = std::max(0, cx - 1); ok && jx <= std::min(nx - 1, cx + 1); ++jx)
        for (const Vec2& q : cells[static_cast<std::size_t>(jy * nx + jx)])
          if (gf::geo::distance(p, q) < d) ok = false;
    if (!ok) continue;
    cells[static_cast<std::size_t>(cy * nx + cx)].push_back(p);
    pts.push_back(p);
  }
  return pts;
}

// Thomas process: parents uniform over the window's box grown by 4 sigma,
// `per_parent` Gaussian offspring each; offspring outside the window dropped.
std::vector<Vec2> thomas(const MultiPolygon& window, int parents, int per_parent, double sigma, std::uint64_t seed) {
  gf::Rng rng(seed);
  const gf::geo::Box box = gf::geo::bounds(window).inflated(4 * sigma);
  std::vector<Vec2> pts;
  for (int k = 0; k < parents; ++k) {
    const Vec2 c{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
    for (int j = 0; j < per_parent; ++j) {
      const Vec2 p{c.x + sigma * rng.normal(), c.y + sigma * rng.normal()};
      if (gf::geo::contains(window, p)) pts.push_back(p);
    }
  }
  return pts;
}

// Mean of `values` over bin centres in [lo, hi].
double mean_over(const PointStats& s, const std::vector<double>& values, double lo, double hi) {
  double sum = 0;
  int count = 0;
  for (std::size_t q = 0; q < s.r.size(); ++q)
    if (s.r[q] >= lo && s.r[q] <= hi) {
      sum += values[q];
      ++count;
    }
  return count ? sum / count : NAN;
}

void expect_complete_spatial_randomness(const PointStats& s) {
  EXPECT_NEAR(mean_over(s, s.pcf, 2, 20), 1.0, 0.1);
  for (std::size_t q = 0; q < s.r.size(); ++q)
    if (s.r[q] >= 2 && s.r[q] <= 20) {
      EXPECT_LT(std::abs(s.L[q] - s.r[q]) / s.r[q], 0.05) << "r = " << s.r[q];
    }
  EXPECT_NEAR(s.clark_evans, 1.0, 0.05);
  EXPECT_GT(s.clark_evans_naive, s.clark_evans);  // the edge term raises the expectation
  ASSERT_EQ(s.nn_distance.size(), s.n);
  EXPECT_TRUE(std::is_sorted(s.nn_distance.begin(), s.nn_distance.end()));
  // G(r) of CSR is 1 - exp(-lambda pi r^2) (edges make the sample's a little lower).
  for (std::size_t q = 0; q < s.r.size(); ++q)
    EXPECT_NEAR(s.nn_cdf[q], 1.0 - std::exp(-s.intensity * kPi * s.r[q] * s.r[q]), 0.05) << "r = " << s.r[q];
}

TEST(PointStats, CircleFractionKnownCases) {
  const MultiPolygon square = {Polygon{rect(0, 0, 10, 10), {}}};
  EXPECT_NEAR(circle_fraction_inside(square, {5, 5}, 2), 1.0, 1e-12);
  EXPECT_NEAR(circle_fraction_inside(square, {5, 1}, 2), 2.0 / 3.0, 1e-9);   // one edge cuts 120 degrees
  EXPECT_NEAR(circle_fraction_inside(square, {1, 1}, 2), 5.0 / 12.0, 1e-9);  // two edges, 30 degrees shared
  EXPECT_NEAR(circle_fraction_inside(square, {5, 5}, 5), 1.0, 1e-9);         // tangent to all four edges
  EXPECT_NEAR(circle_fraction_inside(square, {20, 20}, 1), 0.0, 1e-12);
  const MultiPolygon holed = {Polygon{rect(0, 0, 10, 10), {rect(4, 4, 6, 6)}}};
  EXPECT_NEAR(circle_fraction_inside(holed, {5, 5}, 0.5), 0.0, 1e-12);  // inside the hole
  EXPECT_NEAR(circle_fraction_inside(holed, {5, 5}, 2), 1.0, 1e-12);    // around the hole
  EXPECT_NEAR(circle_fraction_inside(holed, {5, 1.5}, 2), 1.0 - 2 * std::acos(0.75) / (2 * kPi), 1e-9);
}

// All pairs, exact isotropic weights per pair: the estimators as written,
// without grid, weight tables or binned kernel sums.
TEST(PointStats, MatchesBruteForce) {
  const MultiPolygon w = l_window();
  for (const std::vector<Vec2>& pts : {uniform(w, 400, 81), thomas(w, 30, 15, 3.0, 82)}) {
    PointStatsOptions o;
    o.r_max = 24;
    o.bins = 24;
    o.bandwidth = 1.5;
    const PointStats s = point_stats(pts, w, o);
    const double n = static_cast<double>(s.n), h = o.bandwidth;
    std::vector<double> K(s.r.size(), 0.0), g(s.r.size(), 0.0), nn(pts.size(), INFINITY);
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = 0; j < pts.size(); ++j) {
        if (i == j) continue;
        const double d = gf::geo::distance(pts[i], pts[j]);
        nn[i] = std::min(nn[i], d);
        const double e = 1.0 / std::max(circle_fraction_inside(w, pts[i], d), 0.01);
        for (std::size_t q = 0; q < s.r.size(); ++q) {
          if (d < s.r[q]) K[q] += e;
          for (double u : {(s.r[q] - d) / h, (s.r[q] + d) / h})
            if (std::abs(u) < 1) g[q] += e / d * 0.75 / h * (1 - u * u);
        }
      }
    std::sort(nn.begin(), nn.end());
    ASSERT_EQ(s.nn_distance.size(), nn.size());
    for (std::size_t i = 0; i < nn.size(); ++i) EXPECT_NEAR(s.nn_distance[i], nn[i], 1e-12);
    for (std::size_t q = 0; q < s.r.size(); ++q) {
      K[q] *= s.area / (n * (n - 1));
      g[q] *= s.area / (n * (n - 1)) / (2 * kPi);
      EXPECT_NEAR(s.K[q], K[q], 0.005 * K[q] + 1e-9) << "r = " << s.r[q];
      EXPECT_NEAR(s.pcf[q], g[q], 0.005 * g[q] + 0.005) << "r = " << s.r[q];
    }
  }
}

TEST(PointStats, UniformInRectangle) {
  const MultiPolygon w = rectangle_window();
  const PointStats s = point_stats(uniform(w, 2000, 11), w);
  EXPECT_EQ(s.n, 2000u);
  EXPECT_EQ(s.outside, 0u);
  EXPECT_NEAR(s.area, 20000, 1e-9);
  EXPECT_NEAR(s.perimeter, 600, 1e-9);
  EXPECT_NEAR(s.r_max, 25, 1e-12);  // a quarter of the shorter side
  EXPECT_EQ(s.r.size(), 50u);
  expect_complete_spatial_randomness(s);
}

TEST(PointStats, UniformInLShapeWithHole) {
  const MultiPolygon w = l_window();
  for (std::uint64_t seed : {1, 2, 3}) {
    const PointStats s = point_stats(uniform(w, 2000, seed), w);
    EXPECT_NEAR(s.area, 17800, 1e-9);
    expect_complete_spatial_randomness(s);
  }
}

TEST(PointStats, HardCoreIsRegular) {
  const MultiPolygon w = rectangle_window();
  const double d = 4.0;
  const std::vector<Vec2> pts = hard_core(w, d, 60000, 5);
  ASSERT_GT(pts.size(), 500u);
  const PointStats s = point_stats(pts, w);
  const double bin = s.r_max / static_cast<double>(s.r.size());
  for (std::size_t q = 0; q < s.r.size(); ++q) {
    if (s.r[q] < d - s.bandwidth) {
      EXPECT_EQ(s.pcf[q], 0.0) << "r = " << s.r[q];
    }
    if (s.r[q] < d) {
      EXPECT_EQ(s.L[q], 0.0) << "r = " << s.r[q];  // no pair closer than d
    }
  }
  EXPECT_GT(s.clark_evans, 1.6);
  EXPECT_GT(s.nn_distance.front(), d - 1e-9);
  EXPECT_GT(mean_over(s, s.pcf, d + 1, 20), 0.8);  // regular beyond the hard core
  // With a kernel no wider than a bin, g vanishes below d minus a bin width.
  PointStatsOptions narrow;
  narrow.bandwidth = bin;
  const PointStats t = point_stats(pts, w, narrow);
  for (std::size_t q = 0; q < t.r.size(); ++q)
    if (t.r[q] < d - bin) {
      EXPECT_EQ(t.pcf[q], 0.0) << "r = " << t.r[q];
    }
  EXPECT_GT(mean_over(t, t.pcf, d, d + 1), 1.0);  // the first shell of neighbours
}

TEST(PointStats, ThomasIsClustered) {
  const MultiPolygon w = rectangle_window();
  const PointStats s = point_stats(thomas(w, 110, 20, 2.0, 7), w);
  EXPECT_LT(s.clark_evans, 0.8);
  EXPECT_GT(mean_over(s, s.pcf, 0, 2), 2.0);
  EXPECT_GT(s.L[3] - s.r[3], 0.5);
  // Thomas: g(r) = 1 + exp(-r^2 / 4 sigma^2) / (4 pi kappa sigma^2); kappa about 110 / (216 x 116) per m^2.
  const double kappa = 110.0 / (216.0 * 116.0);
  const double expected = 1.0 + std::exp(-1.0 / 16.0) / (4 * kPi * kappa * 4.0);
  EXPECT_NEAR(mean_over(s, s.pcf, 0.5, 1.5), expected, 0.35 * expected);
}

TEST(PointStats, PatternDistanceSeparatesProcesses) {
  const MultiPolygon w = rectangle_window();
  const PointStats u1 = point_stats(uniform(w, 2000, 21), w);
  const PointStats u2 = point_stats(uniform(w, 2000, 22), w);
  const PointStats c1 = point_stats(thomas(w, 110, 20, 2.0, 23), w);
  const PointStats c2 = point_stats(thomas(w, 110, 20, 2.0, 24), w);
  const PatternDistance same_u = pattern_distance(u1, u2), same_c = pattern_distance(c1, c2);
  const PatternDistance differ = pattern_distance(u1, c1);
  EXPECT_LT(same_u.pcf_l2, 0.1);
  EXPECT_LT(same_u.nn_ks, 0.06);
  EXPECT_LT(same_c.nn_ks, 0.08);
  EXPECT_GT(differ.pcf_l2, 1.0);
  EXPECT_GT(differ.nn_ks, 0.3);
  EXPECT_GT(differ.pcf_l2, 3 * same_c.pcf_l2);
  const PatternDistance self = pattern_distance(u1, u1);
  EXPECT_EQ(self.pcf_l2, 0.0);
  EXPECT_EQ(self.nn_ks, 0.0);
  // Different r grids are compared on their common range.
  PointStatsOptions o;
  o.r_max = 10;
  o.bins = 37;
  const PatternDistance regridded = pattern_distance(u1, point_stats(uniform(w, 2000, 21), w, o));
  EXPECT_LT(regridded.pcf_l2, 0.1);
  EXPECT_EQ(regridded.nn_ks, 0.0);  // same points, same NN distances
}

TEST(PointStats, PlotIsPng) {
  const MultiPolygon w = rectangle_window();
  const PointStats a = point_stats(uniform(w, 1000, 31), w);
  const PointStats b = point_stats(thomas(w, 60, 20, 2.0, 32), w);
  const std::string png_magic = "\x89PNG\r\n\x1a\n";
  const std::string one = plot_point_stats({&a}, {"uniform"});
  ASSERT_GT(one.size(), 1000u);
  EXPECT_EQ(one.substr(0, 8), png_magic);
  const std::string two = plot_point_stats({&a, &b}, {"real", "generated"});
  EXPECT_EQ(two.substr(0, 8), png_magic);
  EXPECT_NE(one, two);
  EXPECT_THROW(plot_point_stats({}, {}), gf::InputError);
  EXPECT_THROW(plot_point_stats({&a, &b}, {"only one"}), gf::InputError);
  EXPECT_THROW(plot_point_stats({nullptr}, {"null"}), gf::InputError);
}

TEST(PointStats, OutsidePointsAreIgnoredAndBadInputThrows) {
  const MultiPolygon w = rectangle_window();
  std::vector<Vec2> pts = uniform(w, 500, 41);
  const PointStats base = point_stats(pts, w);
  pts.push_back({-5, 50});
  pts.push_back({250, 50});
  const PointStats s = point_stats(pts, w);
  EXPECT_EQ(s.n, 500u);
  EXPECT_EQ(s.outside, 2u);
  EXPECT_EQ(s.pcf, base.pcf);
  EXPECT_EQ(s.clark_evans, base.clark_evans);

  EXPECT_THROW(point_stats({{10, 10}}, w), gf::InputError);
  EXPECT_THROW(point_stats({{-10, 10}, {-20, 10}}, w), gf::InputError);
  EXPECT_THROW(point_stats(pts, MultiPolygon{}), gf::InputError);
  EXPECT_THROW(point_stats(pts, MultiPolygon{Polygon{{{0, 0}, {1, 1}, {2, 2}}, {}}}), gf::InputError);
  EXPECT_THROW(point_stats({{1, 1}, {2, NAN}}, w), gf::InputError);
  for (auto bad : {PointStatsOptions{-1, 50, 0}, PointStatsOptions{0, 0, 0}, PointStatsOptions{0, 50, -1},
                   PointStatsOptions{NAN, 50, 0}})
    EXPECT_THROW(point_stats(pts, w, bad), gf::InputError);
}

TEST(PointStats, JsonHasEveryCurve) {
  const MultiPolygon w = l_window();
  const PointStats s = point_stats(uniform(w, 300, 51), w);
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j.at("n").get<std::size_t>(), 300u);
  for (const char* key : {"r", "pcf", "K", "L", "nn_cdf"}) EXPECT_EQ(j.at(key).size(), s.r.size()) << key;
  EXPECT_EQ(j.at("nn_distance").size(), 300u);
  EXPECT_DOUBLE_EQ(j.at("clark_evans").get<double>(), s.clark_evans);
  EXPECT_DOUBLE_EQ(j.at("nn_expected").get<double>(),
                   0.5 * std::sqrt(17800.0 / 300) + (0.0514 + 0.041 / std::sqrt(300.0)) * s.perimeter / 300);
}

TEST(PointStats, SameResultWithOneThread) {
  const MultiPolygon w = l_window();
  const std::vector<Vec2> pts = uniform(w, 5000, 61);
  const PointStats many = point_stats(pts, w);
  PointStats one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = point_stats(pts, w);
  }
  EXPECT_EQ(to_json(many).dump(), to_json(one).dump());
}

// Not timed (scripts/bench times it): 10^5 points run and are all counted.
TEST(PointStats, HundredThousandPoints) {
  const MultiPolygon w = {Polygon{rect(0, 0, 1000, 1000), {}}};
  const PointStats s = point_stats(uniform(w, 100000, 71), w);
  EXPECT_EQ(s.n, 100000u);
  EXPECT_EQ(s.nn_distance.size(), 100000u);
  EXPECT_NEAR(s.r_max, 10.0 / std::sqrt(0.1), 1e-9);  // the default cap
  EXPECT_NEAR(s.clark_evans, 1.0, 0.02);
  EXPECT_NEAR(mean_over(s, s.pcf, 2, 30), 1.0, 0.03);
}

}  // namespace
