// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <tbb/global_control.h>

#include "core/error.h"
#include "lod/metrics.h"

namespace {

using gf::mesh::Element;
using gf::mesh::Model;
using gf::mesh::Vec3;
using Masks = std::vector<std::vector<std::uint8_t>>;

const double kSin10 = std::sin(10.0 * 3.14159265358979323846 / 180.0);

// An n x n grid of quads on origin + s u + t v (s, t in [0, 1]), facing u x v.
void add_patch(Element& e, Vec3 origin, Vec3 u, Vec3 v, int n) {
  const auto base = static_cast<std::uint32_t>(e.positions.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
      e.positions.push_back(
          {origin[0] + s * u[0] + t * v[0], origin[1] + s * u[1] + t * v[1], origin[2] + s * u[2] + t * v[2]});
    }
  const auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (std::uint32_t k : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)})
        e.triangles.push_back(k);
}

// Box [lo, lo + size], outward faces, each face cut into n x n quads.
Element box(Vec3 lo, Vec3 size, int n = 1) {
  Element e;
  const Vec3 x{size[0], 0, 0}, y{0, size[1], 0}, z{0, 0, size[2]};
  const auto at = [&](double a, double b, double c) {
    return Vec3{lo[0] + a * size[0], lo[1] + b * size[1], lo[2] + c * size[2]};
  };
  add_patch(e, at(0, 0, 0), z, y, n);  // -x
  add_patch(e, at(1, 0, 0), y, z, n);  // +x
  add_patch(e, at(0, 0, 0), x, z, n);  // -y
  add_patch(e, at(0, 1, 0), z, x, n);  // +y
  add_patch(e, at(0, 0, 0), y, x, n);  // -z
  add_patch(e, at(0, 0, 1), x, y, n);  // +z
  return e;
}

Model model_of(std::vector<Element> elements) {
  Model m;
  for (Element& e : elements) {
    e.id = static_cast<std::uint32_t>(m.elements.size());
    e.name = "e" + std::to_string(e.id);
    m.elements.push_back(std::move(e));
  }
  return m;
}

// --- surface_distances -----------------------------------------------------

TEST(LodMetricsDistances, IdenticalModelsAreZero) {
  const Model m = model_of({box({0, 0, 0}, {2, 1, 3}, 4), box({0.5, 0.2, 3}, {1, 0.5, 0.5})});
  const gf::lod::Distances d = gf::lod::surface_distances(m, m, 20000, 3);
  EXPECT_LT(d.hausdorff, 1e-9);
  EXPECT_LT(d.mean, 1e-9);
}

// A = [0,1]^3, B = A + (0.1, 0, 0). Exact Hausdorff 0.1 (A's face x = 0 lies
// 0.1 from B's face x = 0.1, and symmetrically). Exact mean, per direction:
// face x = 0: 0.1; face x = 1 (inside B): E[min(0.1, distance to the square's
// edge)] = (1 - 0.8^3) / 6; each side face: its strip x < 0.1 at 0.1 - x,
// 0.1^2 / 2; over the area 6: (0.1 + 0.488 / 6 + 4 x 0.005) / 6 = 0.0335556.
TEST(LodMetricsDistances, ShiftedUnitBox) {
  const double exact_mean = (0.1 + 0.488 / 6 + 0.02) / 6;
  for (int n : {1, 30}) {  // B as 12 triangles, then 10,800: a fine grid
    const Model a = model_of({box({0, 0, 0}, {1, 1, 1})});
    const Model b = model_of({box({0.1, 0, 0}, {1, 1, 1}, n)});
    const gf::lod::Distances d = gf::lod::surface_distances(a, b, 20000, 1);
    std::printf("n = %d: Hausdorff %.9f (exact 0.1), mean %.6f (exact %.6f)\n", n, d.hausdorff, d.mean, exact_mean);
    EXPECT_NEAR(d.hausdorff, 0.1, 1e-3);
    EXPECT_LE(d.hausdorff, 0.1 + 1e-12);
    EXPECT_NEAR(d.mean, exact_mean, 1.5e-3);
  }
}

// Every point of a plate lies 5 m below a finely cut copy: the queries start
// outside the copy's (flat) grid and must search its rings.
TEST(LodMetricsDistances, PlateBelowFinePlate) {
  Element coarse, fine;
  add_patch(coarse, {0, 0, 0}, {10, 0, 0}, {0, 10, 0}, 1);
  add_patch(fine, {0, 0, 5}, {10, 0, 0}, {0, 10, 0}, 100);
  const gf::lod::Distances d = gf::lod::surface_distances(model_of({coarse}), model_of({fine}), 5000, 2);
  EXPECT_NEAR(d.hausdorff, 5.0, 1e-9);
  EXPECT_NEAR(d.mean, 5.0, 1e-9);
}

// A part 49 m away that the other model dropped: its face x = 51 is 50 m
// from the kept box's face x = 1; the far box's mean distance is 49.5 and it
// holds half of A's area, B -> A is 0: mean (24.75 + 0) / 2.
TEST(LodMetricsDistances, DroppedFarPart) {
  const Model a = model_of({box({0, 0, 0}, {1, 1, 1}), box({50, 0, 0}, {1, 1, 1})});
  const Model b = model_of({box({0, 0, 0}, {1, 1, 1}, 20)});
  const gf::lod::Distances d = gf::lod::surface_distances(a, b, 20000, 5);
  EXPECT_NEAR(d.hausdorff, 50.0, 1e-9);
  EXPECT_NEAR(d.mean, 12.375, 0.5);
}

TEST(LodMetricsDistances, SameForAnyThreadCount) {
  const Model a = model_of({box({0, 0, 0}, {3, 2, 1}, 10)});
  const Model b = model_of({box({0.05, -0.1, 0}, {3, 2.2, 1.3}, 7)});
  const gf::lod::Distances many = gf::lod::surface_distances(a, b, 30000, 9);
  gf::lod::Distances one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = gf::lod::surface_distances(a, b, 30000, 9);
  }
  EXPECT_EQ(many.hausdorff, one.hausdorff);
  EXPECT_EQ(many.mean, one.mean);
  EXPECT_NE(gf::lod::surface_distances(a, b, 30000, 10).mean, many.mean);  // the seed matters
}

TEST(LodMetricsDistances, EmptyModels) {
  const double inf = std::numeric_limits<double>::infinity();
  const Model empty, cube = model_of({box({0, 0, 0}, {1, 1, 1})});
  Element flat;  // triangles of zero area only: nothing to sample
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {0, 1, 2, 0, 0, 1};
  const Model degenerate = model_of({flat, Element{}});

  gf::lod::Distances d = gf::lod::surface_distances(empty, empty);
  EXPECT_EQ(d.hausdorff, 0.0);
  EXPECT_EQ(d.mean, 0.0);
  d = gf::lod::surface_distances(degenerate, empty);
  EXPECT_EQ(d.hausdorff, 0.0);
  d = gf::lod::surface_distances(empty, cube);
  EXPECT_EQ(d.hausdorff, inf);
  EXPECT_EQ(d.mean, inf);
  d = gf::lod::surface_distances(cube, degenerate);
  EXPECT_EQ(d.hausdorff, inf);
  EXPECT_EQ(d.mean, inf);

  EXPECT_THROW(gf::lod::surface_distances(cube, cube, 0), gf::InputError);
  Model broken = cube;
  broken.elements[0].triangles[4] = 99;
  EXPECT_THROW(gf::lod::surface_distances(broken, cube), gf::InputError);
}

// --- make_views --------------------------------------------------------------

void expect_unit_and_not_below(const gf::lod::ViewSet& v) {
  for (const Vec3& d : v.directions) {
    EXPECT_NEAR(std::hypot(d[0], d[1], d[2]), 1.0, 1e-12);
    EXPECT_LE(d[2], kSin10 + 1e-12);
  }
}

TEST(LodMetricsViews, DartsLookDownOrLevel) {
  const Model cube = model_of({box({0, 0, 0}, {1, 1, 1})});
  const gf::lod::ViewSet v = gf::lod::make_views(cube, 32, 64, 7);
  ASSERT_EQ(v.directions.size(), 32u + 4u);  // four walls of 1/6 of the area each
  EXPECT_EQ(v.resolution, 64);
  EXPECT_NEAR(v.radius, std::sqrt(3.0) / 2, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v.centre[k], 0.5, 1e-12);
  expect_unit_and_not_below(v);
  // Spread: some views look steeply down, some nearly level, none coincide.
  int steep = 0, level = 0;
  for (std::size_t i = 0; i < 32; ++i) {
    steep += v.directions[i][2] < -0.8;
    level += std::abs(v.directions[i][2]) < 0.2;
    for (std::size_t j = 0; j < i; ++j) {
      const Vec3 &p = v.directions[i], &q = v.directions[j];
      EXPECT_LT(p[0] * q[0] + p[1] * q[1] + p[2] * q[2], 0.99);
    }
  }
  EXPECT_GT(steep, 0);
  EXPECT_GT(level, 0);

  EXPECT_EQ(gf::lod::make_views(cube, 32, 64, 7).directions, v.directions);
  EXPECT_NE(gf::lod::make_views(cube, 32, 64, 8).directions, v.directions);
  expect_unit_and_not_below(gf::lod::make_views(cube, 300, 16, 3));
}

TEST(LodMetricsViews, BuildingWalls) {
  // 10 x 4 x 6 m: walls of 60, 60, 24, 24 m^2 of 248, all above 5 %; in bin
  // order (normal azimuth 0, 90, 180, 270 degrees), each looking against it.
  const Model building = model_of({box({100, 200, 0}, {10, 4, 6}, 3)});
  const gf::lod::ViewSet walls = gf::lod::make_views(building, 0);
  const std::vector<Vec3> expected{{-1, 0, 0}, {0, -1, 0}, {1, 0, 0}, {0, 1, 0}};
  ASSERT_EQ(walls.directions.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(walls.directions[i][2], 0.0);  // horizontal
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(walls.directions[i][k], expected[i][k], 1e-12);
  }
  const gf::lod::ViewSet all = gf::lod::make_views(building, 16);
  ASSERT_EQ(all.directions.size(), 20u);
  expect_unit_and_not_below(all);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(all.directions[16 + i], walls.directions[i]);

  // A 0.5 m thick slab: its ends (3 m^2 of 136) are below 5 %.
  const gf::lod::ViewSet slab = gf::lod::make_views(model_of({box({0, 0, 0}, {10, 0.5, 6})}), 0);
  ASSERT_EQ(slab.directions.size(), 2u);
  EXPECT_NEAR(slab.directions[0][1], -1.0, 1e-12);
  EXPECT_NEAR(slab.directions[1][1], 1.0, 1e-12);
}

TEST(LodMetricsViews, EmptyFrameAndBadArguments) {
  const gf::lod::ViewSet v = gf::lod::make_views(Model{}, 8, 32);
  EXPECT_EQ(v.directions.size(), 8u);
  EXPECT_EQ(v.radius, 1.0);
  EXPECT_EQ(v.centre, (Vec3{0, 0, 0}));
  expect_unit_and_not_below(v);
  EXPECT_TRUE(gf::lod::make_views(Model{}, 0).directions.empty());
  EXPECT_THROW(gf::lod::make_views(Model{}, -1), gf::InputError);
  EXPECT_THROW(gf::lod::make_views(Model{}, 8, 0), gf::InputError);
}

// --- silhouettes -------------------------------------------------------------

std::size_t covered(const std::vector<std::uint8_t>& mask) {
  std::size_t n = 0;
  for (std::uint8_t p : mask) n += p != 0;
  return n;
}

TEST(LodMetricsSilhouettes, IdenticalModelsMatchEverywhere) {
  const Model m = model_of({box({0, 0, 0}, {4, 2, 3}), box({1, 0.5, 3}, {1, 1, 2})});
  const gf::lod::ViewSet views = gf::lod::make_views(m, 16, 64, 2);
  const Masks a = gf::lod::silhouettes(m, views), b = gf::lod::silhouettes(m, views);
  ASSERT_EQ(a.size(), views.directions.size());
  for (const auto& mask : a) {
    EXPECT_EQ(mask.size(), 64u * 64u);
    EXPECT_GT(covered(mask), 0u);
    EXPECT_LT(covered(mask), mask.size());
  }
  const gf::lod::SilhouetteStats s = gf::lod::silhouette_iou(a, b);
  ASSERT_EQ(s.per_view.size(), a.size());
  for (double iou : s.per_view) EXPECT_EQ(iou, 1.0);
  EXPECT_EQ(s.mean, 1.0);
  EXPECT_EQ(s.p5, 1.0);
  EXPECT_EQ(s.min, 1.0);
}

TEST(LodMetricsSilhouettes, TwiceAsTallFromTheSide) {
  const Model low = model_of({box({0, 0, 0}, {1, 1, 1})}), tall = model_of({box({0, 0, 0}, {1, 1, 2})});
  const gf::lod::ViewSet views = gf::lod::make_views(tall, 8, 128, 4);  // the shared frame
  ASSERT_EQ(views.directions.size(), 8u + 4u);
  const Masks a = gf::lod::silhouettes(low, views), b = gf::lod::silhouettes(tall, views);
  const gf::lod::SilhouetteStats s = gf::lod::silhouette_iou(a, b);
  for (std::size_t i = 8; i < 12; ++i) {  // the wall views: 1 m^2 against 2 m^2
    std::printf("wall view %zu: IoU %.4f\n", i - 8, s.per_view[i]);
    EXPECT_NEAR(s.per_view[i], 0.5, 0.02);
    // The low box covers 1 m^2 of the (2 radius)^2 image.
    const double pixel = 2 * views.radius / views.resolution;
    EXPECT_NEAR(static_cast<double>(covered(a[i])) * pixel * pixel, 1.0, 0.03);
  }
  for (double iou : s.per_view) {
    EXPECT_GT(iou, 0.3);
    EXPECT_LT(iou, 1.0);  // the tall box shows more from every side
  }
  EXPECT_LE(s.min, s.p5);
  EXPECT_LE(s.p5, s.mean);
}

TEST(LodMetricsSilhouettes, SameForAnyThreadCountAndElementIds) {
  Model m = model_of({box({0, 0, 0}, {2, 1, 1}), box({0.5, 0.5, 1}, {0.5, 0.5, 3})});
  const gf::lod::ViewSet views = gf::lod::make_views(m, 6, 48, 1);
  const Masks many = gf::lod::silhouettes(m, views);
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(gf::lod::silhouettes(m, views), many);
  }
  m.elements[0].id = 7;  // ids out of order, as a decimator may leave them
  m.elements[1].id = 7;
  EXPECT_EQ(gf::lod::silhouettes(m, views), many);
}

TEST(LodMetricsSilhouettes, EmptyModels) {
  const Model cube = model_of({box({0, 0, 0}, {1, 1, 1})});
  const gf::lod::ViewSet views = gf::lod::make_views(cube, 5, 32);
  const Masks none = gf::lod::silhouettes(Model{}, views), some = gf::lod::silhouettes(cube, views);
  ASSERT_EQ(none.size(), views.directions.size());
  for (const auto& mask : none) {
    EXPECT_EQ(mask.size(), 32u * 32u);
    EXPECT_EQ(covered(mask), 0u);
  }
  EXPECT_EQ(gf::lod::silhouette_iou(none, none).min, 1.0);
  const gf::lod::SilhouetteStats s = gf::lod::silhouette_iou(none, some);
  for (double iou : s.per_view) EXPECT_EQ(iou, 0.0);
  EXPECT_EQ(s.mean, 0.0);
  EXPECT_TRUE(gf::lod::silhouettes(cube, gf::lod::ViewSet{}).empty());  // no directions

  gf::lod::ViewSet bad = views;
  bad.resolution = 0;
  EXPECT_THROW(gf::lod::silhouettes(cube, bad), gf::InputError);
  bad = views;
  bad.radius = 0;
  EXPECT_THROW(gf::lod::silhouettes(cube, bad), gf::InputError);
  bad = views;
  bad.directions[0] = {0, 0, 0};
  EXPECT_THROW(gf::lod::silhouettes(cube, bad), gf::InputError);
}

// --- silhouette_iou -----------------------------------------------------------

TEST(LodMetricsIoU, StatisticsOverViews) {
  // 41 views; in view i, a covers the first i + 10 of b's 100 pixels: IoU (i + 10) / 100.
  Masks a, b;
  double sum = 0;
  for (int i = 40; i >= 0; --i) {  // unsorted on purpose
    std::vector<std::uint8_t> ma(200, 0), mb(200, 0);
    for (int p = 0; p < 100; ++p) mb[p] = 1;
    for (int p = 0; p < i + 10; ++p) ma[p] = 1;
    a.push_back(ma);
    b.push_back(mb);
    sum += (i + 10) / 100.0;
  }
  const gf::lod::SilhouetteStats s = gf::lod::silhouette_iou(a, b);
  ASSERT_EQ(s.per_view.size(), 41u);
  EXPECT_DOUBLE_EQ(s.per_view[0], 0.50);
  EXPECT_DOUBLE_EQ(s.per_view[40], 0.10);
  EXPECT_DOUBLE_EQ(s.mean, sum / 41);
  EXPECT_DOUBLE_EQ(s.p5, 0.12);  // sorted[floor(0.05 x 40)] = sorted[2]
  EXPECT_DOUBLE_EQ(s.min, 0.10);

  const gf::lod::SilhouetteStats none = gf::lod::silhouette_iou({}, {});
  EXPECT_TRUE(none.per_view.empty());
  EXPECT_EQ(none.mean, 1.0);
  EXPECT_EQ(none.p5, 1.0);
  EXPECT_EQ(none.min, 1.0);

  EXPECT_THROW(gf::lod::silhouette_iou(a, Masks(b.begin(), b.end() - 1)), gf::InputError);
  Masks shorter = b;
  shorter[3].pop_back();
  EXPECT_THROW(gf::lod::silhouette_iou(a, shorter), gf::InputError);
}

// --- view_buffers / compare_buffers --------------------------------------------

using Buffers = std::vector<gf::lod::ViewBuffers>;

TEST(LodBuffers, IdenticalModels) {
  const Model m = model_of({box({0, 0, 0}, {4, 2, 3}, 2), box({1, 0.5, 3}, {1, 1, 2})});
  const gf::lod::ViewSet views = gf::lod::make_views(m, 12, 64, 2);
  const Buffers a = gf::lod::view_buffers(m, views), b = gf::lod::view_buffers(m, views);
  const Masks masks = gf::lod::silhouettes(m, views);
  ASSERT_EQ(a.size(), views.directions.size());
  for (std::size_t v = 0; v < a.size(); ++v) {
    EXPECT_EQ(a[v].hit, masks[v]);  // the same rays as the silhouettes
    const Vec3& d = views.directions[v];
    for (std::size_t p = 0; p < a[v].hit.size(); ++p) {
      if (a[v].hit[p] == 0) {
        EXPECT_EQ(a[v].element[p], -1);
        continue;
      }
      const auto& n = a[v].normal[p];
      EXPECT_NEAR(std::hypot(n[0], n[1], n[2]), 1.0, 1e-6);
      EXPECT_GE(-(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]), 0.0);  // toward the viewer
      EXPECT_TRUE(a[v].element[p] == 0 || a[v].element[p] == 1);
      EXPECT_GT(a[v].depth[p], 0.0f);
      EXPECT_LT(a[v].depth[p], 4 * views.radius);
    }
  }
  const double diagonal = 2 * views.radius;
  const gf::lod::BufferStats s = gf::lod::compare_buffers(a, b, diagonal);
  EXPECT_EQ(s.depth_share, 0.0);
  EXPECT_EQ(s.n10, 0.0);
  EXPECT_LT(s.normal_mean_deg, 1e-3);
  EXPECT_EQ(s.edge_f1, 1.0);

  // Deterministic whatever the thread count, and for out-of-order ids.
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    const Buffers one = gf::lod::view_buffers(m, views);
    for (std::size_t v = 0; v < a.size(); ++v) {
      EXPECT_EQ(one[v].hit, a[v].hit);
      EXPECT_EQ(one[v].depth, a[v].depth);
      EXPECT_EQ(one[v].normal, a[v].normal);
      EXPECT_EQ(one[v].element, a[v].element);
    }
  }

  // A model that is not there: no pixel hit in both, every edge missed.
  const Buffers none = gf::lod::view_buffers(Model{}, views);
  const gf::lod::BufferStats e = gf::lod::compare_buffers(a, none, diagonal);
  EXPECT_EQ(e.depth_share, 0.0);
  EXPECT_EQ(e.n10, 0.0);
  EXPECT_EQ(e.edge_f1, 0.0);
  EXPECT_EQ(gf::lod::compare_buffers(none, none, diagonal).edge_f1, 1.0);
  EXPECT_EQ(gf::lod::compare_buffers({}, {}, diagonal).edge_f1, 1.0);

  EXPECT_THROW(gf::lod::compare_buffers(a, b, 0.0), gf::InputError);
  EXPECT_THROW(gf::lod::compare_buffers(a, Buffers(b.begin(), b.end() - 1), diagonal), gf::InputError);
  Buffers shorter = b;
  shorter[2].depth.pop_back();
  EXPECT_THROW(gf::lod::compare_buffers(a, shorter, diagonal), gf::InputError);
  gf::lod::ViewSet bad = views;
  bad.directions[0] = {0, 0, 0};
  EXPECT_THROW(gf::lod::view_buffers(m, bad), gf::InputError);
}

// The unit box, its top face a separate element; the tilted copy raises the
// top's edge x = 1 by tan 15 deg (all vertices there, so the box stays
// closed: the +x face grows, the +-y faces become planar trapezoids, only the
// top's normal turns, by 15 degrees). Every pixel that saw the top of the
// untilted box and is hit in both now sees a surface 15 (the tilted top) or
// 90 (the taller sides) degrees off; no other pixel's normal changes.
TEST(LodBuffers, TiltedTopFace) {
  Element sides, top;
  {
    const Element all = box({0, 0, 0}, {1, 1, 1});  // six faces of 4 vertices, 2 triangles; +z last
    sides.positions.assign(all.positions.begin(), all.positions.begin() + 20);
    sides.triangles.assign(all.triangles.begin(), all.triangles.begin() + 30);
    add_patch(top, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 2);
  }
  const Model flat = model_of({sides, top});
  Model tilted = flat;
  const double h = std::tan(15.0 * 3.14159265358979323846 / 180.0);
  for (Element& e : tilted.elements)
    for (Vec3& p : e.positions) {
      if (p[0] == 1.0 && p[2] == 1.0)
        p[2] = 1.0 + h;
      else if (p[2] == 1.0)
        p[2] = 1.0 + h * p[0];  // the top's inner vertices: stay on its plane
    }
  const gf::lod::ViewSet views = gf::lod::make_views(tilted, 24, 128, 3);
  const Buffers a = gf::lod::view_buffers(flat, views), b = gf::lod::view_buffers(tilted, views);
  const double diagonal = std::sqrt(3.0);
  int seen = 0;
  double expected_sum = 0;
  std::size_t covered_views = 0;
  double max_error = 0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    std::size_t both = 0, on_top = 0;
    for (std::size_t p = 0; p < a[v].hit.size(); ++p) {
      if (a[v].hit[p] == 0 || b[v].hit[p] == 0) continue;
      ++both;
      on_top += a[v].element[p] == 1;
    }
    if (both == 0) continue;
    ++covered_views;
    const double expected = static_cast<double>(on_top) / static_cast<double>(both);
    expected_sum += expected;
    const gf::lod::BufferStats s = gf::lod::compare_buffers({a[v]}, {b[v]}, diagonal);
    if (on_top > 0) {
      ++seen;
      EXPECT_NEAR(s.n10, expected, 0.02) << "view " << v;
      max_error = std::max(max_error, std::abs(s.n10 - expected));
      EXPECT_GT(s.normal_mean_deg, 15.0 * expected - 0.5);
    } else {
      EXPECT_LT(s.n10, 0.02) << "view " << v;
    }
  }
  EXPECT_GT(seen, 5);
  const gf::lod::BufferStats all = gf::lod::compare_buffers(a, b, diagonal);
  std::printf("tilted top: %d of %zu views see it; n10 %.4f (expected %.4f), mean %.2f deg, depth %.4f, edge F1 %.4f\n",
              seen, covered_views, all.n10, expected_sum / static_cast<double>(covered_views), all.normal_mean_deg,
              all.depth_share, all.edge_f1);
  std::printf("tilted top: largest per-view n10 error %.5f\n", max_error);
  EXPECT_NEAR(all.n10, expected_sum / static_cast<double>(covered_views), 0.02);
  EXPECT_GT(all.n10, 0.0);
  EXPECT_LT(all.edge_f1, 1.0);
  EXPECT_GT(all.edge_f1, 0.5);
}

// A box 0.1 m nearer the camera, seen along the shift: every pixel hit in
// both is 0.1 m shallower, above 0.5 % of a small diagonal, below a large one.
TEST(LodBuffers, ShiftedTowardTheCamera) {
  const Model a = model_of({box({0, 0, 0}, {1, 1, 1})}), b = model_of({box({-0.1, 0, 0}, {1, 1, 1})});
  gf::lod::ViewSet views;
  views.centre = {0.5, 0.5, 0.5};
  views.radius = 1;
  views.resolution = 64;
  views.directions = {{1, 0, 0}};  // looking +x: the camera is toward -x
  const Buffers ba = gf::lod::view_buffers(a, views), bb = gf::lod::view_buffers(b, views);
  std::size_t hits = 0;
  for (std::size_t p = 0; p < ba[0].hit.size(); ++p) {
    if (ba[0].hit[p] == 0) continue;
    ++hits;
    EXPECT_NEAR(ba[0].depth[p], 1.5, 1e-5);  // from x = 0.5 - 2 to the face x = 0
    EXPECT_NEAR(bb[0].depth[p], 1.4, 1e-5);
    EXPECT_NEAR(ba[0].normal[p][0], -1.0f, 1e-6);
  }
  EXPECT_EQ(hits, 32u * 32u);  // 1 m of the 2 m image
  const gf::lod::BufferStats near = gf::lod::compare_buffers(ba, bb, std::sqrt(3.0));
  EXPECT_NEAR(near.depth_share, 1.0, 1e-12);
  EXPECT_EQ(near.n10, 0.0);
  EXPECT_EQ(near.edge_f1, 1.0);
  EXPECT_EQ(gf::lod::compare_buffers(ba, bb, 100.0).depth_share, 0.0);  // 0.1 m < 0.5 m
}

}  // namespace
