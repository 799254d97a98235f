#include "geo/street_blocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace gf::geo {
namespace {

// n + 1 horizontal and n + 1 vertical roads, each one long segment, `spacing` apart.
std::vector<Polyline> grid(int n, double spacing) {
  std::vector<Polyline> roads;
  const double end = n * spacing;
  for (int i = 0; i <= n; ++i) {
    roads.push_back({{0.0, i * spacing}, {end, i * spacing}});
    roads.push_back({{i * spacing, 0.0}, {i * spacing, end}});
  }
  return roads;
}

TEST(StreetBlocks, Grid) {
  const std::vector<Polygon> blocks = street_blocks(grid(3, 100.0));
  ASSERT_EQ(blocks.size(), 9u);
  for (const Polygon& b : blocks) {
    EXPECT_NEAR(area(b), 10000.0, 1e-6);
    EXPECT_TRUE(b.holes.empty());
    EXPECT_EQ(b.outer.size(), 4u);
    EXPECT_GT(signed_area(b.outer), 0.0);
  }
  // Sorted by centroid x, then y.
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Vec2 c = centroid(blocks[i]);
    EXPECT_NEAR(c.x, 50.0 + 100.0 * static_cast<double>(i / 3), 1e-9);
    EXPECT_NEAR(c.y, 50.0 + 100.0 * static_cast<double>(i % 3), 1e-9);
  }
}

TEST(StreetBlocks, DeadEndDoesNotChangeBlock) {
  std::vector<Polyline> roads = grid(3, 100.0);
  roads.push_back({{100.0, 150.0}, {160.0, 150.0}, {160.0, 170.0}});  // into the centre block
  roads.push_back({{130.0, 120.0}, {140.0, 125.0}});                  // a loose road inside it
  const std::vector<Polygon> blocks = street_blocks(roads);
  ASSERT_EQ(blocks.size(), 9u);
  for (const Polygon& b : blocks) {
    EXPECT_NEAR(area(b), 10000.0, 1e-6);
    EXPECT_TRUE(b.holes.empty());
  }
  const Polygon& centre = blocks[4];
  EXPECT_NEAR(centroid(centre).x, 150.0, 1e-9);
  EXPECT_NEAR(centroid(centre).y, 150.0, 1e-9);
  EXPECT_EQ(centre.outer.size(), 5u);  // the dead end adds its junction vertex only
}

TEST(StreetBlocks, TJunctions) {
  // A rectangle 200 x 100 split by a road from the bottom edge up to the top
  // edge, and the right half split again by a road ending on that road.
  const std::vector<Polyline> roads = {
      {{0, 0}, {200, 0}, {200, 100}, {0, 100}, {0, 0}},
      {{100, 0}, {100, 100}},
      {{100, 40}, {200, 40}},
  };
  const std::vector<Polygon> blocks = street_blocks(roads);
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_NEAR(area(blocks[0]), 10000.0, 1e-6);  // left, centroid x 50
  EXPECT_NEAR(area(blocks[1]), 4000.0, 1e-6);   // right bottom, centroid (150, 20)
  EXPECT_NEAR(area(blocks[2]), 6000.0, 1e-6);   // right top, centroid (150, 70)
  EXPECT_EQ(blocks[0].outer.size(), 5u);        // four corners and the T-junction at (100, 40)
}

TEST(StreetBlocks, HoleFromIsolatedRingRoad) {
  std::vector<Polyline> roads = {{{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 0}},
                                 {{40, 40}, {60, 40}, {60, 60}, {40, 60}, {40, 40}},
                                 {{60, 50}, {70, 50}}};  // a spur off the ring road
  const std::vector<Polygon> blocks = street_blocks(roads, {.min_area = 1.0, .max_area = 1e6});
  ASSERT_EQ(blocks.size(), 2u);
  double total = 0.0;
  bool found_hole = false;
  for (const Polygon& b : blocks) {
    total += area(b);
    if (!b.holes.empty()) {
      found_hole = true;
      EXPECT_NEAR(area(b), 10000.0 - 400.0, 1e-6);
      ASSERT_EQ(b.holes.size(), 1u);
      EXPECT_EQ(b.holes[0].size(), 5u);  // four corners and the spur's junction
      EXPECT_LT(signed_area(b.holes[0]), 0.0);
    }
  }
  EXPECT_TRUE(found_hole);
  EXPECT_NEAR(total, 10000.0, 1e-6);
}

TEST(StreetBlocks, LoopOnAStalkIsAHole) {
  const std::vector<Polyline> roads = {{{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 0}},
                                       {{0, 50}, {40, 50}},
                                       {{40, 40}, {60, 40}, {60, 60}, {40, 60}, {40, 40}}};
  const std::vector<Polygon> blocks = street_blocks(roads, {.min_area = 1.0, .max_area = 1e6});
  ASSERT_EQ(blocks.size(), 2u);
  const Polygon& big = area(blocks[0]) > area(blocks[1]) ? blocks[0] : blocks[1];
  ASSERT_EQ(big.holes.size(), 1u);
  EXPECT_NEAR(area(big), 9600.0, 1e-6);
  EXPECT_EQ(big.outer.size(), 5u);  // the stalk's junction at (0, 50)
}

TEST(StreetBlocks, AreaLimits) {
  std::vector<Polyline> roads = grid(3, 100.0);
  roads.push_back({{0, 10}, {300, 10}});  // thin 10 m strips along the bottom
  EXPECT_EQ(street_blocks(roads).size(), 12u);
  EXPECT_EQ(street_blocks(roads, {.min_area = 1001.0, .max_area = 5e6}).size(), 9u);
  EXPECT_EQ(street_blocks(roads, {.min_area = 50.0, .max_area = 9000.0}).size(), 6u);
}

TEST(StreetBlocks, EmptyAndDegenerateInput) {
  EXPECT_TRUE(street_blocks({}).empty());
  EXPECT_TRUE(street_blocks({{}, {{1, 1}}, {{2, 2}, {2, 2}}}).empty());
  EXPECT_TRUE(street_blocks({{{0, 0}, {100, 0}}, {{50, -50}, {50, 50}}}).empty());  // a cross encloses nothing
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(street_blocks({{{0, 0}, {nan, 1}}}), InputError);
}

TEST(StreetBlocks, DeterministicOrder) {
  std::vector<Polyline> roads = grid(3, 100.0);
  const std::vector<Polygon> a = street_blocks(roads);
  std::reverse(roads.begin(), roads.end());
  for (Polyline& r : roads) std::reverse(r.begin(), r.end());
  const std::vector<Polygon> b = street_blocks(roads);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(centroid(a[i]).x, centroid(b[i]).x);
    EXPECT_DOUBLE_EQ(centroid(a[i]).y, centroid(b[i]).y);
    EXPECT_DOUBLE_EQ(area(a[i]), area(b[i]));
  }
  const std::vector<Polygon> c = street_blocks(roads);
  ASSERT_EQ(b.size(), c.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_EQ(b[i].outer.size(), c[i].outer.size());
    for (std::size_t k = 0; k < b[i].outer.size(); ++k) {
      EXPECT_EQ(b[i].outer[k].x, c[i].outer[k].x);
      EXPECT_EQ(b[i].outer[k].y, c[i].outer[k].y);
    }
  }
}

}  // namespace
}  // namespace gf::geo
