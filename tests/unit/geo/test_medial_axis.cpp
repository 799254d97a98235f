#include "geo/medial_axis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace gf::geo {
namespace {

Polygon rectangle(double w, double h) { return Polygon{{{0, 0}, {w, 0}, {w, h}, {0, h}}, {}}; }

Polygon l_shape() {
  // Two 20 m wide arms, 100 m long, meeting at the origin corner.
  return Polygon{{{0, 0}, {100, 0}, {100, 20}, {20, 20}, {20, 100}, {0, 100}}, {}};
}

Polygon rectangle_with_hole() {
  return Polygon{{{0, 0}, {100, 0}, {100, 60}, {0, 60}}, {{{40, 20}, {40, 40}, {60, 40}, {60, 20}}}};
}

Polygon thin_triangle() { return Polygon{{{0, 0}, {100, 5}, {0, 10}}, {}}; }

double polyline_length(const std::vector<Vec2>& pts) {
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) len += distance(pts[i - 1], pts[i]);
  return len;
}

bool lex_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

std::vector<Polygon> shapes() {
  return {rectangle(100, 10), rectangle(10, 10), l_shape(), rectangle_with_hole(), thin_triangle(),
          // concave "U" shape
          Polygon{{{0, 0}, {60, 0}, {60, 50}, {45, 50}, {45, 15}, {15, 15}, {15, 50}, {0, 50}}, {}}};
}

TEST(MedialAxis, RectangleGivesOneCentralBranch) {
  const auto axis = medial_axis(rectangle(100, 10));
  ASSERT_EQ(axis.size(), 1u);
  const MedialBranch& b = axis[0];
  ASSERT_EQ(b.points.size(), b.clearance.size());
  ASSERT_GE(b.points.size(), 2u);
  EXPECT_NEAR(b.points.front().x, 5.0, 0.05);
  EXPECT_NEAR(b.points.back().x, 95.0, 0.05);
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    EXPECT_NEAR(b.points[i].y, 5.0, 0.01);
    EXPECT_NEAR(b.clearance[i], 5.0, 0.01);
  }
  EXPECT_NEAR(polyline_length(b.points), 90.0, 1.0);
}

TEST(MedialAxis, ZeroPruneRatioKeepsCornerSpurs) {
  MedialAxisOptions o;
  o.prune_ratio = 0.0;
  const auto axis = medial_axis(rectangle(100, 10), o);
  ASSERT_EQ(axis.size(), 5u);  // main branch + 4 corner spurs
  int spurs = 0;
  for (const MedialBranch& b : axis) {
    const double len = polyline_length(b.points);
    if (std::abs(len - 5.0 * std::sqrt(2.0)) < 0.05) ++spurs;
  }
  EXPECT_EQ(spurs, 4);
}

TEST(MedialAxis, LShapeCoversBothArms) {
  const auto axis = medial_axis(l_shape());
  ASSERT_EQ(axis.size(), 1u);  // the corner spurs go, the elbow junction merges
  bool reaches_x = false, reaches_y = false;
  double min_clear = 1e9;
  for (const MedialBranch& b : axis)
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      if (distance(b.points[i], {90, 10}) < 0.1) reaches_x = true;
      if (distance(b.points[i], {10, 90}) < 0.1) reaches_y = true;
      min_clear = std::min(min_clear, b.clearance[i]);
    }
  EXPECT_TRUE(reaches_x);
  EXPECT_TRUE(reaches_y);
  EXPECT_GT(min_clear, 9.99);
  EXPECT_NEAR(polyline_length(axis[0].points), 2 * 70.0 + 2 * 8.5, 3.0);
}

TEST(MedialAxis, CurvedEdgesFollowTheParabolaWithinStep) {
  MedialAxisOptions o;
  o.curve_step = 0.5;
  const auto axis = medial_axis(l_shape(), o);
  const Vec2 reflex{20, 20};
  int on_parabola = 0;
  for (const MedialBranch& b : axis) {
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const double d = distance(b.points[i], reflex);
      // Points on the arcs are as far from the reflex corner as from the boundary.
      if (std::abs(d - b.clearance[i]) < 1e-6) {
        ++on_parabola;
        if (i > 0 && std::abs(distance(b.points[i - 1], reflex) - b.clearance[i - 1]) < 1e-6) {
          EXPECT_LE(distance(b.points[i - 1], b.points[i]), 0.5 + 1e-9);
        }
      }
    }
  }
  EXPECT_GE(on_parabola, 30);  // two arcs of ~8.5 m at <= 0.5 m steps
}

TEST(MedialAxis, SquareGivesCentrePoint) {
  const auto axis = medial_axis(rectangle(10, 10));
  ASSERT_EQ(axis.size(), 1u);
  ASSERT_EQ(axis[0].points.size(), 1u);
  ASSERT_EQ(axis[0].clearance.size(), 1u);
  EXPECT_NEAR(axis[0].points[0].x, 5.0, 0.05);
  EXPECT_NEAR(axis[0].points[0].y, 5.0, 0.05);
  EXPECT_NEAR(axis[0].clearance[0], 5.0, 0.05);
}

TEST(MedialAxis, HoleGivesLoopAroundIt) {
  const Polygon poly = rectangle_with_hole();
  const auto axis = medial_axis(poly);
  ASSERT_EQ(axis.size(), 1u);
  const MedialBranch& b = axis[0];
  ASSERT_GE(b.points.size(), 4u);
  EXPECT_EQ(b.points.front().x, b.points.back().x);  // closed
  EXPECT_EQ(b.points.front().y, b.points.back().y);
  bool left = false, right = false, below = false, above = false;
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const Vec2 p = b.points[i];
    EXPECT_GT(b.clearance[i], 0.0);
    EXPECT_GT(b.clearance[i], 9.99);
    EXPECT_TRUE(contains(poly, p));
    EXPECT_FALSE(contains(poly.holes[0], p));
    left |= p.x < 40;
    right |= p.x > 60;
    below |= p.y < 20;
    above |= p.y > 40;
  }
  EXPECT_TRUE(left && right && below && above);
  // Loop starts at its smallest point.
  for (const Vec2& p : b.points) EXPECT_FALSE(lex_less(p, b.points.front()));
}

TEST(MedialAxis, SharpCornerSpurIsKept) {
  const auto axis = medial_axis(thin_triangle());
  bool apex = false;
  for (const MedialBranch& b : axis)
    for (Vec2 p : b.points) apex |= distance(p, {100, 5}) < 0.05;
  EXPECT_TRUE(apex);
}

TEST(MedialAxis, PointsInsideAndClearanceExact) {
  for (const Polygon& poly : shapes()) {
    const auto axis = medial_axis(poly);
    ASSERT_FALSE(axis.empty());
    for (const MedialBranch& b : axis) {
      ASSERT_FALSE(b.points.empty());
      ASSERT_EQ(b.points.size(), b.clearance.size());
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        const Vec2 p = b.points[i];
        // Inside, or (sharp-corner leaves) on the boundary up to the snap.
        EXPECT_TRUE(contains(poly, p) || distance_to_boundary(poly, p) < 0.02) << p.x << "," << p.y;
        EXPECT_NEAR(b.clearance[i], distance_to_boundary(poly, p), 1e-6);
      }
    }
  }
}

TEST(MedialAxis, BranchesAreOrderedAndOriented) {
  for (const Polygon& poly : shapes()) {
    const auto axis = medial_axis(poly);
    for (std::size_t i = 0; i < axis.size(); ++i) {
      const auto& pts = axis[i].points;
      const bool closed = pts.front().x == pts.back().x && pts.front().y == pts.back().y;
      if (!closed) {
        EXPECT_TRUE(lex_less(pts.front(), pts.back()));
      }
      if (i > 0) {
        EXPECT_FALSE(lex_less(pts.front(), axis[i - 1].points.front()));
      }
    }
  }
}

TEST(MedialAxis, Deterministic) {
  for (const Polygon& poly : shapes()) {
    const auto a = medial_axis(poly);
    const auto b = medial_axis(poly);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].points.size(), b[i].points.size());
      for (std::size_t k = 0; k < a[i].points.size(); ++k) {
        EXPECT_EQ(a[i].points[k].x, b[i].points[k].x);
        EXPECT_EQ(a[i].points[k].y, b[i].points[k].y);
        EXPECT_EQ(a[i].clearance[k], b[i].clearance[k]);
      }
    }
  }
}

TEST(MedialAxis, OrientationAndStartVertexDoNotMatter) {
  Polygon cw = l_shape();
  std::reverse(cw.outer.begin(), cw.outer.end());
  std::rotate(cw.outer.begin(), cw.outer.begin() + 2, cw.outer.end());
  const auto a = medial_axis(l_shape());
  const auto b = medial_axis(cw);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].points.front().x, b[i].points.front().x, 1e-6);
    EXPECT_NEAR(a[i].points.front().y, b[i].points.front().y, 1e-6);
    EXPECT_NEAR(polyline_length(a[i].points), polyline_length(b[i].points), 1e-3);
  }
}

TEST(MedialAxis, OffsetCoordinatesGiveTheSameAxis) {
  Polygon far = rectangle(100, 10);
  for (Vec2& p : far.outer) p = p + Vec2{500000.0, 4000000.0};
  const auto axis = medial_axis(far);
  ASSERT_EQ(axis.size(), 1u);
  EXPECT_NEAR(axis[0].points.front().x, 500005.0, 0.05);
  EXPECT_NEAR(axis[0].points.back().x, 500095.0, 0.05);
  EXPECT_NEAR(axis[0].points.front().y, 4000005.0, 0.01);
}

TEST(MedialAxis, TinyPolygonFallsBackToCentroid) {
  const Polygon tiny{{{0, 0}, {0.001, 0}, {0.001, 0.001}, {0, 0.001}}, {}};
  const auto axis = medial_axis(tiny);
  ASSERT_EQ(axis.size(), 1u);
  ASSERT_EQ(axis[0].points.size(), 1u);
  EXPECT_NEAR(axis[0].points[0].x, 0.0005, 1e-9);
  EXPECT_NEAR(axis[0].points[0].y, 0.0005, 1e-9);
  EXPECT_NEAR(axis[0].clearance[0], 0.0005, 1e-9);
}

TEST(MedialAxis, BadInputThrows) {
  // Bow tie: edges cross.
  EXPECT_THROW(medial_axis(Polygon{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}}), InputError);
  // Hole crossing the outer ring.
  EXPECT_THROW(medial_axis(Polygon{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{5, 5}, {15, 5}, {15, 6}, {5, 6}}}}),
               InputError);
  // Collinear spike overlapping an edge.
  EXPECT_THROW(medial_axis(Polygon{{{0, 0}, {10, 0}, {5, 0}, {5, 5}}, {}}), InputError);
  // Too few vertices, non-finite, too large for the grid.
  EXPECT_THROW(medial_axis(Polygon{{{0, 0}, {1, 0}}, {}}), InputError);
  EXPECT_THROW(medial_axis(Polygon{{{0, 0}, {NAN, 0}, {1, 1}}, {}}), InputError);
  EXPECT_THROW(medial_axis(rectangle(1e8, 10)), InputError);
  MedialAxisOptions o;
  o.curve_step = 0.0;
  EXPECT_THROW(medial_axis(rectangle(10, 5), o), InputError);
  o = {};
  o.snap = -1.0;
  EXPECT_THROW(medial_axis(rectangle(10, 5), o), InputError);
  o = {};
  o.prune_ratio = NAN;
  EXPECT_THROW(medial_axis(rectangle(10, 5), o), InputError);
}

}  // namespace
}  // namespace gf::geo
