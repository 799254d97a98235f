// Street-tree statistics: which points count as street trees, and their
// spacing along each side of the road.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage/street_stats.h"

namespace {

using gf::coverage::StreetLine;
using gf::geo::Vec2;

// A 200 m road bending at x = 100 (kerb 4 m, verge 3 m): trees every 10 m on
// the north side at 5.5 m, then a 60 m stretch without; every 8 m on the
// south side along the bent part; and points that are no street trees: on
// the carriageway, far inside the block, beyond the road's end.
TEST(StreetStats, CountsVergeTreesAndSpacingsPerSide) {
  const std::vector<StreetLine> streets = {{{{0, 0}, {100, 0}, {200, 100}}, 4.0}};
  std::vector<Vec2> points;
  for (double x = 5; x <= 35; x += 10) points.push_back({x, 5.5});  // 4 trees, 3 gaps of 10
  points.push_back({95, 5.5});                                      // after a 60 m gap: not a spacing
  const double s = 1.0 / std::sqrt(2.0);
  for (int k = 0; k < 5; ++k) {  // south-east of the bent part
    const double t = 10.0 + 8.0 * k;
    points.push_back(Vec2{100 + t * s, t * s} + Vec2{s, -s} * 5.0);  // 5 trees, 4 gaps of 8
  }
  points.push_back({50, 1.0});    // on the carriageway
  points.push_back({50, -30.0});  // in the block
  points.push_back({250, 150});   // past the road's end
  const auto st = gf::coverage::street_tree_stats(streets, points);
  EXPECT_EQ(st.trees, 10u);
  EXPECT_NEAR(st.street_length, 100.0 + 100.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(st.per_100m, 100.0 * 10.0 / st.street_length, 1e-9);
  EXPECT_EQ(st.gaps, 7u);  // 3 of 10 m and 4 of 8 m: the 60 m stretch and the sides' order are not spacings
  EXPECT_NEAR(st.spacing_median, 8.0, 1e-6);
  EXPECT_NEAR(st.spacing_mean, (3 * 10.0 + 4 * 8.0) / 7.0, 1e-6);
}

// Trees on both sides at the same place along the road are two sides'
// trees, not a spacing of zero.
TEST(StreetStats, SidesAreApart) {
  const std::vector<StreetLine> streets = {{{{0, 0}, {100, 0}}, 4.0}};
  std::vector<Vec2> points;
  for (double x = 10; x <= 90; x += 20) points.push_back({x, 5.0}), points.push_back({x, -5.0});
  const auto st = gf::coverage::street_tree_stats(streets, points);
  EXPECT_EQ(st.trees, 10u);
  EXPECT_EQ(st.gaps, 8u);
  EXPECT_NEAR(st.spacing_median, 20.0, 1e-9);
}

}  // namespace
