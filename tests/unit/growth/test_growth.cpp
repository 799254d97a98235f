#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "growth/grow.h"
#include "growth/growth_params.h"
#include "growth/shape_stats.h"
#include "ppm/species.h"

namespace {

using namespace gf::growth;

const gf::ppm::SpeciesCatalogue& catalogue() {
  static const gf::ppm::SpeciesCatalogue cat = gf::ppm::load_species(GF_TEST_DATA "/../../configs/species.json");
  return cat;
}

GrowthPlant plant(const std::string& species, double x, double y, double age, std::uint64_t seed, double gamma = 1.0) {
  return {"p" + std::to_string(seed), species, {x, y}, age, gamma, seed};
}

bool same(const Skeleton& a, const Skeleton& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a.position[i], &b.position[i], sizeof(Vec3)) != 0 || a.parent[i] != b.parent[i] ||
        a.radius[i] != b.radius[i] || a.leaf[i] != b.leaf[i])
      return false;
  return true;
}

gf::geo::Polygon rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

TEST(GrowthWall, CrownGrowsAwayFromATallWall) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  const GrowthPlant p = plant("tilia_cordata", 0, 0, 25, 11);
  const Skeleton open = grow_plant(p, g, {});
  const Skeleton walled = grow_lot({p}, {{rect(3.0, -10.0, 4.0, 10.0), 20.0}}, {g}, {}).front();
  const ShapeStats so = shape_stats(open), sw = shape_stats(walled);
  std::printf("wall: centroid x open %.2f m, next to wall %.2f m (wall at x = 3 m); internodes %zu vs %zu\n",
              so.crown_centroid.x, sw.crown_centroid.x, so.internodes, sw.internodes);
  EXPECT_LT(sw.crown_centroid.x, so.crown_centroid.x - 0.4);
  for (const Vec3& v : walled.position) EXPECT_FALSE(v.x > 3.0 && v.x < 4.0 && v.y > -10 && v.y < 10);
}

TEST(GrowthCompetition, NeighboursGrowFewerTipsTowardEachOther) {
  const GrowthParams g = growth_params_for(catalogue(), "acer_platanoides");
  const auto lot =
      grow_lot({plant("acer_platanoides", -2, 0, 25, 21), plant("acer_platanoides", 2, 0, 25, 22)}, {}, {g, g}, {});
  const std::size_t a_toward = tips_toward(lot[0], {1, 0, 0}), a_away = tips_toward(lot[0], {-1, 0, 0});
  const std::size_t b_toward = tips_toward(lot[1], {-1, 0, 0}), b_away = tips_toward(lot[1], {1, 0, 0});
  std::printf("competition (4 m apart): tips toward/away: tree A %zu/%zu, tree B %zu/%zu\n", a_toward, a_away, b_toward,
              b_away);
  EXPECT_LT(a_toward * 10, a_away * 9);
  EXPECT_LT(b_toward * 10, b_away * 9);
}

TEST(GrowthPruning, GammaKeepsTheCrownInTheScaledEnvelope) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  const double age = 25, gamma = 0.7;
  const Skeleton full = grow_plant(plant("tilia_cordata", 0, 0, age, 31), g, {});
  const Skeleton cut = grow_plant(plant("tilia_cordata", 0, 0, age, 31, gamma), g, {});
  const CrownEnvelope env = crown_envelope(g, age, gamma);
  const double tol = 0.05;
  std::size_t outside = 0;
  for (const Vec3& v : cut.position) {
    const Vec3 rel = v - cut.base;
    const bool trunk = rel.z <= env.base + 1e-9 && std::hypot(rel.x, rel.y) <= g.internode_length;
    if (!trunk && !env.contains(rel, tol)) ++outside;
  }
  const ShapeStats sf = shape_stats(full), sc = shape_stats(cut);
  std::printf(
      "pruning gamma 0.7: height %.2f -> %.2f m (envelope %.2f), width %.2f -> %.2f m (envelope %.2f), "
      "internodes %zu -> %zu, nodes outside %zu\n",
      sf.height, sc.height, env.height, sf.width, sc.width, 2 * env.radius, sf.internodes, sc.internodes, outside);
  EXPECT_EQ(outside, 0u);
  EXPECT_LT(sc.height, sf.height);
  EXPECT_GT(sc.internodes, 50u);
  // gamma = 1 leaves the tree as grown.
  EXPECT_TRUE(same(full, grow_plant(plant("tilia_cordata", 0, 0, age, 31, 1.0), g, {})));
}

TEST(GrowthAge, OlderTreesAreTallerWithMoreInternodes) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  double last_h = 0.0;
  std::size_t last_n = 0;
  for (double age : {5.0, 12.0, 25.0}) {
    const ShapeStats s = shape_stats(grow_plant(plant("tilia_cordata", 0, 0, age, 41), g, {}));
    std::printf("age %4.0f: height %.2f m, internodes %zu\n", age, s.height, s.internodes);
    EXPECT_GT(s.height, last_h);
    EXPECT_GT(s.internodes, last_n);
    last_h = s.height;
    last_n = s.internodes;
  }
}

TEST(GrowthSpecies, EverySpeciesHasADistinctShape) {
  struct Row {
    std::string id;
    ShapeStats s;
  };
  std::vector<Row> rows;
  std::size_t internodes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const gf::ppm::Species& sp : catalogue().species) {
    const GrowthParams g = growth_params_for(sp);
    const Skeleton sk = grow_plant(plant(sp.id, 0, 0, sp.tree ? 20 : 8, 51), g, {});
    internodes += sk.internodes_created;
    rows.push_back({sp.id, shape_stats(sk)});
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const Row& r : rows)
    std::printf("%-24s height %6.2f m  width %5.2f m  h/w %.2f  branch angle %5.1f deg  internodes %6zu\n",
                r.id.c_str(), r.s.height, r.s.width, r.s.height_width, r.s.mean_branch_angle, r.s.internodes);
  std::printf("species sweep: %zu internodes in %.3f s: %.0f internodes/s, %.3f s per plant\n", internodes, secs,
              internodes / secs, secs / rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = i + 1; j < rows.size(); ++j) {
      const bool ratio = std::abs(rows[i].s.height_width - rows[j].s.height_width) > 0.05;
      const bool angle = std::abs(rows[i].s.mean_branch_angle - rows[j].s.mean_branch_angle) > 1.0;
      EXPECT_TRUE(ratio || angle) << rows[i].id << " vs " << rows[j].id;
    }
}

TEST(GrowthDeterminism, SameInputSameSkeletonAndFarPlantsDoNotInterfere) {
  const GrowthParams g = growth_params_for(catalogue(), "betula_pendula");
  const GrowthParams s = growth_params_for(catalogue(), "rosa_canina");
  const GrowthPlant a = plant("betula_pendula", 0, 0, 20, 61);
  const std::vector<GrowthObstacle> walls{{rect(4, -3, 6, 3), 12.0}};
  const Skeleton one = grow_lot({a}, walls, {g}, {}).front();
  EXPECT_TRUE(same(one, grow_lot({a}, walls, {g}, {}).front()));
  const auto lot = grow_lot({plant("rosa_canina", -60, 40, 8, 62), a}, walls, {s, g}, {});
  EXPECT_TRUE(same(one, lot[1]));
  EXPECT_GT(one.size(), 100u);
}

TEST(GrowthPipeModel, ParentRadiusFollowsChildren) {
  const GrowthParams g = growth_params_for(catalogue(), "quercus_robur");
  const Skeleton sk = grow_plant(plant("quercus_robur", 0, 0, 15, 71), g, {});
  std::vector<double> sum(sk.size(), 0.0);
  for (std::size_t i = 1; i < sk.size(); ++i)
    sum[static_cast<std::size_t>(sk.parent[i])] += std::pow(sk.radius[i], g.pipe_exponent);
  for (std::size_t i = 0; i < sk.size(); ++i) {
    if (sk.leaf[i]) {
      EXPECT_DOUBLE_EQ(sk.radius[i], g.tip_radius);
    } else {
      EXPECT_NEAR(std::pow(sk.radius[i], g.pipe_exponent), sum[i], 1e-9 * sum[i]);
    }
  }
  EXPECT_GT(sk.radius[0], 3 * g.tip_radius);
}

TEST(GrowthBadInput, ClearErrors) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  EXPECT_THROW(growth_params_for(catalogue(), "ficus_elastica"), gf::InputError);
  EXPECT_THROW(grow_plant(plant("tilia_cordata", 0, 0, 1000, 1), g, {}), gf::InputError);
  EXPECT_THROW(grow_plant(plant("tilia_cordata", 0, 0, -3, 1), g, {}), gf::InputError);
  EXPECT_THROW(grow_plant(plant("tilia_cordata", 0, 0, 10, 1, 1.5), g, {}), gf::InputError);
  EXPECT_THROW(grow_plant(plant("tilia_cordata", NAN, 0, 10, 1), g, {}), gf::InputError);
  EXPECT_THROW(grow_lot({plant("tilia_cordata", 0, 0, 10, 1)}, {}, {}, {}), gf::InputError);
  EXPECT_THROW(grow_lot({plant("tilia_cordata", 0, 0, 10, 1)}, {{rect(2, 2, 3, 3), NAN}}, {g}, {}), gf::InputError);
  // Degenerate footprints are skipped.
  const GrowthObstacle line{{{{1, 1}, {2, 2}}, {}}, 5.0};
  EXPECT_EQ(grow_lot({plant("tilia_cordata", 0, 0, 5, 1)}, {line}, {g}, {}).size(), 1u);
  // Growth parameters out of range name the species and the parameter.
  gf::ppm::Species sp = catalogue().species.front();
  sp.extra["growth"] = {{"branch_angle", 400.0}};
  try {
    growth_params_for(sp);
    ADD_FAILURE() << "no error";
  } catch (const gf::InputError& e) {
    EXPECT_NE(std::string(e.where()).find("tilia_cordata"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("branch_angle"), std::string::npos);
  }
  sp.extra["growth"] = {{"leaf_colour", 1.0}};
  EXPECT_THROW(growth_params_for(sp), gf::InputError);
}

// Figures for scripts/bench; not run by default (no timed tests):
//   unit_tests --gtest_also_run_disabled_tests --gtest_filter='Growth*Bench*'

}  // namespace
