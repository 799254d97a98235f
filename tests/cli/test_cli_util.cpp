// Self-tests of the checkers in cli_util: each must catch the violation it
// is named after, so that a passing end-to-end test means something.
#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::Plant;

cli::Input square_site() {
  cli::Input in;
  cli::InLot lot;
  lot.id = "L";
  lot.zone = "residential";
  lot.shape = {gf::geo::Polygon{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}, {{{8, 8}, {12, 8}, {12, 12}, {8, 12}}}}};
  in.lots.push_back(lot);
  cli::InBuilding b;
  b.id = "B";
  b.footprint = {gf::geo::Polygon{{{2, 2}, {5, 2}, {5, 5}, {2, 5}}, {}}};
  b.doors = {{2, 3.5}};  // west wall
  b.windows = {{5, 3.5}};
  in.buildings.push_back(b);
  return in;
}

Plant plant(const std::string& id, double x, double y, double r = 1.0) {
  Plant p;
  p.id = id;
  p.lot_id = "L";
  p.p = {x, y};
  p.radius = r;
  return p;
}

TEST(CliUtilSelfTest, InsideLotsCatchesOutsideAndHole) {
  const cli::Input in = square_site();
  EXPECT_EQ(cli::check_inside_lots({plant("a", 15, 15), plant("edge", 20.0005, 10)}, in), "");
  EXPECT_NE(cli::check_inside_lots({plant("out", 21, 10)}, in), "");
  EXPECT_NE(cli::check_inside_lots({plant("hole", 10, 10)}, in), "");
  Plant stray = plant("stray", 15, 15);
  stray.lot_id = "nope";
  EXPECT_NE(cli::check_inside_lots({stray}, in), "");
}

TEST(CliUtilSelfTest, EnvelopeCatchesBuildingWallDoorAndWindow) {
  const cli::Input in = square_site();
  EXPECT_EQ(cli::check_building_envelopes({plant("far", 15, 15)}, in), "");
  EXPECT_NE(cli::check_building_envelopes({plant("inside", 3, 3)}, in), "");
  EXPECT_NE(cli::check_building_envelopes({plant("wall", 2, 6.5)}, in), "");      // 1.5 m from the top wall
  EXPECT_NE(cli::check_building_envelopes({plant("door", -3.5, 3.5)}, in), "");   // 5.5 m from the door and the wall
  EXPECT_NE(cli::check_building_envelopes({plant("window", 7.5, 3.5)}, in), "");  // 2.5 m from the window
  EXPECT_EQ(cli::check_building_envelopes({plant("window-ok", 8.01, 3.5)}, in), "");
}

TEST(CliUtilSelfTest, SpacingCatchesOverlapWithinALot) {
  EXPECT_EQ(cli::check_spacing({plant("a", 0, 0, 1), plant("b", 2, 0, 1)}), "");
  EXPECT_NE(cli::check_spacing({plant("a", 0, 0, 1), plant("b", 1.99, 0, 1)}), "");
  Plant other = plant("c", 1, 0, 1);
  other.lot_id = "M";  // other lots are not compared
  EXPECT_EQ(cli::check_spacing({plant("a", 0, 0, 1), other}), "");
}

TEST(CliUtilSelfTest, EnclosingRadiusComponentsAndNeighbours) {
  EXPECT_NEAR(cli::enclosing_radius({{0, 0}, {2, 0}, {1, 1}, {1, -1}, {1, 0.2}}), 1.0, 1e-9);
  EXPECT_NEAR(cli::enclosing_radius({{0, 0}, {4, 0}, {2, 3}}), 13.0 / 6.0, 1e-9);
  EXPECT_EQ(cli::components({{0, 0}, {1, 0}, {10, 0}, {11, 0}, {30, 0}}, 1.5), 3);
  const auto nn = cli::nearest_neighbour({{0, 0}, {3, 0}, {3, 4}});
  EXPECT_DOUBLE_EQ(nn[0], 3.0);
  EXPECT_DOUBLE_EQ(nn[2], 4.0);
}

TEST(CliUtilSelfTest, WithoutGeneratorLineDropsOnlyThatLine) {
  EXPECT_EQ(cli::without_generator_line("{\"type\":1,\n\"generator\":{\"a\":2},\n\"features\":[\n]}\n"),
            "{\"type\":1,\n\"features\":[\n]}\n");
}

}  // namespace
