// The growth work estimate (growth/grow.h): plants piled on one spot and
// lots spread too wide are refused before any growth; hostile plant
// properties name the feature and key.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "core/error.h"
#include "growth/grow.h"
#include "growth/growth_params.h"
#include "growth/plants_input.h"
#include "ppm/species.h"

namespace {

using namespace gf::growth;

const gf::ppm::SpeciesCatalogue& catalogue() {
  static const gf::ppm::SpeciesCatalogue cat = gf::ppm::load_species(GF_TEST_DATA "/../../configs/species.json");
  return cat;
}

std::vector<GrowthPlant> pile(std::size_t n, double x = 0.0, double y = 0.0) {
  std::vector<GrowthPlant> plants;
  for (std::size_t i = 0; i < n; ++i)
    plants.push_back({"a/" + std::to_string(i), "tilia_cordata", {x, y}, 20.0, 1.0, i + 1});
  return plants;
}

TEST(GrowthWork, EstimateGoesWithMarkersAndCycles) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  const GrowthWork one = estimate_growth(pile(1), {g}, {});
  EXPECT_NEAR(one.markers, g.marker_density * crown_envelope(g, 20.0).volume(), 1.0);
  EXPECT_DOUBLE_EQ(one.cycles, 20.0);
  EXPECT_DOUBLE_EQ(one.marker_cycles, one.markers * 20.0);
  EXPECT_GT(one.voxels, 0.0);
  const GrowthWork many = estimate_growth(pile(10), std::vector<GrowthParams>(10, g), {});
  EXPECT_NEAR(many.marker_cycles, 10.0 * one.marker_cycles, 1e-6 * many.marker_cycles);
  EXPECT_EQ(growth_work_problem(one, {}), "");
}

TEST(GrowthWork, ThousandsOfPlantsOnOneSpotAreRefusedBeforeGrowing) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  const auto plants = pile(5000);
  const auto start = std::chrono::steady_clock::now();
  try {
    grow_lot(plants, {}, std::vector<GrowthParams>(plants.size(), g), {});
    ADD_FAILURE() << "5,000 plants on one spot were grown";
  } catch (const gf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-growth-work"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  // The limit is an option.
  GrowthOptions tight;
  tight.max_marker_cycles = 1000.0;
  EXPECT_THROW(grow_plant(pile(1).front(), g, tight), gf::InputError);
}

TEST(GrowthWork, PlantsSpreadTooFarForOneLightGridAreRefused) {
  const GrowthParams g = growth_params_for(catalogue(), "tilia_cordata");
  std::vector<GrowthPlant> plants = pile(1);
  plants.push_back({"a/far", "tilia_cordata", {30000.0, 30000.0}, 20.0, 1.0, 9});
  const GrowthWork w = estimate_growth(plants, {g, g}, {});
  EXPECT_GT(w.voxels, 1e11);
  EXPECT_NE(growth_work_problem(w, {}).find("voxels"), std::string::npos);
  EXPECT_THROW(grow_lot(plants, {}, {g, g}, {}), gf::InputError);
}

TEST(GrowthWork, PlantPropertiesOfTheWrongTypeNameTheKey) {
  gf::ppm::Site site;
  gf::ppm::Lot lot;
  lot.id = "a";
  lot.shape = {gf::geo::Polygon{{{0, 0}, {40, 0}, {40, 40}, {0, 40}}, {}}};
  lot.box = gf::geo::bounds(lot.shape);
  site.lots.push_back(lot);
  auto feature = [](const nlohmann::json& props) {
    gf::io::Feature f;
    f.where = "plants.geojson: feature 0";
    f.kind = gf::io::GeometryKind::point;
    f.points = {{20.0, 20.0}};
    f.properties = {{"id", "a/0"}, {"lot_id", "a"}, {"species", "tilia_cordata"}, {"age", 20}};
    f.properties.update(props);
    return f;
  };
  const std::pair<nlohmann::json, const char*> cases[] = {
      {{{"species", 12}}, "'species' must be a string, not 12"}, {{{"lot_id", true}}, "'lot_id' must be a string"},
      {{{"age", "old"}}, "'age' must be a number, not \"old\""}, {{{"pruning", 7}}, "pruning must be in (0, 1]"},
      {{{"height", -2}}, "height must be in [0, 150] m"},
  };
  for (const auto& [props, part] : cases) {
    try {
      read_plants({feature(props)}, site, catalogue(), {}, [](const std::string&, const std::string&) {});
      ADD_FAILURE() << props.dump() << " was accepted";
    } catch (const gf::InputError& e) {
      EXPECT_EQ(e.where(), "plants.geojson: feature 0");
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << props.dump() << " -> " << e.what();
    }
  }
}

}  // namespace
