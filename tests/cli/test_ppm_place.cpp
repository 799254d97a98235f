// End-to-end tests of ppm-place: run the binary on small planar fixtures
// (tests/data/ppm, --units metres) and on shared real data when present, and
// check the placed plants against the contracts of lib/ppm (place.h,
// strategies.h, free_space.h, site.h, context.h) and the thesis (SPEC.md §7).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::Plant;
using cli::RunResult;
using cli::TempDir;
using gf::geo::Vec2;
namespace fs = std::filesystem;

using Ring = std::vector<std::vector<double>>;

// Runs ppm-place on a planar input; returns the result, fails the test
// (non-fatally) when the exit code is not `expect`.
RunResult place(const TempDir& t, const std::string& input, const std::string& output,
                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"--units", "metres", "-i", input, "-o", output};
  args.insert(args.end(), extra.begin(), extra.end());
  return cli::run_ppm_place(args, t);
}

std::string describe(const RunResult& r) {
  return r.command + "\nexit " + std::to_string(r.code) + "\nstderr: " + r.err;
}

// Writes `doc` as NAME in the temp folder and returns its path.
std::string write_input(const TempDir& t, const std::string& name, const Json& doc) {
  const std::string path = t.file(name);
  cli::write_text(path, doc.dump(1));
  return path;
}

// Places `doc` and returns the plants (fatal failure on a non-zero exit).
std::vector<Plant> place_doc(const TempDir& t, const std::string& name, const Json& doc,
                             const std::vector<std::string>& extra = {}) {
  const std::string in = write_input(t, name + ".geojson", doc);
  const std::string out = t.file(name + ".plants.geojson");
  const RunResult r = place(t, in, out, extra);
  EXPECT_EQ(r.code, 0) << describe(r);
  if (r.code != 0) return {};
  return cli::load_plants(out);
}

std::vector<Vec2> positions(const std::vector<Plant>& ps) {
  std::vector<Vec2> out;
  for (const Plant& p : ps) out.push_back(p.p);
  return out;
}

Ring rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// `copies` copies of one lot with the given strategy and ppm; returns the
// mean number of plants per lot.
double mean_count(const TempDir& t, const std::string& name, int copies, const std::string& zone, const Ring& ring,
                  const Json& strategy, const Json& ppm, std::vector<Plant>* keep = nullptr) {
  const Json doc = cli::copies_of_lot(name, copies, zone, ring, strategy, ppm);
  const std::vector<Plant> plants = place_doc(t, name, doc);
  if (keep) *keep = plants;
  return static_cast<double>(plants.size()) / copies;
}

// ---------------------------------------------------------------------------
// Output format

TEST(PpmPlaceOutput, OnePointFeaturePerPlantWithDocumentedProperties) {
  TempDir t;
  const std::string in = cli::fixture("lots_all_strategies.geojson");
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, in, out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json doc = cli::read_json(out);
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  ASSERT_TRUE(doc.contains("generator"));
  EXPECT_EQ(doc["generator"].value("tool", ""), "ppm-place");
  EXPECT_EQ(doc["generator"].value("seed", 0), 1);

  const cli::Input input = cli::load_input(in);
  const std::vector<Plant> plants = cli::load_plants(out);
  ASSERT_FALSE(plants.empty());
  std::set<std::string> ids;
  for (const Plant& p : plants) {
    EXPECT_TRUE(ids.insert(p.id).second) << "duplicate plant id " << p.id;
    EXPECT_EQ(p.id.rfind(p.lot_id + "/", 0), 0u) << p.id;
    const cli::InLot* lot = input.lot(p.lot_id);
    ASSERT_NE(lot, nullptr) << p.lot_id;
    EXPECT_EQ(p.strategy, lot->properties.at("strategy").get<std::string>()) << p.id;
    EXPECT_EQ(p.layer, 0) << p.id;
    EXPECT_TRUE(p.kind == "tree" || p.kind == "shrub") << p.kind;
    EXPECT_FALSE(p.species.empty());
    EXPECT_GT(p.radius, 0.0);
    EXPECT_GE(p.age, 0.0);
    EXPECT_GT(p.pruning, 0.0);
    EXPECT_LE(p.pruning, 1.0);
  }
  const auto lots = cli::by_lot(plants);
  for (const cli::InLot& lot : input.lots) EXPECT_TRUE(lots.count(lot.id)) << "no plants in lot " << lot.id;
}

TEST(PpmPlaceOutput, EveryPlantLineIsTheDumpOfItsFeature) {
  // Plants are written as text, never as a document: each line must be the
  // bytes nlohmann's dump() prints for what it parses to, escapes included.
  TempDir t;
  const std::string id =
      "Stra\xc3\x9f"
      "e \"7\" \\ tab\t";
  const Json doc = {{"type", "FeatureCollection"},
                    {"features",
                     {{{"type", "Feature"},
                       {"properties", {{"id", id}, {"zone", "residential"}, {"ppm", {{"sigma", 0.37}}}}},
                       {"geometry", {{"type", "Polygon"}, {"coordinates", {rect(0.125, 0, 60, 41.5)}}}}}}}};
  const std::string in = write_input(t, "lots.geojson", doc);
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, in, out);
  ASSERT_EQ(r.code, 0) << describe(r);
  std::istringstream lines(cli::read_text(out));
  std::size_t features = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("{\"geometry\"", 0) != 0) continue;
    if (line.back() == ',') line.pop_back();
    const Json f = Json::parse(line);
    ASSERT_EQ(f.dump(), line);
    EXPECT_EQ(f["properties"]["lot_id"], id);
    ++features;
  }
  EXPECT_GT(features, 20u);
  EXPECT_EQ(features, cli::load_plants(out).size());
}

TEST(PpmPlaceOutput, TheLotsOutputPlantsTheSameAgain) {
  // A lot with its own species list, beside a building with a door and a
  // window: the lots as placed (--lots-output) keep all three, so planting
  // them again gives the same plants.
  TempDir t;
  const Json doc = {
      {"type", "FeatureCollection"},
      {"features",
       {{{"type", "Feature"},
         {"properties", {{"id", "a"}, {"zone", "residential"}, {"species", {"tilia_cordata", "buxus_sempervirens"}}}},
         {"geometry", {{"type", "Polygon"}, {"coordinates", {rect(0, 0, 50, 40)}}}}},
        {{"type", "Feature"},
         {"properties",
          {{"kind", "building"}, {"height", 9}, {"doors", {{20, 10}}}, {"windows", {{30, 10}, {25, 10}}}}},
         {"geometry", {{"type", "Polygon"}, {"coordinates", {rect(18, 10, 34, 22)}}}}}}}};
  const std::string in = write_input(t, "lots.geojson", doc);
  const RunResult first = place(t, in, t.file("p1.geojson"), {"--lots-output", t.file("placed.geojson")});
  ASSERT_EQ(first.code, 0) << describe(first);
  const RunResult again = place(t, t.file("placed.geojson"), t.file("p2.geojson"));
  ASSERT_EQ(again.code, 0) << describe(again);
  const std::vector<Plant> a = cli::load_plants(t.file("p1.geojson")), b = cli::load_plants(t.file("p2.geojson"));
  ASSERT_GT(a.size(), 5u);
  EXPECT_EQ(cli::without_generator_line(cli::read_text(t.file("p2.geojson"))),
            cli::without_generator_line(cli::read_text(t.file("p1.geojson"))));
  for (const Plant& p : a) EXPECT_TRUE(p.species == "tilia_cordata" || p.species == "buxus_sempervirens") << p.species;
  const Json placed = cli::read_json(t.file("placed.geojson"));
  for (const Json& f : placed["features"])
    if (f["properties"].value("kind", "") == "building") {
      EXPECT_EQ(f["properties"]["doors"].size(), 1u);
      EXPECT_EQ(f["properties"]["windows"].size(), 2u);
    }
}

TEST(PpmPlaceOutput, RadiiFollowMuAndSigma) {
  // sigma = 0: every radius is exactly mu (regular-lot: mu 2, equidistant-lot: mu 1.5).
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("lots_all_strategies.geojson"), out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const auto lots = cli::by_lot(cli::load_plants(out));
  for (const Plant& p : lots.at("regular-lot")) EXPECT_NEAR(p.radius, 2.0, 1e-9) << p.id;
  for (const Plant& p : lots.at("equidistant-lot")) EXPECT_NEAR(p.radius, 1.5, 1e-9) << p.id;
  // sigma 0.3 around mu 2: truncated to [mu - 3 sigma, mu + 3 sigma], mean near mu.
  std::vector<double> radii;
  for (const Plant& p : lots.at("random-lot")) {
    EXPECT_GE(p.radius, 2.0 - 0.9 - 1e-3) << p.id;
    EXPECT_LE(p.radius, 2.0 + 0.9 + 1e-3) << p.id;
    radii.push_back(p.radius);
  }
  EXPECT_NEAR(cli::mean(radii), 2.0, 0.25);
}

TEST(PpmPlaceOutput, StandardOutputWhenOutputIsDash) {
  TempDir t;
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), "-");
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json doc = Json::parse(r.out);
  EXPECT_GT(doc.at("features").size(), 0u);
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceOutput, VerboseReportsThePlantCount) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("lots_all_strategies.geojson"), out, {"-v"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::size_t n = cli::load_plants(out).size();
  EXPECT_NE(r.err.find("placed " + std::to_string(n) + " plants in 6 lots"), std::string::npos) << r.err;
  const RunResult q = place(t, cli::fixture("lots_all_strategies.geojson"), out, {"-q"});
  ASSERT_EQ(q.code, 0) << describe(q);
  EXPECT_EQ(q.err, "");
}

TEST(PpmPlaceOutput, JsonProgressEndsWithAllLotsDone) {
  TempDir t;
  const RunResult r =
      place(t, cli::fixture("lots_all_zones.geojson"), t.file("plants.geojson"), {"--progress", "json"});
  ASSERT_EQ(r.code, 0) << describe(r);
  Json last;
  std::size_t start = 0;
  while (start < r.err.size()) {
    const std::size_t end = r.err.find('\n', start);
    const std::string line = r.err.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? r.err.size() : end + 1;
    if (line.empty()) continue;
    ASSERT_NO_THROW(last = Json::parse(line)) << "not a JSON line: " << line;
  }
  ASSERT_TRUE(last.is_object()) << r.err;
  EXPECT_EQ(last.value("total", -1), 5);
  EXPECT_EQ(last.value("done", -1), 5);
}

TEST(PpmPlaceOutput, LotsOutputHoldsLotsWithZonesLayersParametersAndBuildings) {
  TempDir t;
  const std::string lots = t.file("lots.geojson");
  const RunResult r =
      place(t, cli::fixture("lots_all_zones.geojson"), t.file("plants.geojson"), {"--lots-output", lots});
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json doc = cli::read_json(lots);
  const Json zones = cli::read_json(cli::config_dir() + "/zones.json");
  int n_lots = 0, n_buildings = 0;
  for (const Json& f : doc.at("features")) {
    const Json& p = f.at("properties");
    if (p.value("kind", "") == "building") {
      ++n_buildings;
      continue;
    }
    ++n_lots;
    const std::string zone = p.at("zone");
    // Without a lot strategy the zone preset's layers apply.
    const Json& layers = zones["zones"][zone]["layers"];
    ASSERT_EQ(p.at("strategy").size(), layers.size()) << zone;
    for (std::size_t k = 0; k < layers.size(); ++k)
      EXPECT_EQ(p["strategy"][k].at("strategy"), layers[k].at("strategy")) << zone << " layer " << k;
    for (const char* name : {"mu", "sigma", "tau", "beta", "kappa", "pi", "omega", "psi", "eta", "delta", "xi", "alpha",
                             "rho", "theta", "gamma", "lambda"})
      EXPECT_TRUE(p.at("ppm").contains(name)) << zone << " lacks " << name;
    const double mu = zones["zones"][zone]["ppm"].value("mu", zones["defaults"]["ppm"]["mu"].get<double>());
    EXPECT_NEAR(p["ppm"]["mu"].get<double>(), mu, 1e-4) << zone;
  }
  EXPECT_EQ(n_lots, 5);
  EXPECT_EQ(n_buildings, 5);
}

// ---------------------------------------------------------------------------
// Geometry: lots, holes, buildings, envelopes, spacing (every fixture, two seeds)

struct FixtureCase {
  std::string file;
  std::string seed;
};

class PpmPlaceGeometry : public ::testing::TestWithParam<FixtureCase> {};

TEST_P(PpmPlaceGeometry, PlantsInsideLotsOutsideBuildingsAndEnvelopesWithSpacing) {
  TempDir t;
  const std::string in = cli::fixture(GetParam().file);
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, in, out, {"--seed", GetParam().seed});
  ASSERT_EQ(r.code, 0) << describe(r);
  const cli::Input input = cli::load_input(in);
  const std::vector<Plant> plants = cli::load_plants(out);
  ASSERT_FALSE(plants.empty());
  EXPECT_EQ(cli::check_inside_lots(plants, input), "");
  EXPECT_EQ(cli::check_building_envelopes(plants, input), "");
  EXPECT_EQ(cli::check_spacing(plants), "");
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, PpmPlaceGeometry,
    ::testing::Values(FixtureCase{"lots_all_strategies.geojson", "1"}, FixtureCase{"lots_all_strategies.geojson", "7"},
                      FixtureCase{"lots_all_zones.geojson", "1"}, FixtureCase{"lots_all_zones.geojson", "7"},
                      FixtureCase{"lot_with_hole.geojson", "1"}, FixtureCase{"lot_with_hole.geojson", "7"},
                      FixtureCase{"buildings_doors_windows.geojson", "1"},
                      FixtureCase{"buildings_doors_windows.geojson", "7"},
                      FixtureCase{"building_two_lots.geojson", "1"}, FixtureCase{"building_two_lots.geojson", "7"},
                      FixtureCase{"layered.geojson", "1"}, FixtureCase{"layered.geojson", "7"},
                      FixtureCase{"context_pair.geojson", "1"}, FixtureCase{"multipolygon_lot.geojson", "1"},
                      FixtureCase{"multipolygon_lot.geojson", "7"}),
    [](const ::testing::TestParamInfo<FixtureCase>& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.')) + "_seed" + info.param.seed;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(PpmPlaceGeometryDetail, HolesStayEmpty) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("lot_with_hole.geojson"), out);
  ASSERT_EQ(r.code, 0) << describe(r);
  int near_hole = 0;
  for (const Plant& p : cli::load_plants(out)) {
    const double x0 = p.lot_id == "hole-random" ? 25.0 : 225.0;
    const bool in_hole = p.p.x > x0 + 1e-3 && p.p.x < x0 + 30 - 1e-3 && p.p.y > 25 + 1e-3 && p.p.y < 55 - 1e-3;
    EXPECT_FALSE(in_hole) << p.id << " at (" << p.p.x << ", " << p.p.y << ") is in the hole";
    if (p.lot_id == "hole-boundary" && p.p.x > x0 - 3 && p.p.x < x0 + 33 && p.p.y > 22 && p.p.y < 58) ++near_hole;
  }
  // The hole's edges are lot edges too: the boundary band runs around it.
  EXPECT_GT(near_hole, 5);
}

TEST(PpmPlaceGeometryDetail, BuildingsFileGivesSameOutputAsBuildingsInLotsFile) {
  TempDir t;
  const RunResult a = place(t, cli::fixture("building_two_lots.geojson"), t.file("a.geojson"));
  const RunResult b = place(t, cli::fixture("split_lots.geojson"), t.file("b.geojson"),
                            {"--buildings", cli::fixture("split_buildings.geojson")});
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(b.code, 0) << describe(b);
  EXPECT_EQ(cli::without_generator_line(cli::read_text(t.file("a.geojson"))),
            cli::without_generator_line(cli::read_text(t.file("b.geojson"))));
  // And the separate building is honoured: no plant in it or its envelope.
  const cli::Input input = cli::load_input(cli::fixture("building_two_lots.geojson"));
  EXPECT_EQ(cli::check_building_envelopes(cli::load_plants(t.file("b.geojson")), input), "");
}

TEST(PpmPlaceGeometryDetail, EnvelopeSetOverridesClearances) {
  // --set envelope.walls=5 widens the wall clearance of every zone.
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("buildings_doors_windows.geojson"), out, {"--set", "envelope.walls=5"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const cli::Input input = cli::load_input(cli::fixture("buildings_doors_windows.geojson"));
  const std::vector<Plant> plants = cli::load_plants(out);
  ASSERT_FALSE(plants.empty());
  double closest = 1e9;
  for (const Plant& p : plants)
    for (const cli::InBuilding& b : input.buildings)
      closest = std::min(closest, gf::geo::distance_to_boundary(b.footprint, p.p));
  EXPECT_GE(closest, 5.0 - cli::kTol);
  EXPECT_LT(closest, 6.0) << "the dense lot should fill up to the envelope";
}

TEST(PpmPlaceGeometryDetail, EveryPartOfAMultiPolygonLotIsPlanted) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("multipolygon_lot.geojson"), out);
  ASSERT_EQ(r.code, 0) << describe(r);
  int part[4] = {0, 0, 0, 0};
  for (const Plant& p : cli::load_plants(out)) {
    if (p.lot_id == "twin-parts")
      ++part[p.p.x < 35 ? 0 : 1];
    else if (p.lot_id == "twin-strips")
      ++part[p.p.y < 10 ? 2 : 3];
    else
      ADD_FAILURE() << "unexpected lot " << p.lot_id << " (the feature's top-level id names the lot)";
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(part[k], 3) << "part " << k;
}

TEST(PpmPlaceGeometryDetail, FixturesReachIntoTheEnvelopesWhenClearancesAreZero) {
  // The fixtures are dense enough that a tool ignoring the envelope would
  // be caught: with all clearances set to 0, plants come closer than the
  // default clearances to walls, doors and windows.
  TempDir t;
  const std::string in = cli::fixture("buildings_doors_windows.geojson");
  const std::string out = t.file("plants.geojson");
  const RunResult r =
      place(t, in, out, {"--set", "envelope.walls=0", "--set", "envelope.doors=0", "--set", "envelope.windows=0"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const cli::Input input = cli::load_input(in);
  const std::vector<Plant> plants = cli::load_plants(out);
  EXPECT_NE(cli::check_building_envelopes(plants, input), "");
  double wall = 1e9, door = 1e9, window = 1e9;
  for (const Plant& p : plants)
    for (const cli::InBuilding& b : input.buildings) {
      EXPECT_FALSE(gf::geo::contains(b.footprint, p.p)) << p.id << " in a building even with zero clearance";
      wall = std::min(wall, gf::geo::distance_to_boundary(b.footprint, p.p));
      for (Vec2 d : b.doors) door = std::min(door, gf::geo::distance(p.p, d));
      for (Vec2 w : b.windows) window = std::min(window, gf::geo::distance(p.p, w));
    }
  EXPECT_LT(wall, 1.0);
  EXPECT_LT(door, 3.0);
  EXPECT_LT(window, 2.0);
}

// Smallest distance from a plant of `zone` lots to a building wall.
double closest_wall(const std::vector<Plant>& plants, const cli::Input& input, const std::string& zone) {
  double best = 1e9;
  for (const Plant& p : plants) {
    if (input.lot(p.lot_id)->zone != zone) continue;
    for (const cli::InBuilding& b : input.buildings)
      best = std::min(best, gf::geo::distance_to_boundary(b.footprint, p.p));
  }
  return best;
}

TEST(PpmPlaceGeometryDetail, StreetZoneUsesItsNarrowerWallClearance) {
  // configs/zones.json: walls 2 m, but 1.5 m in the street zone. Dense
  // random lots along a building: plants come close to the clearance of
  // their own zone, not closer.
  TempDir t;
  std::vector<Json> features;
  const Json ppm = {{"mu", 1}, {"sigma", 0}, {"tau", 1}};
  features.push_back(cli::lot_feature("res", "residential", rect(0, 0, 40, 30), "random", ppm));
  features.push_back(cli::lot_feature("str", "street", rect(200, 0, 240, 30), "random", ppm));
  for (double x : {0.0, 200.0})
    features.push_back(
        {{"type", "Feature"},
         {"properties", {{"kind", "building"}, {"id", std::string("b").append(std::to_string(static_cast<int>(x)))}}},
         {"geometry",
          {{"type", "Polygon"},
           {"coordinates",
            Json::array({Json::array({{x + 10, 10}, {x + 30, 10}, {x + 30, 20}, {x + 10, 20}, {x + 10, 10}})})}}}});
  const Json doc = cli::feature_collection(features);
  const std::string in = write_input(t, "zones.geojson", doc);
  const std::vector<Plant> plants = place_doc(t, "zones", doc);
  const cli::Input input = cli::load_input(in);
  const double res = closest_wall(plants, input, "residential"), str = closest_wall(plants, input, "street");
  const double res_walls = cli::zone_clearances("residential").walls, str_walls = cli::zone_clearances("street").walls;
  ASSERT_LT(str_walls, res_walls);
  EXPECT_GE(res, res_walls - cli::kTol);
  EXPECT_LT(res, res_walls + 0.5);
  EXPECT_GE(str, str_walls - cli::kTol);
  EXPECT_LT(str, str_walls + 0.4) << "street plants should use the street clearance";
}

// Every strategy on a hard site: a concave lot with a hole, a building
// inside, one crossing the lot edge and one outside whose door clearance
// reaches in; four copies (four random streams).
Json hard_site(const std::string& strategy, const Json& ppm) {
  std::vector<Json> features;
  for (int k = 0; k < 4; ++k) {
    const double dx = 1000.0 * k;
    auto sh = [&](Ring r) {
      for (auto& c : r) c[0] += dx;
      return r;
    };
    auto ring_json = [](const Ring& r) {
      Json a = Json::array();
      for (const auto& c : r) a.push_back({c[0], c[1]});
      a.push_back({r[0][0], r[0][1]});
      return a;
    };
    const Ring outer = sh({{0, 0}, {80, 0}, {80, 60}, {55, 60}, {55, 25}, {25, 25}, {25, 60}, {0, 60}});
    const Ring hole = sh(rect(60, 5, 70, 15));
    Json props = {{"id", strategy + "-" + std::to_string(k)},
                  {"zone", k % 2 ? "street" : "residential"},
                  {"strategy", strategy},
                  {"ppm", ppm}};
    features.push_back({{"type", "Feature"},
                        {"properties", props},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", {ring_json(outer), ring_json(hole)}}}}});
    auto building = [&](const std::string& id, const Ring& r, Json doors, Json windows) {
      for (auto& d : doors) d[0] = d[0].get<double>() + dx;
      for (auto& w : windows) w[0] = w[0].get<double>() + dx;
      features.push_back({{"type", "Feature"},
                          {"properties", {{"kind", "building"}, {"id", id}, {"doors", doors}, {"windows", windows}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", {ring_json(sh(r))}}}}});
    };
    building("inside-" + std::to_string(k), rect(5, 30, 20, 45), Json::array({{12.5, 30}}),
             Json::array({{20, 37.5}, {5, 40}}));
    building("crossing-" + std::to_string(k), rect(30, -10, 45, 8), Json::array({{37.5, 8}}),
             Json::array({{30, 4}, {45, 2}}));
    building("outside-" + std::to_string(k), rect(82, 20, 90, 30), Json::array({{82, 25}}), Json::array());
  }
  return cli::feature_collection(features);
}

class PpmPlaceEveryStrategy : public ::testing::TestWithParam<std::string> {};

TEST_P(PpmPlaceEveryStrategy, RespectsLotHoleBuildingsEnvelopesAndSpacing) {
  TempDir t;
  const Json ppm = {{"mu", 1.5}, {"sigma", 0.3}, {"tau", 1},   {"beta", 4}, {"kappa", 10},
                    {"pi", 3},   {"omega", 6},   {"psi", 0.3}, {"eta", 25}, {"delta", 4}};
  const Json doc = hard_site(GetParam(), ppm);
  const std::string in = write_input(t, "site.geojson", doc);
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, in, out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const cli::Input input = cli::load_input(in);
  const std::vector<Plant> plants = cli::load_plants(out);
  ASSERT_FALSE(plants.empty());
  for (const Plant& p : plants) EXPECT_EQ(p.strategy, GetParam()) << p.id;
  EXPECT_EQ(cli::check_inside_lots(plants, input), "");
  EXPECT_EQ(cli::check_building_envelopes(plants, input), "");
  EXPECT_EQ(cli::check_spacing(plants), "");
  // Every copy gets plants.
  EXPECT_EQ(cli::by_lot(plants).size(), 4u);
}

INSTANTIATE_TEST_SUITE_P(Strategies, PpmPlaceEveryStrategy,
                         ::testing::Values("random", "boundary", "cluster", "equidistant", "single", "regular"));

// ---------------------------------------------------------------------------
// Strategies and their parameters (thesis 5.4.2, Table 5.2)

const Ring kBlock = rect(0, 0, 60, 40);
const Ring kBigBlock = rect(0, 0, 100, 100);

TEST(PpmPlaceStrategies, RandomHigherTauGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1.5}, {"sigma", 0.2}};
  Json lo = base, hi = base;
  lo["tau"] = 0.3;
  hi["tau"] = 1.0;
  const double n_lo = mean_count(t, "tau03", 6, "residential", kBlock, "random", lo);
  const double n_hi = mean_count(t, "tau10", 6, "residential", kBlock, "random", hi);
  EXPECT_GT(n_hi, 50.0);
  EXPECT_LT(n_lo, 0.5 * n_hi) << "tau 0.3 keeps about 30 % of the samples";
  EXPECT_GT(n_lo, 0.15 * n_hi);
}

TEST(PpmPlaceStrategies, TauZeroGivesNoPlants) {
  TempDir t;
  EXPECT_EQ(mean_count(t, "tau0", 3, "residential", kBlock, "random", {{"tau", 0}}), 0.0);
}

TEST(PpmPlaceStrategies, BoundaryPlantsLieWithinBeta) {
  TempDir t;
  for (double beta : {1.5, 4.0}) {
    std::vector<Plant> plants;
    const Ring lshape = {{0, 0}, {60, 0}, {60, 15}, {25, 15}, {25, 40}, {0, 40}};
    mean_count(t, "beta" + std::to_string(static_cast<int>(beta * 10)), 4, "commercial", lshape, "boundary",
               {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}, {"beta", beta}}, &plants);
    ASSERT_FALSE(plants.empty());
    for (const Plant& p : plants) {
      const double dx = 1000.0 * std::stoi(p.lot_id.substr(p.lot_id.rfind('-') + 1));
      const gf::geo::Polygon poly{{{dx, 0}, {dx + 60, 0}, {dx + 60, 15}, {dx + 25, 15}, {dx + 25, 40}, {dx, 40}}, {}};
      EXPECT_LE(gf::geo::distance_to_boundary(poly, p.p), beta + cli::kTol)
          << p.id << " at (" << p.p.x << ", " << p.p.y << ") is farther than beta " << beta << " from the lot edge";
    }
  }
}

TEST(PpmPlaceStrategies, BoundaryWiderBetaGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}};
  Json narrow = base, wide = base;
  narrow["beta"] = 1.5;
  wide["beta"] = 5;
  const double n_narrow = mean_count(t, "narrow", 4, "commercial", kBlock, "boundary", narrow);
  const double n_wide = mean_count(t, "wide", 4, "commercial", kBlock, "boundary", wide);
  EXPECT_GT(n_narrow, 0.0);
  EXPECT_GT(n_wide, 1.5 * n_narrow);
}

TEST(PpmPlaceStrategies, BoundaryBetaZeroGivesNoPlants) {
  TempDir t;
  EXPECT_EQ(mean_count(t, "beta0", 2, "commercial", kBlock, "boundary", {{"beta", 0}, {"tau", 1}}), 0.0);
}

TEST(PpmPlaceStrategies, ClusterPlantsFitInOneDiscOfKappaWhenPiIsOne) {
  TempDir t;
  for (double kappa : {5.0, 12.0}) {
    std::vector<Plant> plants;
    mean_count(t, "pi1k" + std::to_string(static_cast<int>(kappa)), 8, "industrial", kBigBlock, "cluster",
               {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}, {"pi", 1}, {"kappa", kappa}}, &plants);
    const auto lots = cli::by_lot(plants);
    EXPECT_EQ(lots.size(), 8u);
    for (const auto& [id, ps] : lots) {
      EXPECT_GT(ps.size(), 1u) << id;
      EXPECT_LE(cli::enclosing_radius(positions(ps)), kappa + cli::kTol) << id << ": kappa " << kappa;
    }
  }
}

TEST(PpmPlaceStrategies, ClusterPlantsFormAtMostPiGroups) {
  TempDir t;
  const double kappa = 6;
  for (int pi : {2, 3, 5}) {
    std::vector<Plant> plants;
    mean_count(t, "pi" + std::to_string(pi), 8, "industrial", kBigBlock, "cluster",
               {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}, {"pi", pi}, {"kappa", kappa}}, &plants);
    for (const auto& [id, ps] : cli::by_lot(plants)) {
      // Plants of one disc are at most 2 kappa apart, so the "closer than
      // 2 kappa" graph has at most pi components.
      EXPECT_LE(cli::components(positions(ps), 2 * kappa + cli::kTol), pi) << id;
      // Each plant lies within kappa of a disc centre: every plant has at
      // least one other plant... and the whole lot's plants fit in pi discs,
      // so the spread of each group is at most 2 kappa.
    }
  }
}

TEST(PpmPlaceStrategies, ClusterLargerKappaGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}, {"pi", 2}};
  Json small = base, large = base;
  small["kappa"] = 4;
  large["kappa"] = 15;
  const double n_small = mean_count(t, "k4", 10, "industrial", kBigBlock, "cluster", small);
  const double n_large = mean_count(t, "k15", 10, "industrial", kBigBlock, "cluster", large);
  EXPECT_GT(n_small, 0.0);
  EXPECT_GT(n_large, 3.0 * n_small) << "cluster area grows with kappa squared";
}

TEST(PpmPlaceStrategies, ClusterLargerPiGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1}, {"sigma", 0.1}, {"tau", 1}, {"kappa", 6}};
  Json one = base, five = base;
  one["pi"] = 1;
  five["pi"] = 5;
  const double n_one = mean_count(t, "pi1", 30, "industrial", kBigBlock, "cluster", one);
  const double n_five = mean_count(t, "pi5", 30, "industrial", kBigBlock, "cluster", five);
  EXPECT_GT(n_one, 0.0);
  EXPECT_GT(n_five, 1.8 * n_one) << "1..pi clusters: about 3 on average for pi 5";
}

TEST(PpmPlaceStrategies, ClusterPiZeroGivesNoPlants) {
  TempDir t;
  EXPECT_EQ(mean_count(t, "pi0", 3, "industrial", kBlock, "cluster", {{"pi", 0}, {"tau", 1}}), 0.0);
}

TEST(PpmPlaceStrategies, SingleGivesExactlyOnePlant) {
  TempDir t;
  for (const Ring& ring : {kBlock, Ring{{0, 0}, {30, 0}, {30, 5}, {5, 5}, {5, 30}, {0, 30}}}) {
    std::vector<Plant> plants;
    mean_count(t, "single" + std::to_string(ring.size()), 8, "other", ring, "single", {{"tau", 1}}, &plants);
    const auto lots = cli::by_lot(plants);
    EXPECT_EQ(lots.size(), 8u);
    for (const auto& [id, ps] : lots) EXPECT_EQ(ps.size(), 1u) << id;
  }
}

TEST(PpmPlaceStrategies, RegularWithoutJitterIsALatticeOfSpacingOmega) {
  TempDir t;
  for (double eta : {0.0, 30.0}) {
    const double omega = 7;
    std::vector<Plant> plants;
    mean_count(t, "lattice" + std::to_string(static_cast<int>(eta)), 3, "residential", rect(0, 0, 70, 50), "regular",
               {{"mu", 1.5}, {"sigma", 0}, {"tau", 1}, {"omega", omega}, {"psi", 0}, {"eta", eta}}, &plants);
    const double a = eta * 3.14159265358979323846 / 180.0;
    const Vec2 u{std::cos(a), std::sin(a)}, v{-std::sin(a), std::cos(a)};
    for (const auto& [id, ps] : cli::by_lot(plants)) {
      ASSERT_GT(ps.size(), 20u) << id;
      for (double nn : cli::nearest_neighbour(positions(ps))) EXPECT_NEAR(nn, omega, 0.01) << id << " eta " << eta;
      // Differences are whole multiples of omega along the turned axes.
      for (const Plant& p : ps) {
        const Vec2 d = p.p - ps[0].p;
        const double cu = gf::geo::dot(d, u) / omega, cv = gf::geo::dot(d, v) / omega;
        EXPECT_NEAR(cu, std::round(cu), 0.01 / omega * 10) << p.id << " eta " << eta;
        EXPECT_NEAR(cv, std::round(cv), 0.01 / omega * 10) << p.id << " eta " << eta;
      }
    }
  }
}

TEST(PpmPlaceStrategies, RegularJitterStaysWithinPsiOmega) {
  TempDir t;
  const double omega = 8, psi = 0.4;
  std::vector<Plant> plants;
  mean_count(t, "jitter", 3, "residential", rect(0, 0, 80, 56), "regular",
             {{"mu", 1}, {"sigma", 0}, {"tau", 1}, {"omega", omega}, {"psi", psi}, {"eta", 0}}, &plants);
  int off_lattice = 0;
  for (const auto& [id, ps] : cli::by_lot(plants)) {
    ASSERT_GT(ps.size(), 20u);
    const double dx = 1000.0 * std::stoi(id.substr(id.rfind('-') + 1));
    for (const Plant& p : ps) {
      // Cell centres: the lattice is anchored at the lot's box (x0 + (i + 0.5) omega).
      const double fu = (p.p.x - dx) / omega - 0.5, fv = p.p.y / omega - 0.5;
      const double ou = (fu - std::round(fu)) * omega, ov = (fv - std::round(fv)) * omega;
      EXPECT_LE(std::abs(ou), psi * omega / 2 + cli::kTol) << p.id;
      EXPECT_LE(std::abs(ov), psi * omega / 2 + cli::kTol) << p.id;
      off_lattice += std::abs(ou) > 0.05 || std::abs(ov) > 0.05;
    }
  }
  EXPECT_GT(off_lattice, 10) << "psi > 0 should move plants off the cell centres";
}

TEST(PpmPlaceStrategies, RegularSmallerOmegaGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1.5}, {"sigma", 0}, {"tau", 1}, {"psi", 0}};
  Json fine = base, coarse = base;
  fine["omega"] = 6;
  coarse["omega"] = 12;
  const double n_fine = mean_count(t, "w6", 3, "residential", kBlock, "regular", fine);
  const double n_coarse = mean_count(t, "w12", 3, "residential", kBlock, "regular", coarse);
  EXPECT_GT(n_coarse, 0.0);
  EXPECT_GT(n_fine, 3.0 * n_coarse) << "about four times as many cells";
}

TEST(PpmPlaceStrategies, EquidistantSmallerDeltaGivesMorePlants) {
  TempDir t;
  const Json base = {{"mu", 1}, {"sigma", 0}, {"tau", 1}};
  Json dense = base, sparse = base;
  dense["delta"] = 3;
  sparse["delta"] = 9;
  const double n_dense = mean_count(t, "d3", 3, "street", rect(0, 0, 100, 8), "equidistant", dense);
  const double n_sparse = mean_count(t, "d9", 3, "street", rect(0, 0, 100, 8), "equidistant", sparse);
  EXPECT_GT(n_sparse, 5.0);
  EXPECT_GT(n_dense, 2.0 * n_sparse);
}

TEST(PpmPlaceStrategies, EquidistantPlantsStandOnTheMedialAxisDeltaApart) {
  // A 100 m x 8 m street lot: the medial axis is the centre line y = 4
  // (between x = 4 and x = 96, plus spurs to the corners).
  TempDir t;
  const double delta = 6;
  std::vector<Plant> plants;
  mean_count(t, "axis", 2, "street", rect(0, 0, 100, 8), "equidistant",
             {{"mu", 1}, {"sigma", 0}, {"tau", 1}, {"delta", delta}}, &plants);
  for (const auto& [id, ps] : cli::by_lot(plants)) {
    const double dx = 1000.0 * std::stoi(id.substr(id.rfind('-') + 1));
    std::vector<double> xs;
    for (const Plant& p : ps) {
      const double x = p.p.x - dx;
      if (x <= 4.5 || x >= 95.5) continue;
      EXPECT_NEAR(p.p.y, 4.0, 0.02) << p.id;
      xs.push_back(x);
    }
    std::sort(xs.begin(), xs.end());
    ASSERT_GT(xs.size(), 10u) << id;
    for (std::size_t k = 1; k < xs.size(); ++k) {
      EXPECT_GE(xs[k] - xs[k - 1], delta - cli::kTol) << id;
      EXPECT_LE(xs[k] - xs[k - 1], delta + 0.3) << id << ": nothing blocks the walk, so it jumps exactly delta";
    }
  }
}

TEST(PpmPlaceStrategies, ZonePresetsGiveTheirStrategies) {
  // Without a lot strategy, each zone's preset layers apply (configs/zones.json).
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("lots_all_zones.geojson"), out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json zones = cli::read_json(cli::config_dir() + "/zones.json");
  const std::map<std::string, std::string> zone_of = {
      {"res", "residential"}, {"com", "commercial"}, {"ind", "industrial"}, {"str", "street"}, {"oth", "other"}};
  for (const auto& [lot, ps] : cli::by_lot(cli::load_plants(out))) {
    const Json& layers = zones["zones"][zone_of.at(lot)]["layers"];
    for (const Plant& p : ps) {
      ASSERT_GE(p.layer, 0);
      ASSERT_LT(p.layer, static_cast<int>(layers.size())) << p.id;
      EXPECT_EQ(p.strategy, layers[p.layer].at("strategy").get<std::string>()) << p.id;
    }
  }
}

// ---------------------------------------------------------------------------
// Layers

TEST(PpmPlaceLayers, LayeredLotKeepsSpacingAcrossLayersAndNumbersLayers) {
  TempDir t;
  const std::string in = cli::fixture("layered.geojson");
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, in, out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::vector<Plant> plants = cli::load_plants(out);
  const auto lots = cli::by_lot(plants);
  const std::vector<std::string> names = {"equidistant", "boundary", "random"};
  std::map<int, int> per_layer;
  for (const Plant& p : lots.at("layered")) {
    ASSERT_GE(p.layer, 0);
    ASSERT_LE(p.layer, 2);
    EXPECT_EQ(p.strategy, names[p.layer]) << p.id;
    ++per_layer[p.layer];
  }
  EXPECT_EQ(per_layer.size(), 3u) << "every layer adds plants";
  EXPECT_EQ(cli::check_spacing(plants), "");
  EXPECT_EQ(cli::check_inside_lots(plants, cli::load_input(in)), "");
  EXPECT_EQ(cli::check_building_envelopes(plants, cli::load_input(in)), "");
}

TEST(PpmPlaceLayers, LayerObjectsUseTheirOwnParameters) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("layered.geojson"), out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::vector<std::string> names = {"boundary", "cluster", "random"};
  std::map<int, std::vector<double>> radii;
  const auto lots = cli::by_lot(cli::load_plants(out));  // held: a range-for keeps no temporary but the last
  for (const Plant& p : lots.at("layered-objects")) {
    ASSERT_GE(p.layer, 0);
    ASSERT_LE(p.layer, 2);
    EXPECT_EQ(p.strategy, names[p.layer]) << p.id;
    radii[p.layer].push_back(p.radius);
  }
  ASSERT_EQ(radii.size(), 3u);
  EXPECT_NEAR(cli::mean(radii[0]), 2.0, 0.15) << "boundary layer: mu 2";
  EXPECT_NEAR(cli::mean(radii[1]), 1.0, 0.15) << "cluster layer: mu 1";
  EXPECT_NEAR(cli::mean(radii[2]), 1.0, 0.15) << "random layer: mu 1";
  // Boundary layer: within its beta (4) of the lot edge (200..260 x 0..40).
  for (const Plant& p : lots.at("layered-objects"))
    if (p.layer == 0) {
      const double d = std::min({p.p.x - 200, 260 - p.p.x, p.p.y, 40 - p.p.y});
      EXPECT_LE(d, 4 + cli::kTol) << p.id;
    }
}

TEST(PpmPlaceLayers, LaterLayersDoNotMoveEarlierOnes) {
  // Layer k's plants do not depend on the layers after it.
  TempDir t;
  const Json ppm = {{"mu", 1.5}, {"sigma", 0.2}, {"tau", 1}, {"beta", 3}};
  const Json one = cli::copies_of_lot("l", 2, "residential", kBlock, Json::array({"boundary"}), ppm);
  const Json two = cli::copies_of_lot("l", 2, "residential", kBlock, Json::array({"boundary", "random"}), ppm);
  std::vector<Plant> a = place_doc(t, "one", one), b = place_doc(t, "two", two);
  std::set<std::pair<double, double>> first, layer0;
  for (const Plant& p : a) first.insert({p.p.x, p.p.y});
  for (const Plant& p : b)
    if (p.layer == 0) layer0.insert({p.p.x, p.p.y});
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, layer0);
}

// ---------------------------------------------------------------------------
// Context (thesis 5.4.5, eq. 5.4)

double mean_radius(const std::vector<Plant>& ps) {
  std::vector<double> r;
  for (const Plant& p : ps) r.push_back(p.radius);
  return cli::mean(r);
}

TEST(PpmPlaceContext, SmoothingBringsNeighbourRadiiCloser) {
  TempDir t;
  const std::string in = cli::fixture("context_pair.geojson");
  const RunResult on = place(t, in, t.file("on.geojson"), {"--lots-output", t.file("on.lots.geojson")});
  const RunResult off =
      place(t, in, t.file("off.geojson"), {"--no-context", "--lots-output", t.file("off.lots.geojson")});
  ASSERT_EQ(on.code, 0) << describe(on);
  ASSERT_EQ(off.code, 0) << describe(off);
  // xi = 0 in the lots themselves: no smoothing either.
  Json zero = cli::read_json(in);
  for (Json& f : zero["features"]) f["properties"]["ppm"]["xi"] = 0;
  const std::vector<Plant> z = place_doc(t, "xi0", zero);

  const auto a = cli::by_lot(cli::load_plants(t.file("on.geojson")));
  const auto b = cli::by_lot(cli::load_plants(t.file("off.geojson")));
  const auto c = cli::by_lot(z);
  const double gap_on = std::abs(mean_radius(a.at("large")) - mean_radius(a.at("small")));
  const double gap_off = std::abs(mean_radius(b.at("large")) - mean_radius(b.at("small")));
  const double gap_xi0 = std::abs(mean_radius(c.at("large")) - mean_radius(c.at("small")));
  EXPECT_NEAR(gap_off, 4.5, 1e-6) << "sigma 0: radii are exactly mu without context";
  EXPECT_NEAR(gap_xi0, 4.5, 1e-6);
  EXPECT_LT(gap_on, 0.8 * gap_off);
  EXPECT_GT(mean_radius(a.at("small")), 1.5 + 0.1);
  EXPECT_LT(mean_radius(a.at("large")), 6 - 0.1);

  // The lots output shows the smoothed mu, between the two, and xi = 0:
  // the smoothing is applied already, so the file plants the same again.
  const Json on_lots = cli::read_json(t.file("on.lots.geojson"));
  for (const Json& f : on_lots.at("features")) {
    const Json& p = f.at("properties");
    if (p.value("kind", "") == "building") continue;
    EXPECT_GT(p["ppm"]["mu"].get<double>(), 1.5 + 0.1) << p["id"];
    EXPECT_LT(p["ppm"]["mu"].get<double>(), 6 - 0.1) << p["id"];
    EXPECT_NEAR(p["ppm"]["xi"].get<double>(), 0, 1e-9);
  }
  const Json off_lots = cli::read_json(t.file("off.lots.geojson"));
  for (const Json& f : off_lots.at("features")) {
    const Json& p = f.at("properties");
    EXPECT_NEAR(p["ppm"]["mu"].get<double>(), p["id"] == "small" ? 1.5 : 6.0, 1e-9) << p["id"];
  }
}

TEST(PpmPlaceContext, FarLotsAreNotSmoothed) {
  // Lots farther apart than xi keep their own mu.
  TempDir t;
  Json doc = cli::read_json(cli::fixture("context_pair.geojson"));
  // Move "large" 500 m east.
  for (Json& f : doc["features"])
    if (f["properties"]["id"] == "large")
      for (Json& c : f["geometry"]["coordinates"][0]) c[0] = c[0].get<double>() + 500;
  const auto lots = cli::by_lot(place_doc(t, "far", doc));
  EXPECT_NEAR(mean_radius(lots.at("small")), 1.5, 1e-6);
  EXPECT_NEAR(mean_radius(lots.at("large")), 6.0, 1e-6);
}

// ---------------------------------------------------------------------------
// Determinism (thesis 6.2.2; place.h)

// Forty lots of mixed strategies in a grid, with context on: enough work for
// the threads to interleave.
Json grid_site() {
  const std::vector<std::string> strategies = {"random", "boundary", "cluster", "equidistant", "single", "regular"};
  std::vector<Json> features;
  for (int k = 0; k < 40; ++k) {
    const double x = 70.0 * (k % 8), y = 60.0 * (k / 8);
    Ring r = rect(x, y, x + 55 + (k % 3) * 5, y + 45 - (k % 4) * 5);
    const Json ppm = {{"mu", 1.2 + 0.1 * (k % 7)}, {"sigma", 0.2}, {"xi", 120}, {"tau", 0.9}};
    Json strategy = k % 5 == 0 ? Json::array({"equidistant", "boundary", "random"}) : Json(strategies[k % 6]);
    features.push_back(cli::lot_feature(std::string("g").append(std::to_string(k)), k % 2 ? "residential" : "other", r,
                                        strategy, ppm));
  }
  return cli::feature_collection(features);
}

TEST(PpmPlaceDeterminism, TwoRunsGiveByteIdenticalOutput) {
  TempDir t;
  for (const std::string f : {"lots_all_strategies.geojson", "lots_all_zones.geojson", "layered.geojson"}) {
    const std::string in = cli::fixture(f);
    const std::string out = t.file("out.geojson");  // same path: the generator line is the same too
    ASSERT_EQ(place(t, in, out).code, 0);
    const std::string first = cli::read_text(out);
    ASSERT_EQ(place(t, in, out).code, 0);
    EXPECT_EQ(first, cli::read_text(out)) << f;
  }
}

TEST(PpmPlaceDeterminism, ThreadCountDoesNotChangeOutput) {
  TempDir t;
  const std::string in = write_input(t, "grid.geojson", grid_site());
  const RunResult a = place(t, in, t.file("t1.geojson"), {"--threads", "1"});
  const RunResult b = place(t, in, t.file("t2.geojson"), {"--threads", "2"});
  const RunResult c = place(t, in, t.file("t0.geojson"), {"--threads", "0"});
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(b.code, 0) << describe(b);
  ASSERT_EQ(c.code, 0) << describe(c);
  const std::string one = cli::without_generator_line(cli::read_text(t.file("t1.geojson")));
  EXPECT_GT(cli::load_plants(t.file("t1.geojson")).size(), 500u);
  EXPECT_EQ(one, cli::without_generator_line(cli::read_text(t.file("t2.geojson"))));
  EXPECT_EQ(one, cli::without_generator_line(cli::read_text(t.file("t0.geojson"))));
}

std::map<std::string, std::vector<std::string>> features_by_lot(const std::string& path) {
  std::map<std::string, std::vector<std::string>> m;
  const Json doc = cli::read_json(path);
  for (const Json& f : doc.at("features")) m[f["properties"]["lot_id"].get<std::string>()].push_back(f.dump());
  return m;
}

TEST(PpmPlaceDeterminism, ReversedLotOrderGivesSamePlantsPerLot) {
  TempDir t;
  for (const std::string name : {"lots_all_strategies.geojson", "context_pair.geojson", "grid"}) {
    Json doc = name == "grid" ? grid_site() : cli::read_json(cli::fixture(name));
    const std::string fwd = write_input(t, "fwd.geojson", doc);
    std::reverse(doc["features"].begin(), doc["features"].end());
    const std::string rev = write_input(t, "rev.geojson", doc);
    ASSERT_EQ(place(t, fwd, t.file("fwd.out")).code, 0);
    ASSERT_EQ(place(t, rev, t.file("rev.out")).code, 0);
    const auto a = features_by_lot(t.file("fwd.out")), b = features_by_lot(t.file("rev.out"));
    EXPECT_EQ(a.size(), b.size()) << name;
    for (const auto& [lot, fs] : a) {
      ASSERT_TRUE(b.count(lot)) << name << ": " << lot;
      EXPECT_EQ(fs, b.at(lot)) << name << ": plants of lot " << lot << " changed with the lot order";
    }
  }
}

TEST(PpmPlaceDeterminism, LotPlantsDoNotDependOnOtherLots) {
  // place.h: a lot's plants depend on its geometry, nearby buildings, its
  // parameters and the seed only (context off here).
  TempDir t;
  const Json all = cli::read_json(cli::fixture("lots_all_strategies.geojson"));
  Json some = all;
  some["features"] = Json::array();
  for (const Json& f : all["features"])
    if (f["properties"].value("kind", "") == "building" || f["properties"]["id"] == "random-lot" ||
        f["properties"]["id"] == "regular-lot")
      some["features"].push_back(f);
  ASSERT_EQ(place(t, write_input(t, "all.geojson", all), t.file("all.out")).code, 0);
  ASSERT_EQ(place(t, write_input(t, "some.geojson", some), t.file("some.out")).code, 0);
  const auto a = features_by_lot(t.file("all.out")), b = features_by_lot(t.file("some.out"));
  for (const std::string lot : {"random-lot", "regular-lot"}) EXPECT_EQ(a.at(lot), b.at(lot)) << lot;
}

TEST(PpmPlaceDeterminism, SeedChangesThePlants) {
  TempDir t;
  const std::string in = cli::fixture("lots_all_strategies.geojson");
  ASSERT_EQ(place(t, in, t.file("s1.geojson"), {"--seed", "1"}).code, 0);
  ASSERT_EQ(place(t, in, t.file("s2.geojson"), {"--seed", "2"}).code, 0);
  const auto a = features_by_lot(t.file("s1.geojson")), b = features_by_lot(t.file("s2.geojson"));
  EXPECT_NE(a.at("random-lot"), b.at("random-lot"));
  EXPECT_NE(a.at("cluster-lot"), b.at("cluster-lot"));
}

// ---------------------------------------------------------------------------
// Bad input: exit 1, a message naming the file and the problem, no output

struct BadCase {
  std::string file;
  std::vector<std::string> expect;  // substrings of stderr (besides the file name)
};

class PpmPlaceBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(PpmPlaceBadInput, ExitsOneNamesFileAndProblemAndWritesNothing) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture(GetParam().file), out,
                            {"--lots-output", t.file("lots.geojson"), "--preview", t.file("p.png")});
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_NE(r.err.find(GetParam().file), std::string::npos) << "stderr does not name the file: " << r.err;
  for (const std::string& s : GetParam().expect)
    EXPECT_NE(r.err.find(s), std::string::npos) << "stderr lacks '" << s << "': " << r.err;
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  EXPECT_TRUE(t.entries().empty()) << "left in the output folder: " << testing::PrintToString(t.entries());
}

INSTANTIATE_TEST_SUITE_P(Files, PpmPlaceBadInput,
                         ::testing::Values(BadCase{"bad_json.geojson", {"invalid JSON"}},
                                           BadCase{"bad_point_lot.geojson", {"Point", "'pt'"}},
                                           BadCase{"bad_linestring_lot.geojson", {"LineString", "'line'"}},
                                           BadCase{"bad_bowtie.geojson", {"self-intersection", "'bowtie'"}},
                                           BadCase{"bad_zero_area.geojson", {"zero area", "'flat'"}},
                                           BadCase{"bad_unknown_zone.geojson", {"unknown zone", "park"}},
                                           BadCase{"bad_unknown_strategy.geojson", {"unknown strategy", "spiral"}},
                                           BadCase{"bad_param_range.geojson", {"mu", "50", "range"}},
                                           BadCase{"bad_unknown_param.geojson", {"unknown parameter", "nu"}},
                                           BadCase{"bad_missing_id.geojson", {"id", "feature 0"}},
                                           BadCase{"bad_duplicate_id.geojson", {"duplicate", "twin"}},
                                           BadCase{"bad_building_doors.geojson", {"doors", "'house'"}},
                                           BadCase{"no_zone.geojson", {"zone", "--default-zone"}},
                                           BadCase{"mixed_one_bad.geojson", {"bad-bowtie"}},
                                           BadCase{"does_not_exist.geojson", {"no such file"}}),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('.'));
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(PpmPlaceBadInputDetail, SkipInvalidWarnsAndPlantsTheGoodLots) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult r = place(t, cli::fixture("mixed_one_bad.geojson"), out, {"--skip-invalid"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad-bowtie"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad-zone"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mixed_one_bad.geojson"), std::string::npos) << r.err;
  const auto lots = cli::by_lot(cli::load_plants(out));
  EXPECT_TRUE(lots.count("good-1"));
  EXPECT_TRUE(lots.count("good-2"));
  EXPECT_FALSE(lots.count("bad-bowtie"));
  EXPECT_FALSE(lots.count("bad-zone"));
  EXPECT_EQ(lots.size(), 2u);
}

TEST(PpmPlaceBadInputDetail, SkipInvalidQuietPrintsNoWarning) {
  TempDir t;
  const RunResult r =
      place(t, cli::fixture("mixed_one_bad.geojson"), t.file("plants.geojson"), {"--skip-invalid", "-q"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.err, "");
}

TEST(PpmPlaceBadInputDetail, SkipInvalidWithNothingLeftFails) {
  TempDir t;
  const RunResult r = place(t, cli::fixture("bad_bowtie.geojson"), t.file("plants.geojson"), {"--skip-invalid"});
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_NE(r.err.find("no lots"), std::string::npos) << r.err;
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceBadInputDetail, DefaultZoneFillsAMissingZone) {
  TempDir t;
  const std::string lots = t.file("lots.geojson");
  const RunResult r = place(t, cli::fixture("no_zone.geojson"), t.file("plants.geojson"),
                            {"--default-zone", "commercial", "--lots-output", lots});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(cli::read_json(lots)["features"][0]["properties"]["zone"], "commercial");
}

TEST(PpmPlaceBadInputDetail, LonLatDataOutOfRangeSuggestsMetres) {
  // A planar fixture read as lon/lat (the default) is out of range.
  TempDir t;
  const RunResult r =
      cli::run_ppm_place({"-i", cli::fixture("lots_all_strategies.geojson"), "-o", t.file("o.geojson")}, t);
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_NE(r.err.find("--units metres"), std::string::npos) << r.err;
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceBadInputDetail, BadConfigFileExitsOne) {
  TempDir t;
  const std::string cfg = (t.path().string() + ".config.json");
  cli::write_text(cfg, "{\"zones\": {\"residential\": {\"ppm\": {\"mu\": 50}}}}");
  const RunResult r = place(t, cli::fixture("lots_all_zones.geojson"), t.file("o.geojson"), {"--config", cfg});
  std::remove(cfg.c_str());
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_NE(r.err.find("mu"), std::string::npos) << r.err;
  EXPECT_TRUE(t.entries().empty());
}

// ---------------------------------------------------------------------------
// Usage errors (exit 2) and unwritable outputs (exit 3)

TEST(PpmPlaceUsage, MissingOutputExitsTwo) {
  TempDir t;
  const RunResult r = cli::run_ppm_place({"--units", "metres", "-i", cli::fixture("context_pair.geojson")}, t);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

TEST(PpmPlaceUsage, BothInputAndOsmHighwaysExitTwo) {
  TempDir t;
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), t.file("o.geojson"),
                            {"--osm-highways", cli::fixture("context_pair.geojson")});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_FALSE(r.err.empty());
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceUsage, NoInputAtAllExitsTwo) {
  TempDir t;
  const RunResult r = cli::run_ppm_place({"-o", t.file("o.geojson")}, t);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceUsage, OsmAreasWithoutHighwaysExitsTwo) {
  TempDir t;
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), t.file("o.geojson"),
                            {"--osm-areas", cli::fixture("context_pair.geojson")});
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceUsage, BadFlagValuesExitTwo) {
  TempDir t;
  const std::string in = cli::fixture("context_pair.geojson"), out = t.file("o.geojson");
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"-i", in, "-o", out, "--units", "feet"},
           {"--units", "metres", "-i", in, "-o", out, "--no-such-flag"},
           {"--units", "metres", "-i", in, "-o", out, "--default-zone", "park"},
           {"--units", "metres", "-i", in, "-o", out, "--threads", "-1"},
           {"--units", "metres", "-i", in, "-o", out, "--preview", t.file("p.png"), "--preview-size", "10"},
           {"--units", "metres", "-i", in, "-o", out, "--set", "mu=50"},
           {"--units", "metres", "-i", in, "-o", out, "--set", "nonsense"},
           {"--units", "metres", "-i", in, "-o", out, "--set", "mu=abc"}}) {
    const RunResult r = cli::run_ppm_place(args, t);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_FALSE(r.err.empty()) << r.command;
  }
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceUsage, UnwritableOutputExitsThree) {
  TempDir t;
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), "/nonexistent/dir/out.geojson",
                            {"--lots-output", t.file("lots.geojson")});
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_NE(r.err.find("/nonexistent/dir/out.geojson"), std::string::npos) << r.err;
  EXPECT_TRUE(t.entries().empty()) << "a failed run must write none of its outputs: "
                                   << testing::PrintToString(t.entries());
}

TEST(PpmPlaceUsage, UnwritableSecondOutputLeavesNoFirstOutput) {
  // Outputs are atomic as a set (core/output.h): when --lots-output cannot be
  // written, the plants file must not appear either, nor any temporary.
  TempDir t;
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), t.file("plants.geojson"),
                            {"--lots-output", "/nonexistent/dir/lots.geojson"});
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_TRUE(t.entries().empty()) << testing::PrintToString(t.entries());
}

TEST(PpmPlaceUsage, OutputIntoADirectoryPathExitsThree) {
  TempDir t;
  fs::create_directory(t.file("adir"));
  const RunResult r = place(t, cli::fixture("context_pair.geojson"), t.file("adir"));
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_EQ(t.entries(), std::vector<std::string>{"adir"});
}

// ---------------------------------------------------------------------------
// Help

TEST(PpmPlaceHelp, HelpExitsZeroAndListsTheFlags) {
  TempDir t;
  const RunResult r = cli::run_ppm_place({"--help"}, t);
  EXPECT_EQ(r.code, 0) << describe(r);
  for (const char* flag : {"--input", "--buildings", "--osm-highways", "--osm-areas", "--osm-buildings", "--output",
                           "--preview", "--lots-output", "--units", "--default-zone", "--skip-invalid", "--no-context",
                           "--threads", "--help-params", "--seed", "--set", "--config"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << "--help does not mention " << flag;
}

TEST(PpmPlaceHelp, HelpParamsExitsZeroAndListsEveryParameter) {
  TempDir t;
  const RunResult r = cli::run_ppm_place({"--help-params"}, t);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.err, "") << "--help-params should not print an error";
  for (const char* name : {"mu", "sigma", "tau", "beta", "kappa", "pi", "omega", "psi", "eta", "delta", "xi", "alpha",
                           "rho", "theta", "gamma", "lambda"}) {
    bool found = false;
    std::size_t pos = 0;
    while ((pos = r.out.find(std::string("\n") + name + " ", pos)) != std::string::npos) {
      found = true;
      break;
    }
    EXPECT_TRUE(found) << "--help-params has no line for " << name << ":\n" << r.out;
  }
  EXPECT_NE(r.out.find("1-10"), std::string::npos) << "mu's range";
}

TEST(PpmPlaceHelp, VersionExitsZero) {
  TempDir t;
  const RunResult r = cli::run_ppm_place({"--version"}, t);
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.out.find("ppm-place"), std::string::npos);
}

// ---------------------------------------------------------------------------
// Preview

TEST(PpmPlacePreview, WritesAPngOfTheRequestedSize) {
  TempDir t;
  const std::string png = t.file("preview.png");
  const RunResult r = place(t, cli::fixture("lots_all_strategies.geojson"), t.file("plants.geojson"),
                            {"--preview", png, "--preview-size", "400"});
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::string bytes = cli::read_text(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  const unsigned w = be32(16), h = be32(20);
  EXPECT_EQ(std::max(w, h), 400u) << w << " x " << h;
  EXPECT_GT(std::min(w, h), 0u);
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
}

TEST(PpmPlacePreview, NoPreviewUnlessAsked) {
  TempDir t;
  ASSERT_EQ(place(t, cli::fixture("context_pair.geojson"), t.file("plants.geojson")).code, 0);
  EXPECT_EQ(t.entries(), std::vector<std::string>{"plants.geojson"});
}

// ---------------------------------------------------------------------------
// Real data (skipped when GF_SHARED_DATA is not there)

// Local metres around a reference point, good to a few millimetres over a
// few kilometres (for distances near buildings).
struct LocalFrame {
  double lon0 = 0, lat0 = 0, mx = 1, my = 1;
  explicit LocalFrame(Vec2 ref) : lon0(ref.x), lat0(ref.y) {
    const double phi = lat0 * 3.14159265358979323846 / 180.0;
    my = 111132.954 - 559.822 * std::cos(2 * phi) + 1.175 * std::cos(4 * phi);
    mx = 111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi);
  }
  Vec2 operator()(Vec2 p) const { return {(p.x - lon0) * mx, (p.y - lat0) * my}; }
  gf::geo::MultiPolygon operator()(gf::geo::MultiPolygon m) const {
    for (auto& poly : m) {
      for (auto& v : poly.outer) v = (*this)(v);
      for (auto& h : poly.holes)
        for (auto& v : h) v = (*this)(v);
    }
    return m;
  }
};

// Checks lon/lat plants against a lots output (lots and buildings).
void check_real_output(const std::string& plants_path, const std::string& lots_path, double tol_m) {
  const Json lots_doc = cli::read_json(lots_path);
  const std::vector<Plant> raw = cli::load_plants(plants_path);
  ASSERT_FALSE(raw.empty());
  const LocalFrame frame(raw.front().p);
  std::map<std::string, gf::geo::MultiPolygon> lots;
  std::map<std::string, std::string> zone;
  struct B {
    gf::geo::MultiPolygon fp;
    gf::geo::Box box;
  };
  std::vector<B> buildings;
  struct R {
    std::vector<Vec2> line;
    double clearance;
  };
  std::vector<R> roads;
  for (const Json& f : lots_doc.at("features")) {
    const Json& p = f.at("properties");
    if (p.value("kind", "") == "road") {
      R r{{}, p.at("clearance").get<double>()};
      for (const Json& c : f.at("geometry").at("coordinates"))
        r.line.push_back(frame(Vec2{c[0].get<double>(), c[1].get<double>()}));
      roads.push_back(std::move(r));
      continue;
    }
    const gf::geo::MultiPolygon m = frame(cli::geometry_polygons(f.at("geometry")));
    if (p.value("kind", "") == "building")
      buildings.push_back({m, gf::geo::bounds(m)});
    else {
      lots[p.at("id")] = m;
      zone[p.at("id")] = p.at("zone");
    }
  }
  ASSERT_FALSE(lots.empty());
  std::vector<Plant> plants = raw;
  for (Plant& p : plants) p.p = frame(p.p);
  int outside = 0, in_building = 0, near_wall = 0;
  for (const Plant& p : plants) {
    ASSERT_TRUE(lots.count(p.lot_id)) << p.id;
    const auto& lot = lots.at(p.lot_id);
    if (!gf::geo::contains(lot, p.p) && gf::geo::distance_to_boundary(lot, p.p) > tol_m) {
      if (++outside <= 5) ADD_FAILURE() << p.id << " lies outside its lot";
    }
    const double walls = cli::zone_clearances(zone.at(p.lot_id)).walls;
    for (const B& b : buildings) {
      if (!b.box.inflated(walls + 1).contains(p.p)) continue;
      if (gf::geo::contains(b.fp, p.p)) {
        if (++in_building <= 5) ADD_FAILURE() << p.id << " stands in a building";
      } else if (gf::geo::distance_to_boundary(b.fp, p.p) < walls - tol_m) {
        if (++near_wall <= 5)
          ADD_FAILURE() << p.id << " is " << gf::geo::distance_to_boundary(b.fp, p.p) << " m from a wall (clearance "
                        << walls << ")";
      }
    }
  }
  int on_road = 0;
  for (const Plant& p : plants)
    for (const R& r : roads)
      for (std::size_t i = 0; i + 1 < r.line.size(); ++i)
        if (gf::geo::distance_to_segment(p.p, r.line[i], r.line[i + 1]) < r.clearance - tol_m && ++on_road <= 5)
          ADD_FAILURE() << p.id << " stands within " << r.clearance << " m of a road";
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(in_building, 0);
  EXPECT_EQ(near_wall, 0);
  EXPECT_EQ(on_road, 0);
  // Lon/lat output has 7 decimals (about 1 cm): a looser tolerance.
  EXPECT_EQ(cli::check_spacing(plants, tol_m), "");
}

TEST(PpmPlaceRealData, OsmNeukoellnPlantsInsideBlocksAndOutsideBuildings) {
  const std::string dir = cli::shared_data("geo/osm-berlin-neukoelln");
  if (!fs::exists(dir + "/highways.geojson")) GTEST_SKIP() << "shared data not found: " << dir;
  TempDir t;
  const RunResult r = cli::run_ppm_place(
      {"--osm-highways", dir + "/highways.geojson", "--osm-areas", dir + "/areas.geojson", "--osm-buildings",
       dir + "/buildings.geojson", "-o", t.file("plants.geojson"), "--lots-output", t.file("lots.geojson")},
      t);
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json lots = cli::read_json(t.file("lots.geojson"));
  int n_lots = 0, n_buildings = 0;
  int n_roads = 0;
  for (const Json& f : lots["features"]) {
    const std::string kind = f["properties"].value("kind", "");
    (kind == "building" ? n_buildings : kind == "road" ? n_roads : n_lots)++;
  }
  EXPECT_GT(n_roads, 0);
  EXPECT_GT(n_lots, 0);
  EXPECT_GT(n_buildings, 0);
  EXPECT_GT(cli::load_plants(t.file("plants.geojson")).size(), 50u);
  check_real_output(t.file("plants.geojson"), t.file("lots.geojson"), 0.02);
}

TEST(PpmPlaceRealData, CambridgeParcelsWithDefaultZone) {
  const std::string file = cli::shared_data("geo/cambridge-ma-parcels/parcels_cambridgeport.geojson");
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  TempDir t;
  // Some parcels are degenerate (spikes that touch themselves): without
  // --skip-invalid the run fails naming the first one.
  const RunResult strict =
      cli::run_ppm_place({"-i", file, "--default-zone", "residential", "-o", t.file("plants.geojson")}, t);
  if (strict.code != 0) {
    EXPECT_EQ(strict.code, 1) << describe(strict);
    EXPECT_NE(strict.err.find("parcels_cambridgeport.geojson"), std::string::npos) << strict.err;
    EXPECT_NE(strict.err.find("invalid polygon"), std::string::npos) << strict.err;
    EXPECT_TRUE(t.entries().empty());
  }
  const RunResult r = cli::run_ppm_place({"-i", file, "--default-zone", "residential", "--skip-invalid", "-o",
                                          t.file("plants.geojson"), "--lots-output", t.file("lots.geojson")},
                                         t);
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json lots = cli::read_json(t.file("lots.geojson"));
  EXPECT_GT(lots["features"].size(), 900u);
  for (const Json& f : lots["features"]) EXPECT_EQ(f["properties"]["zone"], "residential");
  EXPECT_GT(cli::load_plants(t.file("plants.geojson")).size(), 1000u);
  check_real_output(t.file("plants.geojson"), t.file("lots.geojson"), 0.02);
}

}  // namespace

// A road given as a lots-file feature keeps plants its clearance away, in
// every lot it reaches, and a bad road is a clear error.
TEST(PpmPlaceRoads, RoadFeatureKeepsPlantsAway) {
  cli::TempDir t;
  const Json rect = Json::array({Json::array(
      {Json::array({0, 0}), Json::array({80, 0}), Json::array({80, 40}), Json::array({0, 40}), Json::array({0, 0})})});
  const Json rect2 = Json::array({Json::array({Json::array({0, 40}), Json::array({80, 40}), Json::array({80, 80}),
                                               Json::array({0, 80}), Json::array({0, 40})})});
  const Json road_line = Json::array({Json::array({-5, 30}), Json::array({85, 50})});
  Json fc = {
      {"type", "FeatureCollection"},
      {"features",
       Json::array({{{"type", "Feature"},
                     {"properties", {{"id", "a"}, {"zone", "other"}, {"strategy", "random"}, {"ppm", {{"mu", 1.5}}}}},
                     {"geometry", {{"type", "Polygon"}, {"coordinates", rect}}}},
                    {{"type", "Feature"},
                     {"properties", {{"id", "b"}, {"zone", "other"}, {"strategy", "random"}, {"ppm", {{"mu", 1.5}}}}},
                     {"geometry", {{"type", "Polygon"}, {"coordinates", rect2}}}},
                    {{"type", "Feature"},
                     {"properties", {{"kind", "road"}, {"clearance", 4.0}}},
                     {"geometry", {{"type", "LineString"}, {"coordinates", road_line}}}}})}};
  cli::write_text(t.file("lots.geojson"), fc.dump());
  const auto r = cli::run_ppm_place({"-i", t.file("lots.geojson"), "--units", "metres", "-o", t.file("p.geojson")}, t);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto plants = cli::load_plants(t.file("p.geojson"));
  ASSERT_GT(plants.size(), 100u);
  std::size_t near = 0, both_sides = 0;
  for (const auto& p : plants) {
    const double d = gf::geo::distance_to_segment(p.p, {-5, 30}, {85, 50});
    if (d < 4.0 - 2e-3) ++near;
    if (d < 6.0) ++both_sides;
  }
  EXPECT_EQ(near, 0u);
  EXPECT_GT(both_sides, 5u);  // plants do come close to the band: it is not a wider hole

  fc["features"][2]["geometry"] = {{"type", "Point"}, {"coordinates", Json::array({1, 1})}};
  cli::write_text(t.file("bad.geojson"), fc.dump());
  const auto bad = cli::run_ppm_place({"-i", t.file("bad.geojson"), "--units", "metres", "-o", t.file("q.geojson")}, t);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("a road needs a LineString"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(t.file("q.geojson")));
}

// ---------------------------------------------------------------------------
// Hostile sizes (tests/data/hostile/forestry.json has the small files):
// refused from the estimate before any work, or done in time.

TEST(PpmPlaceHostile, LotOfAThousandSquareKilometresIsRefusedAtOnce) {
  TempDir t;
  const Ring ring = {{0, 0}, {31623, 0}, {31623, 31623}, {0, 31623}};
  cli::write_text(t.file("in.geojson"),
                  cli::feature_collection({cli::lot_feature("huge", "other", ring, nullptr, nullptr)}).dump());
  const auto start = std::chrono::steady_clock::now();
  const RunResult r =
      cli::run_ppm_place({"-i", t.file("in.geojson"), "--units", "metres", "-o", t.file("o.geojson")}, t);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_NE(r.err.find("in.geojson: feature 0 (id 'huge')"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than the limit of 1000000 (--max-plants)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.file("o.geojson")));
  // The flag moves the limit: a lot of 400 x 400 m (about 4,500 plants
  // estimated) fails under a limit of 100 and passes under one of 1e5.
  const Ring small = {{0, 0}, {400, 0}, {400, 400}, {0, 400}};
  cli::write_text(t.file("in.geojson"),
                  cli::feature_collection({cli::lot_feature("s", "other", small, nullptr, nullptr)}).dump());
  EXPECT_EQ(cli::run_ppm_place(
                {"-i", t.file("in.geojson"), "--units", "metres", "--max-plants", "100", "-o", t.file("o.geojson")}, t)
                .code,
            1);
  EXPECT_EQ(cli::run_ppm_place(
                {"-i", t.file("in.geojson"), "--units", "metres", "--max-plants", "1e5", "-o", t.file("o.geojson")}, t)
                .code,
            0);
}

TEST(PpmPlaceHostile, RoadOfTwoThousandKilometresIsKeptOffInTime) {
  TempDir t;
  const Ring ring = {{0, 0}, {60, 0}, {60, 60}, {0, 60}};
  Json road = {{"type", "Feature"},
               {"properties", {{"kind", "road"}, {"clearance", 4}}},
               {"geometry", {{"type", "LineString"}, {"coordinates", {{-1.0e6, -1.0e6}, {1.0e6, 1.0e6}}}}}};
  cli::write_text(t.file("in.geojson"),
                  cli::feature_collection({cli::lot_feature("a", "other", ring, "random", nullptr), road}).dump());
  const auto start = std::chrono::steady_clock::now();
  const RunResult r =
      cli::run_ppm_place({"-i", t.file("in.geojson"), "--units", "metres", "-o", t.file("o.geojson")}, t);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::vector<Plant> plants = cli::load_plants(t.file("o.geojson"));
  ASSERT_GT(plants.size(), 20u);
  std::size_t both_sides[2] = {0, 0};
  for (const Plant& p : plants) {
    const double off = std::abs(p.p.y - p.p.x) / std::sqrt(2.0);  // distance to the line y = x
    EXPECT_GE(off, 4.0 - cli::kTol) << p.id;
    ++both_sides[p.p.y > p.p.x ? 1 : 0];
  }
  EXPECT_GT(both_sides[0], 5u);
  EXPECT_GT(both_sides[1], 5u);
}

// Spacing across lot lines (issue: two trees of adjacent lots 0.68 m apart
// where the rule asks 4 m): four lots meeting at a corner, no edge clearance,
// dense random plants. By default no pair of plants of different lots is
// closer than r(x) + r(y); with --independent-lots many are (the test would
// see a pass that did nothing). The lots' order in the file changes nothing.
TEST(PpmPlaceAcrossLots, NoPairOfNeighboursBreaksTheSpacingRule) {
  TempDir t;
  auto lot = [](const std::string& id, double x, double y) {
    return Json{
        {"type", "Feature"},
        {"properties",
         {{"id", id},
          {"zone", "residential"},
          {"strategy", "random"},
          {"edge_clearance", 0},
          {"ppm", {{"mu", 2.0}, {"sigma", 0.3}, {"tau", 1}}}}},
        {"geometry",
         {{"type", "Polygon"},
          {"coordinates",
           Json::array({Json::array({Json::array({x, y}), Json::array({x + 30, y}), Json::array({x + 30, y + 30}),
                                     Json::array({x, y + 30}), Json::array({x, y})})})}}}};
  };
  const Json forward = {
      {"type", "FeatureCollection"},
      {"features", Json::array({lot("a", 0, 0), lot("b", 30, 0), lot("c", 0, 30), lot("d", 30, 30)})}};
  Json backward = forward;
  std::reverse(backward["features"].begin(), backward["features"].end());
  const std::string in_f = write_input(t, "forward.geojson", forward),
                    in_b = write_input(t, "backward.geojson", backward);
  auto across = [](const std::vector<cli::Plant>& plants) {
    int n = 0;
    for (std::size_t i = 0; i < plants.size(); ++i)
      for (std::size_t j = i + 1; j < plants.size(); ++j)
        if (plants[i].lot_id != plants[j].lot_id &&
            std::hypot(plants[i].p.x - plants[j].p.x, plants[i].p.y - plants[j].p.y) <
                plants[i].radius + plants[j].radius - 2e-3)  // the output rounds to the millimetre
          ++n;
    return n;
  };
  ASSERT_EQ(place(t, in_f, t.file("f.geojson"), {"--seed", "3"}).code, 0);
  ASSERT_EQ(place(t, in_b, t.file("b.geojson"), {"--seed", "3"}).code, 0);
  ASSERT_EQ(place(t, in_f, t.file("i.geojson"), {"--seed", "3", "--independent-lots"}).code, 0);
  const auto f = cli::load_plants(t.file("f.geojson")), b = cli::load_plants(t.file("b.geojson")),
             ind = cli::load_plants(t.file("i.geojson"));
  EXPECT_EQ(across(f), 0);
  EXPECT_GT(across(ind), 10) << "the lots alone already keep apart: the test shows nothing";
  EXPECT_GT(f.size(), ind.size() * 8 / 10) << "too many plants dropped";
  // The same plants whatever the lots' order (as sets: the file order differs).
  auto key = [](const std::vector<cli::Plant>& plants) {
    std::vector<std::tuple<std::string, long, long>> k;
    for (const auto& p : plants) k.emplace_back(p.lot_id, std::lround(p.p.x * 1000), std::lround(p.p.y * 1000));
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(key(f), key(b));
  // Lot "a" (the smallest id) keeps every plant it had alone.
  std::size_t a_alone = 0, a_now = 0;
  for (const auto& p : ind) a_alone += p.lot_id == "a";
  for (const auto& p : f) a_now += p.lot_id == "a";
  EXPECT_EQ(a_now, a_alone);
}
