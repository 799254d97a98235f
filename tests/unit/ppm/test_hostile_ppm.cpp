// Hostile presets, species, lots and sizes for ppm-place (issue 12): wrong
// types and non-finite values name the file and key, huge lots are refused
// from the estimate before any work, long roads cost their length.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/progress.h"
#include "geo/polygon.h"
#include "ppm/free_space.h"
#include "ppm/place.h"
#include "ppm/presets.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace {

using namespace gf::ppm;
using Json = nlohmann::json;
using gf::geo::Vec2;

Json builtin() {
  return Json::parse(R"({"defaults": {"layers": ["random"],
    "ppm": {"mu": 3, "sigma": 0.3, "tau": 1, "beta": 4, "kappa": 10, "pi": 3, "omega": 9, "psi": 0.1, "eta": 0,
            "delta": 8, "xi": 0, "alpha": 30, "rho": 0.8, "theta": 0.5, "gamma": 1, "lambda": 4},
    "envelope": {"walls": 2, "doors": 6, "windows": 3}}})");
}

// What make_presets throws for `user` (a --config document), as "where: what".
template <class E = gf::InputError>
std::string refusal(const Json* user, const std::vector<std::string>& sets = {}) {
  try {
    make_presets(builtin(), user, "user.json", sets, "zones.json");
  } catch (const E& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PpmHostilePresets, WrongTypesNameFileZoneAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"zones": {"residential": {"ppm": {"mu": "3"}}}})", "user.json: zone residential: parameter mu"},
      {R"({"zones": [1, 2]})", "user.json: \"zones\" must be an object"},
      {R"({"zones": {"street": 4}})", "user.json: zone street: must be an object"},
      {R"({"defaults": {"envelope": {"walls": "far"}}})", "user.json: defaults: envelope.walls"},
      {R"({"defaults": {"envelope": {"walls": -1}}})", "envelope.walls must be a number of metres in [0, 100]"},
      {R"({"zones": {"other": {"species": [7]}}})", "user.json: zone other: \"species\""},
      {R"({"defaults": {"layers": 5}})", "user.json: defaults: a layer"},
      {R"({"defaults": {"layers": [{"strategy": "random", "tau": 1}]}})", "unknown member 'tau' of a layer"},
      {R"({"zones": {"other": {"colour": 1}}})", "user.json: zone other: unknown member 'colour'"},
      {R"([1])", "user.json: a presets file must be a JSON object"},
  };
  for (const auto& [text, part] : cases) {
    const Json user = Json::parse(text);
    const std::string e = refusal(&user);
    EXPECT_TRUE(has(e, part)) << text << " -> " << e;
  }
  // The built-in file is checked the same way, under its own name.
  try {
    make_presets(Json::parse(R"({"zones": {"other": {"ppm": {"mu": null}}}})"), nullptr, "", {}, "zones.json");
    ADD_FAILURE() << "a null mu was accepted";
  } catch (const gf::InputError& e) {
    EXPECT_TRUE(has(e.where(), "zones.json")) << e.where();
  }
}

TEST(PpmHostilePresets, SetValuesMustBeFiniteAndKnown) {
  EXPECT_TRUE(has(refusal<gf::UsageError>(nullptr, {"envelope.walls=nan"}), "is not a finite number"));
  EXPECT_TRUE(has(refusal<gf::UsageError>(nullptr, {"envelope.walls=inf"}), "is not a finite number"));
  EXPECT_TRUE(has(refusal<gf::UsageError>(nullptr, {"envelope.walls=200"}), "[0, 100]"));
  EXPECT_TRUE(has(refusal<gf::UsageError>(nullptr, {"street.envelope.roof=3"}), "unknown envelope clearance 'roof'"));
  EXPECT_TRUE(has(refusal<gf::UsageError>(nullptr, {"mu=nan"}), "--set mu=nan"));
  EXPECT_DOUBLE_EQ(make_presets(builtin(), nullptr, "", {"envelope.walls=3.5"}).zone("other").envelope.walls, 3.5);
}

TEST(PpmHostileSpecies, MembersAreTypedAndBounded) {
  const std::string base = R"("id": "t", "kind": "tree", "crown_radius_max": 5, "k": 0.05)";
  const std::pair<std::string, const char*> cases[] = {
      {base + R"(, "height_max": "tall")", "\"height_max\" must be a number in (0, 150], not \"tall\""},
      {base + R"(, "height_max": 1e300)", "\"height_max\" must be a number in (0, 150]"},
      {base + R"(, "height_max": 20, "colour": [0, 999, 0])", "\"colour\""},
      {base + R"(, "height_max": 20, "p": 0)", "\"p\""},
      {base + R"(, "height_max": 20, "name": 5)", "\"name\" must be a string"},
      {R"("id": 3, "kind": "tree")", "\"id\" must be a string"},
  };
  for (const auto& [members, part] : cases) {
    try {
      parse_species(Json::parse("{\"species\": [{" + members + "}]}"), "cat.json");
      ADD_FAILURE() << members << " was accepted";
    } catch (const gf::InputError& e) {
      EXPECT_TRUE(has(e.where(), "cat.json: species 0")) << e.where();
      EXPECT_TRUE(has(e.what(), part)) << members << " -> " << e.what();
    }
  }
}

Lot square_lot(const std::string& id, double side) {
  Lot lot;
  lot.id = id;
  lot.where = "lots.geojson: feature 0 (id '" + id + "')";
  lot.zone = "other";
  lot.shape = {gf::geo::Polygon{{{0, 0}, {side, 0}, {side, side}, {0, side}}, {}}};
  lot.box = gf::geo::bounds(lot.shape);
  lot.area = gf::geo::area(lot.shape);
  lot.centre = gf::geo::centroid(lot.shape);
  return lot;
}

SpeciesCatalogue one_species() {
  return parse_species(
      Json::parse(R"({"species": [{"id": "t", "kind": "tree", "height_max": 20, "crown_radius_max": 5, "k": 0.05}]})"),
      "test");
}

TEST(PpmHostileWork, HugeLotIsRefusedFromTheEstimate) {
  Site site;
  site.lots.push_back(square_lot("huge", 31623.0));  // 1,000 km^2
  const Presets presets = make_presets(builtin(), nullptr, "", {});
  const SpeciesCatalogue cat = one_species();
  const auto plans = plan_lots(site, presets, cat, {});
  const double n = estimate_plants(site.lots[0], plans[0]);
  EXPECT_NEAR(n, 1e9 / (M_PI * 9.0), 1e6);  // area / (pi mu^2)
  gf::Progress quiet;
  const auto start = std::chrono::steady_clock::now();
  try {
    place_plants(site, plans, cat, {}, quiet);
    ADD_FAILURE() << "a 1,000 km^2 lot was planted";
  } catch (const gf::InputError& e) {
    EXPECT_EQ(e.where(), site.lots[0].where);
    EXPECT_TRUE(has(e.what(), "--max-plants")) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  // The limit is an option: a small lot under a limit below its estimate fails too.
  Site small;
  small.lots.push_back(square_lot("s", 50.0));
  PlacementOptions tight;
  tight.max_plants = 10.0;
  EXPECT_THROW(place_plants(small, plan_lots(small, presets, cat, tight), cat, tight, quiet), gf::InputError);
  EXPECT_GT(place_plants(small, plan_lots(small, presets, cat, {}), cat, {}, quiet).front().size(), 10u);
}

TEST(PpmHostileWork, LongRoadsCostTheirLengthAndStillKeepPlantsOff) {
  Site site;
  site.lots.push_back(square_lot("a", 60.0));
  site.roads.push_back({{{-1.0e6, -1.0e6}, {1.0e6, 1.0e6}}, 4.0, "road"});  // 2,800 km across the lot
  const auto start = std::chrono::steady_clock::now();
  attach_roads(site);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  ASSERT_EQ(site.lots[0].keep_off.size(), 1u);
  // FreeSpace buckets the road along its length only, and still refuses the band.
  const FreeSpace space(site.lots[0].shape, {}, Envelope{}, ActiveArea{}, 0.5, site.lots[0].keep_off);
  EXPECT_FALSE(space.is_free({30.0, 31.0}));
  EXPECT_FALSE(space.is_free({30.0, 27.5}));
  EXPECT_TRUE(space.is_free({30.0, 40.0}));
  EXPECT_TRUE(space.is_free({10.0, 2.0}));
  // Roads without end are refused, naming the road.
  Site endless;
  endless.lots.push_back(square_lot("a", 60.0));
  endless.roads.push_back({{{0.0, 0.0}, {1.0e13, 0.0}}, 3.0, "roads.geojson: feature 4"});
  try {
    attach_roads(endless);
    ADD_FAILURE() << "a road of 1e10 km was attached";
  } catch (const gf::InputError& e) {
    EXPECT_EQ(e.where(), "roads.geojson: feature 4");
  }
}

}  // namespace
