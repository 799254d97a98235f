// Street trees: in OSM mode the verges between kerb and property line
// become street lots, planted equidistantly along the road, clear of the
// carriageway and of junctions, and keeping the spacing rule with the
// gardens beside them; and the statistics that compare them with surveyed
// street trees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::RunResult;
using cli::TempDir;
using gf::geo::Vec2;

std::string describe(const RunResult& r) { return r.command + "\n" + r.err; }

// Three streets each way, 120 m apart (residential: 4 m kerb), in metres.
Json grid_highways() {
  std::vector<Json> f;
  auto road = [&](Json coords) {
    f.push_back({{"type", "Feature"},
                 {"properties", {{"highway", "residential"}}},
                 {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
  };
  for (double c : {0.0, 120.0, 240.0}) {
    road(Json::array({Json::array({c, -20.0}), Json::array({c, 260.0})}));
    road(Json::array({Json::array({-20.0, c}), Json::array({260.0, c})}));
  }
  return cli::feature_collection(f);
}

double to_roads(Vec2 p) {
  double d = 1e300;
  for (double c : {0.0, 120.0, 240.0}) d = std::min({d, std::abs(p.x - c), std::abs(p.y - c)});
  return d;
}

TEST(StreetTrees, VergesOfAGridArePlantedAlongTheRoad) {
  TempDir t;
  cli::write_text(t.file("highways.geojson"), grid_highways().dump());
  const RunResult r = cli::run_ppm_place({"--osm-highways", t.file("highways.geojson"), "--units", "metres", "-o",
                                          t.file("plants.geojson"), "--lots-output", t.file("lots.geojson")},
                                         t);
  ASSERT_EQ(r.code, 0) << describe(r);
  std::map<std::string, std::string> zone;
  const Json lots_json = cli::read_json(t.file("lots.geojson"));
  for (const Json& f : lots_json["features"])
    if (f["properties"].contains("zone")) zone[f["properties"]["id"]] = f["properties"]["zone"];
  const auto plants = cli::load_plants(t.file("plants.geojson"));
  const auto lots = cli::by_lot(plants);
  // The four inner blocks have four verges each, of 104 m (120 less 8 m at each junction).
  int full_verges = 0;
  for (const auto& [id, ps] : lots) {
    if (zone[id] != "street") continue;
    std::vector<double> along;
    for (const cli::Plant& p : ps) {
      const double d = to_roads(p.p);
      EXPECT_GE(d, 4.0 - cli::kTol) << id << ": on the carriageway";
      EXPECT_LE(d, 7.0 + cli::kTol) << id << ": past the property line";
      for (double x : {0.0, 120.0, 240.0})
        for (double y : {0.0, 120.0, 240.0})
          EXPECT_GE(std::hypot(p.p.x - x, p.p.y - y), 8.0) << id << ": at the junction (" << x << ", " << y << ")";
      // Position along the road the verge follows.
      const bool along_x = std::min({std::abs(p.p.y), std::abs(p.p.y - 120), std::abs(p.p.y - 240)}) <
                           std::min({std::abs(p.p.x), std::abs(p.p.x - 120), std::abs(p.p.x - 240)});
      along.push_back(along_x ? p.p.x : p.p.y);
    }
    std::sort(along.begin(), along.end());
    if (along.size() >= 8 && along.back() - along.front() > 80.0) {
      ++full_verges;
      std::vector<double> gaps;
      for (std::size_t i = 1; i < along.size(); ++i) gaps.push_back(along[i] - along[i - 1]);
      std::sort(gaps.begin(), gaps.end());
      const double median = gaps[gaps.size() / 2];
      EXPECT_GT(median, 5.0) << id;  // the street preset: equidistant, delta 8 m
      EXPECT_LT(median, 11.0) << id;
    }
  }
  EXPECT_GE(full_verges, 16);
  // The spacing rule between every pair of plants, street lots and gardens alike.
  for (std::size_t i = 0; i < plants.size(); ++i)
    for (std::size_t j = i + 1; j < plants.size(); ++j)
      ASSERT_GE(gf::geo::distance(plants[i].p, plants[j].p), plants[i].radius + plants[j].radius - cli::kTol)
          << plants[i].id << " and " << plants[j].id;

  // The same run on two threads: the same bytes; without street lots: none.
  const RunResult two = cli::run_ppm_place({"--osm-highways", t.file("highways.geojson"), "--units", "metres",
                                            "--threads", "2", "-o", t.file("plants2.geojson")},
                                           t);
  ASSERT_EQ(two.code, 0) << describe(two);
  EXPECT_EQ(cli::without_generator_line(cli::read_text(t.file("plants.geojson"))),
            cli::without_generator_line(cli::read_text(t.file("plants2.geojson"))));
  const RunResult none =
      cli::run_ppm_place({"--osm-highways", t.file("highways.geojson"), "--units", "metres", "--no-street-lots", "-o",
                          t.file("p3.geojson"), "--lots-output", t.file("l3.geojson")},
                         t);
  ASSERT_EQ(none.code, 0) << describe(none);
  const Json l3 = cli::read_json(t.file("l3.geojson"));
  for (const Json& f : l3["features"]) EXPECT_NE(f["properties"].value("zone", ""), "street");
}

// The Berlin sample: street lots along its streets; along the road the
// placed street trees stand within a factor of two of the surveyed spacing,
// and per 100 m of street within a factor of three of the surveyed count
// (every verge that takes trees is planted, while part of the surveyed
// streets are bare: about twice as many).
TEST(StreetTrees, BerlinAgainstTheSurveyedStreetTrees) {
  const std::string data = std::string(GF_SOURCE_DIR) + "/examples/data/berlin-neukoelln/";
  TempDir t;
  const RunResult r = cli::run_ppm_place(
      {"--osm-highways", data + "highways.geojson", "--osm-areas", data + "areas.geojson", "--osm-buildings",
       data + "buildings.geojson", "-o", t.file("plants.geojson"), "--lots-output", t.file("lots.geojson")},
      t);
  ASSERT_EQ(r.code, 0) << describe(r);
  int street = 0;
  const Json lots = cli::read_json(t.file("lots.geojson"));
  for (const Json& f : lots["features"]) street += f["properties"].value("zone", "") == "street";
  EXPECT_GE(street, 10);
  const RunResult s =
      cli::run_tool("coverage-infer",
                    {"stats", "-i", data + "trees.geojson", "--lots", t.file("lots.geojson"), "--compare",
                     t.file("plants.geojson"), "--highways", data + "highways.geojson", "-o", t.file("stats.json")},
                    t);
  ASSERT_EQ(s.code, 0) << describe(s);
  const Json st = cli::read_json(t.file("stats.json"))["streets"];
  const double real = st["input"]["per_100m"], ours = st["compare"]["per_100m"];
  EXPECT_GT(real, 1.0);  // the survey does have street trees
  EXPECT_GT(ours / real, 1.0 / 3.0) << st.dump();
  EXPECT_LT(ours / real, 3.0) << st.dump();
  const double real_gap = st["input"]["spacing_median_m"], our_gap = st["compare"]["spacing_median_m"];
  EXPECT_GT(our_gap / real_gap, 0.5) << st.dump();
  EXPECT_LT(our_gap / real_gap, 2.0) << st.dump();
}

}  // namespace
