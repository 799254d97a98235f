#include "abstraction/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "core/error.h"

namespace gf::abstraction {
namespace {

constexpr double pi = 3.14159265358979323846;

std::vector<Vec3> box_corners(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> c;
  for (int k = 0; k < 8; ++k) c.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  return c;
}

// An axis-aligned box as 8 vertices and 12 outward triangles.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  m.positions = box_corners(lo, hi);
  // Corner k has bit 0 = x, bit 1 = y, bit 2 = z.
  m.triangles = {0, 2, 3, 0, 3, 1,   // z = lo
                 4, 5, 7, 4, 7, 6,   // z = hi
                 0, 1, 5, 0, 5, 4,   // y = lo
                 2, 6, 7, 2, 7, 3,   // y = hi
                 0, 4, 6, 0, 6, 2,   // x = lo
                 1, 3, 7, 1, 7, 5};  // x = hi
  return m;
}

void append(TriangleMesh& to, const TriangleMesh& from) {
  const auto base = static_cast<std::uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  for (std::uint32_t i : from.triangles) to.triangles.push_back(base + i);
}

// Signed volume by the divergence theorem, independent of check_mesh.
double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3& a = m.positions[m.triangles[3 * t]];
    const Vec3& b = m.positions[m.triangles[3 * t + 1]];
    const Vec3& c = m.positions[m.triangles[3 * t + 2]];
    v +=
        (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) /
        6;
  }
  return v;
}

double signed_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

// ---- convex hull ------------------------------------------------------------

TEST(GeometryKernels, HullOfTwoCubesOneMetreApartIsTheirSpan) {
  // [0,1]^3 and [2,3]x[0,1]^2: the hull is the box [0,3]x[0,1]^2.
  std::vector<Vec3> pts = box_corners({0, 0, 0}, {1, 1, 1});
  const auto second = box_corners({2, 0, 0}, {3, 1, 1});
  pts.insert(pts.end(), second.begin(), second.end());
  const TriangleMesh hull = convex_hull(pts);
  EXPECT_NEAR(signed_volume(hull), 3.0, 1e-9);
  const MeshCheck check = check_mesh(hull);
  EXPECT_TRUE(check.closed);
  EXPECT_TRUE(check.manifold);
  EXPECT_TRUE(check.outward);
  EXPECT_NEAR(check.area, 14.0, 1e-9);  // four 3x1 sides and two 1x1 ends
  // Hull vertices are the 8 extreme corners, numbered in input order.
  ASSERT_EQ(hull.positions.size(), 8u);
  EXPECT_EQ(hull.positions[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(hull.positions[7], (Vec3{3, 1, 1}));
}

TEST(GeometryKernels, HullOfAnLOfThreeCubes) {
  // Unit cubes at (0,0,0), (2,0,0) and (0,2,0), 1 m apart along x and y:
  // all span z in [0,1], so the hull is a prism over the 2D hull of the
  // squares [0,1]^2, [2,3]x[0,1], [0,1]x[2,3], the pentagon
  // (0,0) (3,0) (3,1) (1,3) (0,3). Shoelace: (0 + 3 + 8 + 3 + 0) / 2 = 7 m^2,
  // times 1 m height: 7 m^3 (the 3x3 square less the corner triangle
  // (3,1) (3,3) (1,3) of area 2). The 7 is right for this L.
  std::vector<Vec3> pts;
  for (const Vec3& lo : {Vec3{0, 0, 0}, Vec3{2, 0, 0}, Vec3{0, 2, 0}}) {
    const auto c = box_corners(lo, {lo[0] + 1, lo[1] + 1, lo[2] + 1});
    pts.insert(pts.end(), c.begin(), c.end());
  }
  const TriangleMesh hull = convex_hull(pts);
  EXPECT_NEAR(signed_volume(hull), 7.0, 1e-9);
  EXPECT_EQ(hull.positions.size(), 10u);  // the pentagon's corners, twice
  const MeshCheck check = check_mesh(hull);
  EXPECT_TRUE(check.closed && check.manifold && check.outward);
  EXPECT_FALSE(check.self_intersecting);
}

TEST(GeometryKernels, HullIsDeterministicAndIgnoresInteriorPoints) {
  std::vector<Vec3> pts = box_corners({0, 0, 0}, {2, 1, 1});
  pts.push_back({1, 0.5, 0.5});
  pts.push_back({0.2, 0.3, 0.4});
  const TriangleMesh a = convex_hull(pts), b = convex_hull(pts);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.positions.size(), 8u);
  EXPECT_NEAR(signed_volume(a), 2.0, 1e-12);
}

// Facets holding many coplanar points (a grid of boxes, the sides of a
// building): CGAL splits them into triangles in an order that follows memory
// addresses; the hull must not, whatever the input order.
TEST(GeometryKernels, HullOfCoplanarGridsIsTheSameInAnyOrderAndClosed) {
  std::vector<Vec3> grid;
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 2; ++j)
      for (int k = 0; k <= 2; ++k) grid.push_back({1.5 * i, 1.0 * j, 0.7 * k});
  using Triangle = std::array<Vec3, 3>;
  auto triangles_of = [](const TriangleMesh& m) {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      Triangle tri{m.positions[m.triangles[3 * t]], m.positions[m.triangles[3 * t + 1]],
                   m.positions[m.triangles[3 * t + 2]]};
      std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
      out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const TriangleMesh first = convex_hull(grid);
  const std::vector<Triangle> expected = triangles_of(first);
  // Closed and clean: every directed edge once, its reverse once, no sliver.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < first.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) ++edges[{first.triangles[3 * t + k], first.triangles[3 * t + (k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u) << "edge " << e.first << "-" << e.second << " is open";
  }
  double area = 0;
  for (std::size_t t = 0; t < first.triangle_count(); ++t) {
    const Vec3 &a = first.positions[first.triangles[3 * t]], &b = first.positions[first.triangles[3 * t + 1]],
               &c = first.positions[first.triangles[3 * t + 2]];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double twice = std::hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
    EXPECT_GT(twice, 1e-9) << "a sliver in the hull";
    area += twice / 2;
  }
  EXPECT_NEAR(area, 2 * (4.5 * 2 + 4.5 * 1.4 + 2 * 1.4), 1e-9);
  EXPECT_NEAR(signed_volume(first), 4.5 * 2 * 1.4, 1e-9);
  // Only the corners: points inside the box's faces and edges are no vertex.
  EXPECT_EQ(first.positions.size(), 8u);
  EXPECT_EQ(first.triangle_count(), 12u);
  // Shuffled inputs give the same triangles.
  std::uint32_t state = 12345;
  for (int round = 0; round < 8; ++round) {
    std::vector<Vec3> shuffled = grid;
    for (std::size_t i = shuffled.size(); i > 1; --i) {
      state = state * 1664525u + 1013904223u;
      std::swap(shuffled[i - 1], shuffled[state % i]);
    }
    EXPECT_EQ(triangles_of(convex_hull(shuffled)), expected) << "round " << round;
  }
}

// A prism over a 2,000-gon: two facets of 2,000 corners each, triangulated
// as fans (the facet triangulation is linear in the corners).
TEST(GeometryKernels, HullOfAPrismWithManySidedCaps) {
  const int n = 2000;
  std::vector<Vec3> pts;
  for (int k = 0; k < n; ++k)
    for (const double z : {0.0, 3.0}) pts.push_back({std::cos(2 * pi * k / n), std::sin(2 * pi * k / n), z});
  const TriangleMesh h = convex_hull(pts);
  EXPECT_EQ(h.positions.size(), static_cast<std::size_t>(2 * n));
  EXPECT_EQ(h.triangle_count(), static_cast<std::size_t>(2 * (n - 2) + 2 * n));
  EXPECT_NEAR(signed_volume(h), 3 * 0.5 * n * std::sin(2 * pi / n), 1e-9);
}

TEST(GeometryKernels, HullOfFlatOrTooFewPointsThrows) {
  EXPECT_THROW(convex_hull({}), InputError);
  EXPECT_THROW(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), InputError);
  EXPECT_THROW(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}}), InputError);
  EXPECT_THROW(convex_hull({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), InputError);
}

TEST(GeometryKernels, Hull2dDropsInteriorAndCollinearPoints) {
  // A 2 m square with its edge midpoints, centre, an interior point and a repeat.
  const std::vector<Vec2> pts{{1, 1}, {2, 2}, {0, 2}, {1, 0},     {2, 0}, {0, 0},
                              {2, 1}, {0, 1}, {1, 2}, {0.5, 1.5}, {2, 2}};
  const std::vector<Vec2> expected{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_EQ(convex_hull_2d(pts), expected);
}

TEST(GeometryKernels, Hull2dStartsAtLowestThenLeftmost) {
  // A diamond: the leftmost point (0,1) is not the lowest (1,0).
  const std::vector<Vec2> expected{{1, 0}, {2, 1}, {1, 2}, {0, 1}};
  EXPECT_EQ(convex_hull_2d({{0, 1}, {1, 2}, {2, 1}, {1, 0}, {1, 1}}), expected);
  // Two lowest points: the left one first.
  const std::vector<Vec2> trapezoid{{0, 0}, {3, 0}, {2, 1}, {1, 1}};
  EXPECT_EQ(convex_hull_2d({{2, 1}, {3, 0}, {1, 1}, {0, 0}}), trapezoid);
}

TEST(GeometryKernels, Hull2dOfFewPointsReturnsWhatThereIs) {
  EXPECT_TRUE(convex_hull_2d({}).empty());
  EXPECT_EQ(convex_hull_2d({{1, 2}, {1, 2}}), (std::vector<Vec2>{{1, 2}}));
  EXPECT_EQ(convex_hull_2d({{3, 1}, {1, 2}, {3, 1}}).size(), 2u);
  EXPECT_EQ(convex_hull_2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}), (std::vector<Vec2>{{0, 0}, {3, 3}}));
}

// ---- oriented bounding box --------------------------------------------------

using Mat3 = std::array<Vec3, 3>;  // rows

Vec3 apply(const Mat3& r, const Vec3& v) {
  Vec3 out{};
  for (int i = 0; i < 3; ++i) out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
  return out;
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// Rotation by 30 degrees about z after 20 degrees about x.
Mat3 turned() {
  const double z = 30 * pi / 180, x = 20 * pi / 180;
  const Mat3 rz{Vec3{std::cos(z), -std::sin(z), 0}, Vec3{std::sin(z), std::cos(z), 0}, Vec3{0, 0, 1}};
  const Mat3 rx{Vec3{1, 0, 0}, Vec3{0, std::cos(x), -std::sin(x)}, Vec3{0, std::sin(x), std::cos(x)}};
  return multiply(rz, rx);
}

void expect_axis_near(const Vec3& got, const Vec3& want, double tol) {
  const double sign = got[0] * want[0] + got[1] * want[1] + got[2] * want[2] < 0 ? -1 : 1;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], sign * want[i], tol) << "component " << i;
}

TEST(GeometryKernels, ObbOfATurnedBoxIsThatBox) {
  const Mat3 r = turned();
  const Vec3 centre{10, -5, 2}, half{3, 2, 1};
  std::vector<Vec3> pts;
  for (const Vec3& c : box_corners({-half[0], -half[1], -half[2]}, half)) {
    const Vec3 p = apply(r, c);
    pts.push_back({centre[0] + p[0], centre[1] + p[1], centre[2] + p[2]});
  }
  const OrientedBox box = oriented_bounding_box(pts);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(box.centre[i], centre[i], 1e-6);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.half[k], half[k], 1e-6);
    expect_axis_near(box.axes[k], {r[0][k], r[1][k], r[2][k]}, 1e-6);  // column k of r
  }
  // Right-handed.
  const Vec3& a = box.axes[0];
  const Vec3& b = box.axes[1];
  const Vec3& c = box.axes[2];
  EXPECT_NEAR(c[0], a[1] * b[2] - a[2] * b[1], 1e-12);
  EXPECT_NEAR(c[1], a[2] * b[0] - a[0] * b[2], 1e-12);
  EXPECT_NEAR(c[2], a[0] * b[1] - a[1] * b[0], 1e-12);
  // Deterministic.
  const OrientedBox again = oriented_bounding_box(pts);
  EXPECT_EQ(again.centre, box.centre);
  EXPECT_EQ(again.axes, box.axes);
  EXPECT_EQ(again.half, box.half);
}

TEST(GeometryKernels, ObbContainsEveryPointOfACloud) {
  // A turned box's corners plus points inside it: still that box.
  const Mat3 r = turned();
  std::vector<Vec3> pts;
  for (const Vec3& c : box_corners({-4, -1.5, -0.5}, {4, 1.5, 0.5})) pts.push_back(apply(r, c));
  for (int k = 0; k < 50; ++k)
    pts.push_back(apply(r, {std::sin(k) * 3.9, std::cos(3 * k) * 1.4, std::sin(7 * k) * 0.4}));
  const OrientedBox box = oriented_bounding_box(pts);
  EXPECT_NEAR(box.half[0], 4, 1e-6);
  EXPECT_NEAR(box.half[1], 1.5, 1e-6);
  EXPECT_NEAR(box.half[2], 0.5, 1e-6);
  for (const Vec3& p : pts)
    for (int k = 0; k < 3; ++k) {
      const Vec3 d{p[0] - box.centre[0], p[1] - box.centre[1], p[2] - box.centre[2]};
      const double t = d[0] * box.axes[k][0] + d[1] * box.axes[k][1] + d[2] * box.axes[k][2];
      EXPECT_LE(std::abs(t), box.half[k] + 1e-9);
    }
}

TEST(GeometryKernels, ObbOfFlatAndDegenerateInput) {
  // A 4 m x 2 m rectangle turned about z, at height 5: a flat box.
  const double a = 30 * pi / 180;
  const Vec3 u{std::cos(a), std::sin(a), 0}, v{-std::sin(a), std::cos(a), 0};
  std::vector<Vec3> rect;
  for (double s : {-2.0, 2.0})
    for (double t : {-1.0, 1.0}) rect.push_back({s * u[0] + t * v[0], s * u[1] + t * v[1], 5});
  const OrientedBox flat = oriented_bounding_box(rect);
  EXPECT_NEAR(flat.half[0], 2, 1e-9);
  EXPECT_NEAR(flat.half[1], 1, 1e-9);
  EXPECT_NEAR(flat.half[2], 0, 1e-9);
  expect_axis_near(flat.axes[0], u, 1e-9);
  expect_axis_near(flat.axes[2], {0, 0, 1}, 1e-9);
  EXPECT_NEAR(flat.centre[2], 5, 1e-9);

  const OrientedBox segment = oriented_bounding_box({{0, 0, 0}, {2, 2, 0}, {1, 1, 0}});
  EXPECT_NEAR(segment.half[0], std::sqrt(2.0), 1e-12);
  EXPECT_EQ(segment.half[1], 0);
  EXPECT_NEAR(segment.centre[0], 1, 1e-12);

  const OrientedBox point = oriented_bounding_box({{1, 2, 3}});
  EXPECT_EQ(point.centre, (Vec3{1, 2, 3}));
  EXPECT_EQ(point.half, (Vec3{0, 0, 0}));

  EXPECT_THROW(oriented_bounding_box({}), InputError);
}

// ---- alpha wrap -------------------------------------------------------------

TriangleMesh two_boxes_with_gap(double gap) {
  TriangleMesh soup = box_mesh({0, 0, 0}, {1, 1, 1});
  append(soup, box_mesh({1 + gap, 0, 0}, {2 + gap, 1, 1}));
  return soup;
}

TEST(GeometryKernels, AlphaWrapBridgesAGapNarrowerThanAlpha) {
  const double alpha = 0.5;
  const TriangleMesh wrap = alpha_wrap(two_boxes_with_gap(0.3), alpha, alpha / 30);
  const MeshCheck check = check_mesh(wrap);
  EXPECT_EQ(check.components, 1u);
  EXPECT_TRUE(check.closed);
  EXPECT_TRUE(check.manifold);
  EXPECT_TRUE(check.outward);
  EXPECT_FALSE(check.self_intersecting);
  EXPECT_GT(check.volume, 2.0);
  // Deterministic, vertices included.
  const TriangleMesh again = alpha_wrap(two_boxes_with_gap(0.3), alpha, alpha / 30);
  EXPECT_EQ(again.positions, wrap.positions);
  EXPECT_EQ(again.triangles, wrap.triangles);
}

TEST(GeometryKernels, AlphaWrapKeepsBoxesApartWithSmallAlpha) {
  const double alpha = 0.05;
  const MeshCheck check = check_mesh(alpha_wrap(two_boxes_with_gap(0.3), alpha, alpha / 30));
  EXPECT_EQ(check.components, 2u);
  EXPECT_TRUE(check.closed && check.manifold && check.outward);
  EXPECT_FALSE(check.self_intersecting);
  EXPECT_GT(check.volume, 2.0);
}

TEST(GeometryKernels, AlphaWrapRejectsBadInput) {
  const TriangleMesh soup = box_mesh({0, 0, 0}, {1, 1, 1});
  EXPECT_THROW(alpha_wrap(soup, 0, 0.01), InputError);
  EXPECT_THROW(alpha_wrap(soup, 0.5, 0), InputError);
  EXPECT_THROW(alpha_wrap(soup, -1, 0.01), InputError);
  EXPECT_THROW(alpha_wrap(TriangleMesh{}, 0.5, 0.01), InputError);
  TriangleMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {0, 1, 2};
  EXPECT_THROW(alpha_wrap(flat, 0.5, 0.01), InputError);
  TriangleMesh out_of_range = soup;
  out_of_range.triangles.push_back(0);
  out_of_range.triangles.push_back(1);
  out_of_range.triangles.push_back(99);
  EXPECT_THROW(alpha_wrap(out_of_range, 0.5, 0.01), InputError);
}

// ---- mesh checks ------------------------------------------------------------

TEST(GeometryKernels, CheckUnitCube) {
  const MeshCheck c = check_mesh(box_mesh({0, 0, 0}, {1, 1, 1}));
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.outward);
  EXPECT_FALSE(c.self_intersecting);
  EXPECT_NEAR(c.volume, 1, 1e-12);
  EXPECT_NEAR(c.area, 6, 1e-12);
  EXPECT_EQ(c.components, 1u);
}

TEST(GeometryKernels, CheckFlippedCube) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  for (std::size_t t = 0; t < m.triangle_count(); ++t) std::swap(m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_FALSE(c.outward);
  EXPECT_NEAR(c.volume, -1, 1e-12);
}

TEST(GeometryKernels, CheckCubeMissingATriangleIsOpen) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  m.triangles.resize(m.triangles.size() - 3);
  const MeshCheck c = check_mesh(m);
  EXPECT_FALSE(c.closed);
  EXPECT_FALSE(c.manifold);
  EXPECT_FALSE(c.outward);
  EXPECT_EQ(c.volume, 0);
  EXPECT_NEAR(c.area, 5.5, 1e-12);
  EXPECT_FALSE(c.self_intersecting);
}

TEST(GeometryKernels, CheckOverlappingCubesSelfIntersect) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  append(m, box_mesh({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.self_intersecting);
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.components, 2u);

  TriangleMesh apart = box_mesh({0, 0, 0}, {1, 1, 1});
  append(apart, box_mesh({2, 0, 0}, {3, 1, 1}));
  const MeshCheck d = check_mesh(apart);
  EXPECT_FALSE(d.self_intersecting);
  EXPECT_TRUE(d.outward);
  EXPECT_NEAR(d.volume, 2, 1e-12);
  EXPECT_EQ(d.components, 2u);
}

TEST(GeometryKernels, CheckCubesSharingOneVertexAreClosedButNotManifold) {
  // Two cubes touching corner to corner through one shared vertex index: a
  // pinched vertex (two fans), still closed, no intersection beyond the
  // shared corner.
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  TriangleMesh second = box_mesh({1, 1, 1}, {2, 2, 2});
  for (std::uint32_t& i : second.triangles) i = i == 0 ? 7 : i + 7;  // its corner 0 is the first cube's 7
  second.positions.erase(second.positions.begin());
  m.positions.insert(m.positions.end(), second.positions.begin(), second.positions.end());
  m.triangles.insert(m.triangles.end(), second.triangles.begin(), second.triangles.end());
  ASSERT_EQ(m.positions.size(), 15u);
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.manifold);
  EXPECT_FALSE(c.self_intersecting);
  EXPECT_TRUE(c.outward);
  EXPECT_NEAR(c.volume, 2, 1e-12);
  EXPECT_EQ(c.components, 1u);
}

TEST(GeometryKernels, CheckRejectsBadIndices) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
  m.triangles.push_back(8);
  EXPECT_THROW(check_mesh(m), InputError);
  m.triangles.push_back(0);
  m.triangles.push_back(1);
  EXPECT_THROW(check_mesh(m), InputError);
  const MeshCheck empty = check_mesh(TriangleMesh{});
  EXPECT_FALSE(empty.closed);
  EXPECT_EQ(empty.components, 0u);
}

// ---- triangulation ----------------------------------------------------------

double total_area(const std::vector<Vec2>& pts, const std::vector<std::uint32_t>& tris, bool* all_ccw) {
  double sum = 0;
  *all_ccw = true;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
    const double a = signed_area(pts[tris[t]], pts[tris[t + 1]], pts[tris[t + 2]]);
    *all_ccw = *all_ccw && a > 0;
    sum += a;
  }
  return sum;
}

TEST(GeometryKernels, TriangulateSquareWithSquareHole) {
  const std::vector<Vec2> outer{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<Vec2> hole{{4, 4}, {4, 6}, {6, 6}, {6, 4}};  // clockwise; either way works
  const std::vector<std::uint32_t> tris = triangulate_polygon(outer, {hole});
  std::vector<Vec2> all = outer;
  all.insert(all.end(), hole.begin(), hole.end());
  ASSERT_EQ(tris.size() % 3, 0u);
  for (std::uint32_t i : tris) ASSERT_LT(i, all.size());
  bool ccw = false;
  EXPECT_NEAR(total_area(all, tris, &ccw), 96, 1e-9);
  EXPECT_TRUE(ccw);
  EXPECT_EQ(tris.size() / 3, 8u);  // n + 2h - 2 triangles for n vertices and h holes

  // Reversed outer, reversed hole: the same coverage.
  std::vector<Vec2> outer_cw(outer.rbegin(), outer.rend());
  std::vector<Vec2> hole_ccw(hole.rbegin(), hole.rend());
  std::vector<Vec2> all2 = outer_cw;
  all2.insert(all2.end(), hole_ccw.begin(), hole_ccw.end());
  EXPECT_NEAR(total_area(all2, triangulate_polygon(outer_cw, {hole_ccw}), &ccw), 96, 1e-9);
  EXPECT_TRUE(ccw);
}

TEST(GeometryKernels, TriangulateMapsRepeatedPointsToTheFirst) {
  // The last point repeats the first (a closed ring as GIS files write it).
  const std::vector<Vec2> ring{{0, 0}, {4, 0}, {4, 3}, {0, 3}, {0, 0}};
  const std::vector<std::uint32_t> tris = triangulate_polygon(ring);
  EXPECT_EQ(tris.size(), 6u);
  for (std::uint32_t i : tris) EXPECT_LT(i, 4u);
  bool ccw = false;
  EXPECT_NEAR(total_area(ring, tris, &ccw), 12, 1e-12);
  EXPECT_TRUE(ccw);
}

TEST(GeometryKernels, TriangulateDegenerateAndCrossingInput) {
  EXPECT_TRUE(triangulate_polygon({{0, 0}, {1, 0}}).empty());
  EXPECT_TRUE(triangulate_polygon({{0, 0}, {1, 1}, {2, 2}}).empty());
  // A hole poking through the outer loop is not a polygon with holes.
  EXPECT_THROW(triangulate_polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{8, 4}, {12, 4}, {12, 6}, {8, 6}}}),
               InputError);
}

bool inside_rect(const std::vector<Vec2>& r, const Vec2& p) {  // r: axis-aligned rectangle corners
  double x0 = r[0][0], x1 = r[0][0], y0 = r[0][1], y1 = r[0][1];
  for (const Vec2& q : r)
    x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
  return p[0] > x0 && p[0] < x1 && p[1] > y0 && p[1] < y1;
}

// Every triangle lies wholly inside or wholly outside each loop: points
// near its corners and edges (strictly inside it) agree with its centroid.
void expect_no_triangle_straddles(const Subdivision& s, const std::vector<std::vector<Vec2>>& loops) {
  static const std::array<std::array<double, 3>, 6> samples{{{0.9, 0.05, 0.05},
                                                             {0.05, 0.9, 0.05},
                                                             {0.05, 0.05, 0.9},
                                                             {0.48, 0.48, 0.04},
                                                             {0.04, 0.48, 0.48},
                                                             {0.48, 0.04, 0.48}}};
  for (std::size_t t = 0; t < s.triangles.size(); t += 3) {
    const Vec2& a = s.points[s.triangles[t]];
    const Vec2& b = s.points[s.triangles[t + 1]];
    const Vec2& c = s.points[s.triangles[t + 2]];
    const Vec2 centroid{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const bool in = inside_rect(loops[l], centroid);
      for (const auto& w : samples) {
        const Vec2 p{w[0] * a[0] + w[1] * b[0] + w[2] * c[0], w[0] * a[1] + w[1] * b[1] + w[2] * c[1]};
        EXPECT_EQ(inside_rect(loops[l], p), in) << "triangle " << t / 3 << " straddles loop " << l;
      }
    }
  }
}

TEST(GeometryKernels, ConstrainedTriangulationOfCrossingRectangles) {
  const std::vector<Vec2> outer{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<std::vector<Vec2>> loops{{{2, 4}, {8, 4}, {8, 6}, {2, 6}}, {{4, 2}, {6, 2}, {6, 8}, {4, 8}}};
  const Subdivision s = constrained_triangulation(outer, loops);
  // Input points first, in order, then the 4 crossings.
  ASSERT_EQ(s.points.size(), 16u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(s.points[i], outer[i]);
  EXPECT_EQ(s.points[4], loops[0][0]);
  EXPECT_EQ(s.points[8], loops[1][0]);
  // Crossings are constructed in floating point (6 may come out as 6 + 2e-16).
  for (const Vec2& crossing : {Vec2{4, 4}, Vec2{4, 6}, Vec2{6, 4}, Vec2{6, 6}}) {
    const auto near = [&](const Vec2& p) { return std::hypot(p[0] - crossing[0], p[1] - crossing[1]) < 1e-12; };
    EXPECT_EQ(std::count_if(s.points.begin() + 12, s.points.end(), near), 1) << crossing[0] << ", " << crossing[1];
  }
  for (std::uint32_t i : s.triangles) ASSERT_LT(i, s.points.size());
  bool ccw = false;
  EXPECT_NEAR(total_area(s.points, s.triangles, &ccw), 100, 1e-9);
  EXPECT_TRUE(ccw);
  expect_no_triangle_straddles(s, loops);
}

TEST(GeometryKernels, ConstrainedTriangulationClipsLoopsToTheOuter) {
  // A loop sticking out of the outer square: only the inside is covered.
  const std::vector<Vec2> outer{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<std::vector<Vec2>> loops{{{8, 8}, {12, 8}, {12, 12}, {8, 12}}};
  const Subdivision s = constrained_triangulation(outer, loops);
  EXPECT_EQ(s.points.size(), 10u);  // 8 inputs + 2 crossings (10,8) and (8,10)
  bool ccw = false;
  EXPECT_NEAR(total_area(s.points, s.triangles, &ccw), 100, 1e-9);
  EXPECT_TRUE(ccw);
  expect_no_triangle_straddles(s, loops);
  EXPECT_TRUE(constrained_triangulation({{0, 0}, {1, 0}}, loops).triangles.empty());
}

}  // namespace
}  // namespace gf::abstraction
