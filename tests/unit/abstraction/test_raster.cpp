// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of abstraction/raster: Mask fills, strokes and overlaps, and the CGAL 2D alpha shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "abstraction/raster.h"
#include "core/error.h"

namespace {

using namespace gf::abstraction;

constexpr double kPi = 3.14159265358979323846;

double triangle_area(const std::array<Pixel2, 3>& t) {
  return 0.5 * std::abs((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]));
}

std::vector<Pixel2> grid(double x0, double y0, double x1, double y1, double step) {
  std::vector<Pixel2> pts;
  for (double y = y0; y <= y1 + 1e-9; y += step)
    for (double x = x0; x <= x1 + 1e-9; x += step) pts.push_back({x, y});
  return pts;
}

TEST(Raster, SquareFillCountsItsArea) {
  Mask m(30, 30);
  m.fill_convex({{5, 5}, {15, 5}, {15, 15}, {5, 15}});
  EXPECT_EQ(m.count(), 100u);
  EXPECT_TRUE(m.at(5, 5));
  EXPECT_TRUE(m.at(14, 14));
  EXPECT_FALSE(m.at(15, 14));
  EXPECT_FALSE(m.at(4, 10));

  Mask cw(30, 30);  // the other winding covers the same pixels
  cw.fill_convex({{5, 5}, {5, 15}, {15, 15}, {15, 5}});
  EXPECT_EQ(cw.count_and(m), 100u);
  EXPECT_EQ(cw.count(), 100u);
}

TEST(Raster, CentresOnTheEdgeAreInside) {
  Mask m(10, 10);
  m.fill_convex({{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}});  // centres 0.5 .. 3.5 on both axes
  EXPECT_EQ(m.count(), 16u);
  Mask t(10, 10);
  t.fill_triangle({0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5});  // a staircase of 5 + 4 + 3 + 2 + 1
  EXPECT_EQ(t.count(), 15u);
}

TEST(Raster, FillIsClippedToTheImage) {
  Mask m(20, 10);
  m.fill_convex({{-100, -50}, {5, -50}, {5, 1e6}, {-100, 1e6}});
  EXPECT_EQ(m.count(), 5u * 10u);
  Mask off(20, 10);
  off.fill_triangle({100, 100}, {200, 100}, {150, 300});
  EXPECT_EQ(off.count(), 0u);
}

TEST(Raster, TriangleCountIsWithinItsPerimeterOfItsArea) {
  const std::array<Pixel2, 3> t{{{2.3, 3.1}, {40.7, 8.9}, {15.2, 35.6}}};
  Mask m(50, 50);
  m.fill_triangle(t[0], t[1], t[2]);
  double perimeter = 0;
  for (int k = 0; k < 3; ++k) perimeter += std::hypot(t[(k + 1) % 3][0] - t[k][0], t[(k + 1) % 3][1] - t[k][1]);
  const double area = triangle_area(t);
  EXPECT_LE(std::abs(static_cast<double>(m.count()) - area), perimeter) << "area " << area;
  EXPECT_GT(m.count(), 0u);
}

TEST(Raster, CountAndOfOverlappingSquares) {
  Mask a(20, 20), b(20, 20);
  a.fill_convex({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  b.fill_convex({{5, 5}, {15, 5}, {15, 15}, {5, 15}});
  EXPECT_EQ(a.count(), 100u);
  EXPECT_EQ(b.count(), 100u);
  EXPECT_EQ(a.count_and(b), 25u);
  EXPECT_EQ(b.count_and(a), 25u);
  EXPECT_THROW(a.count_and(Mask(20, 21)), gf::InputError);
}

TEST(Raster, StrokeCoversTheCapsule) {
  Mask m(60, 40);
  m.stroke({{20, 20}, {40, 20}}, 2);
  const double expected = 20 * 4 + kPi * 4;
  EXPECT_NEAR(static_cast<double>(m.count()), expected, 0.15 * expected);
  EXPECT_TRUE(m.at(30, 21));   // centre (30.5, 21.5): 1.5 from the line
  EXPECT_FALSE(m.at(30, 22));  // 2.5 from it
  EXPECT_FALSE(m.at(42, 20));  // 2.5 beyond the end

  Mask disc(40, 40);  // a single point: the lattice points within 3 of a centre
  disc.stroke({{20.5, 20.5}}, 3);
  EXPECT_EQ(disc.count(), 29u);

  Mask bent(60, 60), parts(60, 60);  // a polyline is the union of its segments' capsules
  bent.stroke({{10, 10}, {40, 10}, {40, 45}}, 1.5);
  parts.stroke({{10, 10}, {40, 10}}, 1.5);
  parts.stroke({{40, 10}, {40, 45}}, 1.5);
  EXPECT_EQ(bent.count(), parts.count());
  EXPECT_EQ(bent.count_and(parts), bent.count());
}

TEST(AlphaShape, DenseGridCoversItsRectangle) {
  std::vector<Pixel2> pts = grid(0, 0, 20, 10, 0.5);
  const auto tris = alpha_shape_triangles(pts, 2);
  double area = 0;
  for (const auto& t : tris) area += triangle_area(t);
  EXPECT_NEAR(area, 200, 0.05 * 200);
  EXPECT_TRUE(std::is_sorted(tris.begin(), tris.end()));
  std::reverse(pts.begin(), pts.end());  // the order of the input does not change the output
  EXPECT_EQ(alpha_shape_triangles(pts, 2), tris);
}

TEST(AlphaShape, FarClustersStayApart) {
  std::vector<Pixel2> pts = grid(0, 0, 5, 5, 0.5);
  const std::vector<Pixel2> right = grid(55, 0, 60, 5, 0.5);
  pts.insert(pts.end(), right.begin(), right.end());
  const auto tris = alpha_shape_triangles(pts, 2);
  ASSERT_FALSE(tris.empty());
  double area = 0;
  for (const auto& t : tris) {
    const bool left_side = t[0][0] < 10 && t[1][0] < 10 && t[2][0] < 10;
    const bool right_side = t[0][0] > 50 && t[1][0] > 50 && t[2][0] > 50;
    EXPECT_TRUE(left_side || right_side);
    area += triangle_area(t);
  }
  EXPECT_NEAR(area, 50, 0.05 * 50);
}

TEST(AlphaShape, FewerThanThreePointsGiveNone) {
  EXPECT_TRUE(alpha_shape_triangles({}, 2).empty());
  EXPECT_TRUE(alpha_shape_triangles({{0, 0}, {1, 0}}, 2).empty());
  EXPECT_THROW(alpha_shape_triangles({{0, 0}, {1, 0}, {0, NAN}}, 2), gf::InputError);
}

// Three projected corners nearly on one line: the exact orientation test
// makes them a triangle, but the circumcentre's denominator, from rounded
// differences, is exactly zero in doubles from each of the three corners
// (CGAL asserts on it where its assertions are on, as in the sanitizer
// build). On the 1/1024-pixel grid it is exact: a thin triangle with a huge
// circumradius, interior only for an alpha as large.
TEST(AlphaShape, NearlyCollinearCornersAreNoZeroDivision) {
  const std::vector<Pixel2> pts{{112.70557341574873, 102.80295245667499},
                                {111.32397548271435, 101.49908021453136},
                                {109.87804127686663, 100.13449111817238}};
  for (int i = 0; i < 3; ++i) {
    const Pixel2 &p = pts[i], &q = pts[(i + 1) % 3], &r = pts[(i + 2) % 3];
    ASSERT_EQ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]), 0.0)
        << "the case: a zero determinant of rounded differences from corner " << i;
  }
  EXPECT_NO_THROW(alpha_shape_triangles(pts, 10));
  EXPECT_NO_THROW(alpha_shape_triangles(pts, 1e9));
  for (const auto& t : alpha_shape_triangles(pts, 1e9)) EXPECT_GT(triangle_area(t), 0.0);
}

}  // namespace
