#include "geo/validate.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

namespace gf::geo {
namespace {

Ring square(double x0, double y0, double size) {
  return {{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}};
}

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Validate, ValidSquareWithHole) {
  const Polygon p{square(0, 0, 10), {square(2, 2, 3)}};
  EXPECT_EQ(polygon_problem(p), "");
  EXPECT_EQ(multipolygon_problem({p}), "");
}

TEST(Validate, OrientationDoesNotMatter) {
  Ring cw = square(0, 0, 10);
  std::reverse(cw.begin(), cw.end());
  EXPECT_EQ(polygon_problem({cw, {square(2, 2, 3)}}), "");
}

TEST(Validate, BowTie) {
  const Polygon p{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}};
  const std::string problem = polygon_problem(p);
  EXPECT_TRUE(mentions(problem, "outer ring: self-intersection near (5, 5)")) << problem;
}

TEST(Validate, SelfTouchingRing) {
  // The ring passes through (5, 0) twice.
  const Polygon p{{{0, 0}, {5, 0}, {5, 5}, {6, 5}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}, {}};
  EXPECT_TRUE(mentions(polygon_problem(p), "outer ring: self-intersection")) << polygon_problem(p);
}

TEST(Validate, SpikeDoublingBack) {
  // (10, 5) -> (15, 5) -> (12, 5): the ring runs back over the previous edge.
  const Polygon p{{{0, 0}, {10, 0}, {10, 5}, {15, 5}, {12, 5}, {10, 6}, {10, 10}, {0, 10}}, {}};
  EXPECT_TRUE(mentions(polygon_problem(p), "outer ring: self-intersection")) << polygon_problem(p);
}

TEST(Validate, CollinearOverlapOfNonAdjacentEdges) {
  // Edges (4,0)-(4,8) and (4,6)-(4,2) lie on top of each other.
  const Polygon p{{{0, 0}, {4, 0}, {4, 8}, {6, 8}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 10}, {0, 10}}, {}};
  EXPECT_TRUE(mentions(polygon_problem(p), "outer ring: self-intersection")) << polygon_problem(p);
}

TEST(Validate, CollinearVerticesAreFine) {
  const Polygon p{{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}, {}};
  EXPECT_EQ(polygon_problem(p), "");
}

TEST(Validate, HoleOutside) {
  const Polygon p{square(0, 0, 10), {square(20, 20, 3)}};
  EXPECT_EQ(polygon_problem(p), "hole 1 lies outside the outer ring");
}

TEST(Validate, HoleCrossingOuterRing) {
  const Polygon p{square(0, 0, 10), {square(2, 2, 3), square(8, 8, 4)}};
  EXPECT_TRUE(mentions(polygon_problem(p), "hole 2 crosses the outer ring near")) << polygon_problem(p);
}

TEST(Validate, HoleTouchingOuterRing) {
  const Polygon p{square(0, 0, 10), {{{0, 5}, {3, 4}, {3, 6}}}};
  EXPECT_TRUE(mentions(polygon_problem(p), "hole 1 touches the outer ring near (0, 5)")) << polygon_problem(p);
}

TEST(Validate, OverlappingHoles) {
  const Polygon p{square(0, 0, 20), {square(1, 1, 2), square(5, 5, 5), square(8, 8, 5)}};
  EXPECT_TRUE(mentions(polygon_problem(p), "holes 2 and 3 overlap")) << polygon_problem(p);
}

TEST(Validate, NestedHoles) {
  const Polygon p{square(0, 0, 20), {square(5, 5, 1), square(2, 2, 10)}};
  EXPECT_EQ(polygon_problem(p), "holes 1 and 2 overlap (hole 1 lies inside hole 2)");
}

TEST(Validate, DegenerateRings) {
  EXPECT_EQ(polygon_problem({}), "outer ring: fewer than 3 distinct vertices");
  EXPECT_EQ(polygon_problem({{{0, 0}, {1, 1}}, {}}), "outer ring: fewer than 3 distinct vertices");
  EXPECT_EQ(polygon_problem({{{0, 0}, {1, 1}, {1, 1}, {0, 0}}, {}}), "outer ring: fewer than 3 distinct vertices");
  EXPECT_EQ(polygon_problem({{{0, 0}, {1, 1}, {2, 2}}, {}}), "zero area");
  EXPECT_EQ(polygon_problem({square(0, 0, 10), {{{1, 1}, {2, 2}, {1, 1}}}}), "hole 1: fewer than 3 distinct vertices");
  EXPECT_EQ(polygon_problem({square(0, 0, 10), {square(1, 1, 1), {{1, 5}, {2, 5}, {3, 5}}}}), "hole 2: zero area");
}

TEST(Validate, NonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(polygon_problem({{{0, 0}, {nan, 0}, {1, 1}}, {}}), "outer ring: non-finite coordinate");
  EXPECT_EQ(polygon_problem({square(0, 0, 10), {square(1, 1, 1), {{2, 2}, {3, 2}, {3, INFINITY}}}}),
            "hole 2: non-finite coordinate");
}

TEST(Validate, DuplicateVerticesRemoved) {
  Polygon p{{{0, 0}, {0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}},
            {{{2, 2}, {3, 2}, {3, 2 + 1e-12}, {3, 3}, {2, 2}}}};
  EXPECT_EQ(polygon_problem(p), "");  // duplicates alone are not a problem
  remove_duplicate_vertices(p);
  EXPECT_EQ(p.outer.size(), 4u);
  ASSERT_EQ(p.holes.size(), 1u);
  EXPECT_EQ(p.holes[0].size(), 3u);
  EXPECT_DOUBLE_EQ(p.outer[1].x, 10.0);
  EXPECT_DOUBLE_EQ(p.outer[3].y, 10.0);

  Polygon q{{{0, 0}, {1, 0}, {1.05, 0}, {1, 1}}, {}};
  remove_duplicate_vertices(q, 0.1);
  EXPECT_EQ(q.outer.size(), 3u);
}

TEST(Validate, MultiPolygon) {
  const Polygon a{square(0, 0, 10), {}};
  const Polygon b{square(10, 0, 10), {}};                          // shares an edge with a
  const Polygon c{square(20, 10, 10), {}};                         // touches b at a corner
  const Polygon d{square(5, 5, 10), {}};                           // crosses a and b
  const Polygon e{square(2, 2, 2), {}};                            // inside a
  const Polygon f{square(0, 0, 10), {}};                           // equal to a
  const Polygon g{square(-5, 0, 10), {}};                          // half over a, edges collinear
  const Polygon ring{square(-10, -10, 60), {square(-5, -5, 50)}};  // a lies in its hole
  EXPECT_EQ(multipolygon_problem({a, b, c}), "");
  EXPECT_EQ(multipolygon_problem({a, b, c, ring}), "");
  EXPECT_TRUE(mentions(multipolygon_problem({a, c, d}), "parts 0 and 2 overlap")) << multipolygon_problem({a, c, d});
  EXPECT_TRUE(mentions(multipolygon_problem({e, b, a}), "parts 0 and 2 overlap")) << multipolygon_problem({e, b, a});
  EXPECT_TRUE(mentions(multipolygon_problem({a, f}), "parts 0 and 1 overlap")) << multipolygon_problem({a, f});
  EXPECT_TRUE(mentions(multipolygon_problem({a, g}), "parts 0 and 1 overlap")) << multipolygon_problem({a, g});
  // A triangle whose corners all lie on a's boundary, inside a.
  const Polygon t{{{0, 0}, {10, 5}, {0, 10}}, {}};
  EXPECT_TRUE(mentions(multipolygon_problem({a, t}), "parts 0 and 1 overlap")) << multipolygon_problem({a, t});
  EXPECT_EQ(multipolygon_problem({a, {{{0, 0}, {1, 1}}, {}}}), "part 1: outer ring: fewer than 3 distinct vertices");
  EXPECT_EQ(multipolygon_problem({}), "");
}

TEST(Validate, LargePolygonIsFast) {
  // A circle of 4,400 vertices with 150 small square holes: 5,000 edges.
  Polygon p;
  const int n = 4400;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    p.outer.push_back({500.0 * std::cos(a), 500.0 * std::sin(a)});
  }
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 10; ++j) p.holes.push_back(square(-300.0 + 40.0 * i, -200.0 + 40.0 * j, 5.0));
  ASSERT_EQ(p.holes.size(), 150u);

  const auto t0 = std::chrono::steady_clock::now();
  const std::string problem = polygon_problem(p);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(problem, "");
  EXPECT_LT(ms, 100.0);  // a few milliseconds in a release build
  std::printf("5,000-edge polygon checked in %.2f ms\n", ms);

  // One more hole overlapping the last one is found.
  p.holes.push_back(square(-300.0 + 40.0 * 14 + 3.0, -200.0 + 40.0 * 9 + 3.0, 5.0));
  EXPECT_EQ(polygon_problem(p).rfind("holes 150 and 151 overlap near", 0), 0u) << polygon_problem(p);
}

}  // namespace
}  // namespace gf::geo
