// Street lots: verges cut from a block between its kerbs and the property
// line, stopping short of junctions, joining along bends of one road.
#include <gtest/gtest.h>

#include <cmath>

#include "geo/validate.h"
#include "ppm/street_lots.h"

namespace {

using gf::geo::Polygon;
using gf::geo::Vec2;
using gf::ppm::StreetLotOptions;
using gf::ppm::StreetRoad;
using gf::ppm::StreetRoads;
using Json = nlohmann::json;

// Distance from p to the polyline.
double to_line(Vec2 p, const std::vector<Vec2>& line) {
  double d = 1e300;
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    d = std::min(d, gf::geo::distance_to_segment(p, line[i], line[i + 1]));
  return d;
}

TEST(StreetLots, WidthsAndWhichRoadsTakeTrees) {
  EXPECT_DOUBLE_EQ(gf::ppm::carriageway_half_width({{"highway", "residential"}, {"width", "7 m"}}), 3.5);
  EXPECT_DOUBLE_EQ(gf::ppm::carriageway_half_width({{"highway", "primary"}, {"lanes", "4"}}), 6.0);
  EXPECT_DOUBLE_EQ(gf::ppm::carriageway_half_width({{"highway", "residential"}}), 4.0);
  EXPECT_DOUBLE_EQ(gf::ppm::carriageway_half_width({{"highway", "primary"}}), 7.5);
  EXPECT_DOUBLE_EQ(gf::ppm::carriageway_half_width({{"highway", "residential"}, {"width", "0.3"}}), 4.0);  // nonsense
  EXPECT_TRUE(gf::ppm::takes_street_trees({{"highway", "residential"}}));
  EXPECT_FALSE(gf::ppm::takes_street_trees({{"highway", "motorway"}}));
  EXPECT_FALSE(gf::ppm::takes_street_trees({{"highway", "service"}}));
  EXPECT_FALSE(gf::ppm::takes_street_trees({{"highway", "tertiary"}, {"sidewalk", "no"}}));
}

// A 120 m block between four streets that cross at its corners (4 arms
// each): four verges 3 m wide from the 4 m kerb, each stopping 8 m (the
// junction clearance, more than the 7 m the right-angled corner needs) short
// of the corners; the private part is the block 7 m in.
TEST(StreetLots, SquareBlockBetweenCrossingStreets) {
  std::vector<StreetRoad> roads;
  for (double c : {0.0, 120.0}) {
    roads.push_back({{{c, -50}, {c, 170}}, 4.0, true});
    roads.push_back({{{-50, c}, {170, c}}, 4.0, true});
  }
  const StreetRoads index(roads);
  Polygon block;
  block.outer = {{0, 0}, {120, 0}, {120, 120}, {0, 120}};
  const StreetLotOptions o;
  const auto split = gf::ppm::split_block(block, index, o);
  ASSERT_EQ(split.street.size(), 4u);
  for (const Polygon& s : split.street) {
    EXPECT_TRUE(gf::geo::polygon_problem(s).empty());
    EXPECT_NEAR(gf::geo::area(s), (120.0 - 2 * 8.0) * 3.0, 1e-6);
    for (Vec2 p : s.outer) {
      double d = 1e300;
      for (const StreetRoad& r : roads) d = std::min(d, to_line(p, r.line));
      EXPECT_GE(d, 4.0 - 1e-9);
      EXPECT_LE(d, 7.0 + 1e-9);
      // 8 m from the corner along the road: at least 8 m from both roads' meeting point.
      for (Vec2 corner : block.outer)
        EXPECT_GE(std::max(std::abs(p.x - corner.x), std::abs(p.y - corner.y)), 8.0 - 1e-9);
    }
  }
  ASSERT_EQ(split.remnant.size(), 1u);
  EXPECT_NEAR(gf::geo::area(split.remnant[0]), 106.0 * 106.0, 1e-6);
  EXPECT_DOUBLE_EQ(split.depth, 7.0);
}

// One road bending gently at a vertex (two arms) makes one verge through
// the bend; a road meeting the block's edge from outside (a T, three arms)
// splits that verge with a gap of twice the clearance; an edge on no road
// (the extract's frame) and a road without sidewalks take no verge.
TEST(StreetLots, BendsJunctionsFrameAndNoSidewalk) {
  std::vector<StreetRoad> roads = {
      {{{0, 0}, {60, 0}, {120, 10}}, 4.0, true},  // south, bending by 9.5 degrees at (60, 0)
      {{{120, 10}, {120, 120}}, 5.0, false},      // east: no sidewalk
      {{{30, -60}, {30, 0}}, 4.0, true},          // meets the south road at (30, 0): a T
  };
  const StreetRoads index(roads);
  Polygon block;
  block.outer = {{0, 0}, {30, 0}, {60, 0}, {120, 10}, {120, 120}, {0, 120}};  // north and west: the frame
  const auto split = gf::ppm::split_block(block, index, StreetLotOptions{});
  // South: a run from (0, 0) to (30, 0) (16 m past clearances at a frame corner and the T: too short? 30 - 8 - 8 = 14
  // >= 6) and a run from (30, 0) through the bend to (120, 10).
  ASSERT_EQ(split.street.size(), 2u);
  for (const Polygon& s : split.street) EXPECT_TRUE(gf::geo::polygon_problem(s).empty());
  // No verge within 8 m of the T along the road, on either side of it.
  for (const Polygon& s : split.street)
    for (Vec2 p : s.outer) EXPECT_GE(std::abs(p.x - 30.0), 8.0 - 1e-6) << p.x << " " << p.y;
  // The bend is inside the second run (no gap there): a vertex near x = 60.
  bool through_bend = false;
  for (Vec2 p : split.street[1].outer) through_bend |= std::abs(p.x - 60.0) < 1.0;
  EXPECT_TRUE(through_bend);
  // The east road has no verge but sets the depth (5 + 3).
  EXPECT_DOUBLE_EQ(split.depth, 8.0);
  for (const Polygon& s : split.street)
    for (Vec2 p : s.outer) EXPECT_LT(p.x, 120.0 - 5.0);
}

// A driveway (a service road) that meets a verge from inside the block does
// not stop it; where the block turns into one, the verge stops at the
// driveway's kerb and the driveway clearance, not the junction clearance.
TEST(StreetLots, Driveways) {
  std::vector<StreetRoad> roads;
  for (double c : {0.0, 120.0}) {
    roads.push_back({{{c, -50}, {c, 170}}, 4.0, true});
    roads.push_back({{{-50, c}, {170, c}}, 4.0, true});
  }
  roads.push_back({{{60, 0}, {60, 40}}, 2.5, false, true});  // into the block, a dead end
  const StreetRoads index(roads);
  Polygon block;
  block.outer = {{0, 0}, {60, 0}, {120, 0}, {120, 120}, {0, 120}};
  const auto through = gf::ppm::split_block(block, index, StreetLotOptions{});
  ASSERT_EQ(through.street.size(), 4u);
  for (const Polygon& s : through.street) EXPECT_NEAR(gf::geo::area(s), 104.0 * 3.0, 1e-6);

  // A block between the south street and a driveway along x = 60 that links
  // the south and north streets.
  std::vector<StreetRoad> linked = roads;
  linked.back() = {{{60, 0}, {60, 120}}, 2.5, false, true};
  const StreetRoads index2(linked);
  Polygon west;
  west.outer = {{0, 0}, {60, 0}, {60, 120}, {0, 120}};
  const auto split = gf::ppm::split_block(west, index2, StreetLotOptions{});
  ASSERT_EQ(split.street.size(), 3u);  // south, west, north; none along the driveway
  // South: from 8 m past the crossing at x = 0 to 4 m (2.5 + 1.5) before the driveway.
  double min_x = 1e300, max_x = -1e300;
  for (Vec2 p : split.street[0].outer) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
  EXPECT_NEAR(min_x, 8.0, 1e-9);
  EXPECT_NEAR(max_x, 56.0, 1e-9);
}

// Lots are written in lon/lat to about a centimetre: a polygon with two
// edges a centimetre apart could cross once rounded and is refused.
TEST(StreetLots, RobustPolygonsKeepAMargin) {
  Polygon square;
  square.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_TRUE(gf::ppm::robust_polygon(square, 0.05));
  Polygon pinched;  // a notch whose tip comes 1 cm from the opposite edge
  pinched.outer = {{0, 0}, {10, 0}, {10, 10}, {5.01, 10}, {5, 0.01}, {4.99, 10}, {0, 10}};
  ASSERT_TRUE(gf::geo::polygon_problem(pinched).empty());  // valid as it is
  EXPECT_FALSE(gf::ppm::robust_polygon(pinched, 0.05));
  EXPECT_TRUE(gf::ppm::robust_polygon(pinched, 0.001));
  Polygon doubled;  // a vertex 2 cm from the one before is dropped, not refused
  doubled.outer = {{0, 0}, {10, 0}, {10, 0.02}, {10, 10}, {0, 10}};
  EXPECT_TRUE(gf::ppm::robust_polygon(doubled, 0.05));
  EXPECT_EQ(doubled.outer.size(), 4u);
}

}  // namespace
