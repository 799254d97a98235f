#include <gtest/gtest.h>

#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "ppm/context.h"
#include "ppm/presets.h"
#include "ppm/structure.h"

namespace {

using namespace gf::ppm;
using Json = nlohmann::json;

Json builtin() {
  return Json::parse(R"({"defaults": {"layers": ["random"],
    "ppm": {"mu": 3, "sigma": 0.3, "tau": 1, "beta": 4, "kappa": 10, "pi": 3, "omega": 9, "psi": 0.1, "eta": 0,
            "delta": 8, "xi": 0, "alpha": 30, "rho": 0.8, "theta": 0.5, "gamma": 1, "lambda": 4},
    "envelope": {"walls": 2, "doors": 6, "windows": 3}},
   "zones": {"residential": {"layers": [{"strategy": "boundary", "ppm": {"tau": 0.9}}, "random"], "ppm": {"mu": 2.5}}}})");
}

TEST(Params, RangesFollowTable51) {
  EXPECT_EQ(param_range_problem(Param::mu, 5.0), "");
  EXPECT_NE(param_range_problem(Param::mu, 50.0), "");
  EXPECT_NE(param_range_problem(Param::beta, 10.0), "");
  EXPECT_NE(param_range_problem(Param::pi, 2.5), "");  // whole number
  EXPECT_NE(param_range_problem(Param::eta, 181.0), "");
  EXPECT_EQ(param_range_problem(Param::sigma, 0.0), "");
  EXPECT_EQ(*param_from_name("lambda"), Param::lambda);
  EXPECT_FALSE(param_from_name("nu"));
  EXPECT_EQ(*strategy_from_name("equidistant"), Strategy::equidistant);
}

TEST(Presets, ZonesInheritDefaultsAndSetOverrides) {
  const Presets p = make_presets(builtin(), nullptr, "", {});
  EXPECT_DOUBLE_EQ(p.zone("residential").params[Param::mu], 2.5);
  EXPECT_DOUBLE_EQ(p.zone("street").params[Param::mu], 3.0);
  ASSERT_EQ(p.zone("residential").layers.size(), 2u);
  EXPECT_EQ(p.zone("residential").layers[0].strategy, Strategy::boundary);
  EXPECT_DOUBLE_EQ(*p.zone("residential").layers[0].patch[Param::tau], 0.9);

  const Presets q =
      make_presets(builtin(), nullptr, "",
                   {"tau=0.5", "residential.mu=4", "envelope.walls=3", "street.strategy=equidistant,random"});
  EXPECT_DOUBLE_EQ(q.zone("residential").params[Param::mu], 4.0);
  EXPECT_DOUBLE_EQ(q.zone("other").params[Param::mu], 3.0);
  EXPECT_FALSE(q.zone("residential").layers[0].patch[Param::tau]);  // --set holds in every layer
  EXPECT_DOUBLE_EQ(q.zone("commercial").params[Param::tau], 0.5);
  EXPECT_DOUBLE_EQ(q.zone("industrial").envelope.walls, 3.0);
  ASSERT_EQ(q.zone("street").layers.size(), 2u);
  EXPECT_EQ(q.zone("street").layers[1].strategy, Strategy::random);

  EXPECT_THROW(make_presets(builtin(), nullptr, "", {"mu=50"}), gf::UsageError);
  EXPECT_THROW(make_presets(builtin(), nullptr, "", {"nu=1"}), gf::UsageError);
  EXPECT_THROW(make_presets(builtin(), nullptr, "", {"mu"}), gf::UsageError);
  const Json bad = Json::parse(R"({"zones": {"harbour": {}}})");
  EXPECT_THROW(make_presets(builtin(), &bad, "user.json", {}), gf::InputError);
}

TEST(Context, GaussianMeanIndependentOfOrder) {
  Params a = make_presets(builtin(), nullptr, "", {}).zone("street").params;
  a[Param::xi] = 200;
  Params b = a, c = a;
  a[Param::mu] = 2.0;
  b[Param::mu] = 6.0;
  c[Param::mu] = 9.0;
  c[Param::xi] = 0.0;  // keeps its own
  const std::vector<gf::geo::Vec2> centres = {{0, 0}, {50, 0}, {1000, 0}};
  const auto s = smooth_context(centres, {a, b, c}, {"a", "b", "c"});
  EXPECT_GT(s[0][Param::mu], 2.0);
  EXPECT_LT(s[1][Param::mu], 6.0);
  EXPECT_LT(s[0][Param::mu], s[1][Param::mu]);
  EXPECT_DOUBLE_EQ(s[2][Param::mu], 9.0);
  // Reordered input, same values bit for bit.
  const auto r = smooth_context({centres[2], centres[1], centres[0]}, {c, b, a}, {"c", "b", "a"});
  EXPECT_EQ(r[2][Param::mu], s[0][Param::mu]);
  EXPECT_EQ(r[1][Param::mu], s[1][Param::mu]);
}

SpeciesCatalogue catalogue() {
  return parse_species(Json::parse(R"({"species": [
    {"id": "t1", "kind": "tree", "height_max": 20, "crown_radius_max": 5, "k": 0.05},
    {"id": "t2", "kind": "tree", "height_max": 25, "crown_radius_max": 6, "k": 0.04},
    {"id": "t3", "kind": "tree", "height_max": 15, "crown_radius_max": 4, "k": 0.06},
    {"id": "s1", "kind": "shrub", "height_max": 3, "crown_radius_max": 1.5, "k": 0.1},
    {"id": "s2", "kind": "shrub", "height_max": 5, "crown_radius_max": 2, "k": 0.1}]})"),
                       "test");
}

TEST(Structure, RhoThetaLambdaAlphaGamma) {
  const SpeciesCatalogue cat = catalogue();
  Params p = make_presets(builtin(), nullptr, "", {}).zone("other").params;
  p[Param::rho] = 1.0;
  p[Param::theta] = 1.0;
  p[Param::alpha] = 40;
  p[Param::gamma] = 0.7;
  gf::Rng rng(3);
  auto t = assign_structure(200, p, {}, cat, rng);
  std::set<int> species;
  for (const auto& x : t) {
    EXPECT_TRUE(x.tree);
    EXPECT_GE(x.age, 20.0);
    EXPECT_LE(x.age, 40.0);
    EXPECT_NEAR(x.height, cat.species[x.species].height_at(x.age) * 0.7, 1e-9);
    species.insert(x.species);
  }
  EXPECT_EQ(species.size(), 1u);  // theta = 1: the dominant species only

  p[Param::rho] = 0.0;
  p[Param::theta] = 0.0;
  p[Param::lambda] = 10;
  t = assign_structure(300, p, {}, cat, rng);
  species.clear();
  for (const auto& x : t) {
    EXPECT_FALSE(x.tree);
    species.insert(x.species);
  }
  EXPECT_EQ(species.size(), 2u);  // both shrubs

  p[Param::rho] = 0.5;
  t = assign_structure(2000, p, {}, cat, rng);
  int trees = 0;
  for (const auto& x : t) trees += x.tree;
  EXPECT_NEAR(trees, 1000, 100);
}

TEST(Species, SizesGrowWithAge) {
  const SpeciesCatalogue cat = catalogue();
  const Species& s = cat.species[0];
  EXPECT_EQ(s.height_at(0), 0.0);
  EXPECT_LT(s.height_at(10), s.height_at(30));
  EXPECT_LT(s.height_at(200), s.height_max + 1e-9);
  EXPECT_THROW(
      parse_species(
          Json::parse(R"({"species": [{"id": "x", "kind": "vine", "height_max": 1, "crown_radius_max": 1, "k": 1}]})"),
          "t"),
      gf::InputError);
}

}  // namespace
