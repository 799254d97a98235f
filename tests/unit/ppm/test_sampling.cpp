#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "ppm/free_space.h"
#include "ppm/plant_index.h"
#include "ppm/poisson_disk.h"

namespace {

using gf::geo::Polygon;
using gf::geo::Vec2;
using namespace gf::ppm;

gf::geo::Ring rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// The grid cache must never change an answer: compare with a direct test.
TEST(FreeSpace, MatchesDirectTest) {
  gf::geo::MultiPolygon lot = {Polygon{rect(0, 0, 80, 50), {rect(10, 10, 20, 20)}}};
  Building b;
  b.footprint = {Polygon{rect(40, 15, 60, 35), {}}};
  b.doors = {{50, 15}};
  b.windows = {{60, 25}};
  b.box = gf::geo::bounds(b.footprint);
  const Envelope env{2.0, 6.0, 3.0, 1.0};
  for (ActiveArea::Kind kind : {ActiveArea::Kind::whole, ActiveArea::Kind::band, ActiveArea::Kind::circles}) {
    ActiveArea area;
    area.kind = kind;
    area.band_width = 4.0;
    area.circles = {{{25, 30}, 12.0}};
    const std::vector<KeepOff> road = {{{0, 45}, {80, 42}, 2.5}};
    const FreeSpace space(lot, {&b}, env, area, 3.0, road);
    gf::Rng rng(3);
    int free_count = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec2 p{rng.uniform(-5, 85), rng.uniform(-5, 55)};
      bool expected =
          gf::geo::contains(lot, p) && gf::geo::distance_to_boundary(lot, p) >= env.lot_edge &&
          !gf::geo::contains(b.footprint, p) && gf::geo::distance_to_boundary(b.footprint, p) >= env.walls &&
          gf::geo::distance(p, b.doors[0]) >= env.doors && gf::geo::distance(p, b.windows[0]) >= env.windows &&
          gf::geo::distance_to_segment(p, road[0].a, road[0].b) >= road[0].clearance;
      if (kind == ActiveArea::Kind::band)
        expected = expected && gf::geo::distance_to_boundary(lot, p) <= env.lot_edge + 4.0;
      if (kind == ActiveArea::Kind::circles) expected = expected && gf::geo::distance(p, {25, 30}) <= 12.0;
      ASSERT_EQ(space.is_free(p), expected) << "at (" << p.x << ", " << p.y << ")";
      free_count += expected;
    }
    EXPECT_GT(free_count, 100);
  }
}

TEST(PlantIndex, ConflictsFollowTheSpacingRule) {
  PlantIndex index({{0, 0}, {100, 100}}, 2.0);
  index.insert({{50, 50}, 3.0, 0});
  EXPECT_TRUE(index.conflicts({54.9, 50}, 2.0));
  EXPECT_FALSE(index.conflicts({55.1, 50}, 2.0));
  EXPECT_TRUE(index.conflicts({50, 58.9}, 6.0));  // a large newcomer looks further
  EXPECT_FALSE(index.conflicts({50, 59.1}, 6.0));
}

TEST(PoissonDisk, SpacingRuleAndNearMaximal) {
  const gf::geo::MultiPolygon lot = {Polygon{rect(0, 0, 120, 80), {rect(40, 30, 70, 50)}}};
  const FreeSpace space(lot, {}, Envelope{0, 0, 0, 0}, ActiveArea{}, 2.0);
  PlantIndex index({{-10, -10}, {130, 90}}, 2.0);
  gf::Rng rng(5);
  const auto radius = RadiusDistribution::of(2.0, 0.3);
  const std::size_t n = poisson_disk_variable_radii(space, index, radius, 0, rng);
  ASSERT_GT(n, 100u);
  const auto& ps = index.plants();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ASSERT_TRUE(space.is_free(ps[i].position));
    ASSERT_GE(ps[i].radius, radius.lo);
    ASSERT_LE(ps[i].radius, radius.hi);
    for (std::size_t j = i + 1; j < ps.size(); ++j)
      ASSERT_GE(gf::geo::distance(ps[i].position, ps[j].position), ps[i].radius + ps[j].radius - 1e-9);
  }
  // Maximal: almost no free point can take one more plant of the mean radius.
  gf::Rng probe(9);
  int free_points = 0, fits = 0;
  while (free_points < 20000) {
    const Vec2 p{probe.uniform(0, 120), probe.uniform(0, 80)};
    if (!space.is_free(p)) continue;
    ++free_points;
    fits += !index.conflicts(p, radius.mu);
  }
  EXPECT_LT(fits, free_points / 100);
}

TEST(PoissonDisk, ReachesSeparatePieces) {
  // Two squares joined by nothing: both must be planted.
  const gf::geo::MultiPolygon lot = {Polygon{rect(0, 0, 20, 20), {}}, Polygon{rect(100, 0, 120, 20), {}}};
  const FreeSpace space(lot, {}, Envelope{0, 0, 0, 0}, ActiveArea{}, 2.0);
  PlantIndex index({{0, 0}, {120, 20}}, 2.0);
  gf::Rng rng(1);
  poisson_disk_variable_radii(space, index, RadiusDistribution::of(2.0, 0.0), 0, rng);
  int left = 0, right = 0;
  for (const auto& p : index.plants()) (p.position.x < 50 ? left : right)++;
  EXPECT_GT(left, 5);
  EXPECT_GT(right, 5);
}

}  // namespace
